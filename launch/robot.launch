<launch>
  <!-- The agent on a robot's standard topics: observation_assembler turns the robot's camera /
       joint states / reward topics into prospec/Observation and the agent's actions into the
       robot's command topic; prospec_agent learns from it in async mode (a robot does not wait
       for the learner). The robot's side is one YAML file of assembler parameters (arg robot;
       example: config/robot/cartpole_mujoco.yaml; every parameter:
       include/prospec/ros/observation_assembler_node.h). The learning config (arg config) must
       name the same task and action repeat. -->
  <arg name="robot"/>
  <arg name="config"/>
  <arg name="profile" default=""/>
  <arg name="overrides" default="[]"/>
  <arg name="resume" default=""/>
  <arg name="run_dir" default="$(env HOME)/.ros/prospec_runs/robot"/>
  <arg name="output" default="screen"/>
  <arg name="required" default="true"/>
  <!-- /diagnostics_agg for rqt_robot_monitor (launch/diagnostics.launch) -->
  <arg name="diagnostics_aggregator" default="true"/>

  <node pkg="prospec" type="observation_assembler" name="observation_assembler"
        output="$(arg output)" required="$(arg required)">
    <rosparam command="load" file="$(arg robot)"/>
  </node>
  <include file="$(find prospec)/launch/agent.launch">
    <arg name="task" value=""/>  <!-- the config's env.task, checked against the robot's -->
    <arg name="config" value="$(arg config)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="run_dir" value="$(arg run_dir)"/>
    <arg name="sim" value="observation_assembler"/>
    <arg name="mode" value="async"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="required" value="$(arg required)"/>
  </include>
  <!-- No body positions come from a robot's topics: no probe targets. -->
  <param name="prospec/probe" value="false"/>
  <include if="$(arg diagnostics_aggregator)" file="$(find prospec)/launch/diagnostics.launch"/>
</launch>
