<launch>
  <!-- /diagnostics_agg for rqt_robot_monitor: diagnostic_aggregator with prospec's analyzers
       (config/diagnostics/analyzers.yaml). train.launch and robot.launch include it unless
       diagnostics_aggregator:=false. -->
  <node pkg="diagnostic_aggregator" type="aggregator_node" name="diagnostic_aggregator"
        output="log">
    <rosparam command="load" file="$(find prospec)/config/diagnostics/analyzers.yaml"/>
  </node>
</launch>
