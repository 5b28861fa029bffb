# diagnostic_aggregator's analyzers for prospec's nodes (launch/diagnostics.launch): they group
# the agent's and the simulators' /diagnostics statuses ("<node>: agent", "<node>: simulator",
# src/ros/agent_node.cpp and sim_node.cpp) under /prospec/Agent and /prospec/Simulators on
# /diagnostics_agg, the topic rqt_robot_monitor reads. A status not heard for 5 s turns stale.
analyzers:
  prospec:
    type: diagnostic_aggregator/AnalyzerGroup
    path: prospec
    analyzers:
      agent:
        type: diagnostic_aggregator/GenericAnalyzer
        path: Agent
        contains: [': agent']
        timeout: 5.0
      simulators:
        type: diagnostic_aggregator/GenericAnalyzer
        path: Simulators
        contains: [': simulator']
        timeout: 5.0
