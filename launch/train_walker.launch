<launch>
  <!-- The old name of train.launch (kept for scripts/run.sh and users' commands): the same
       arguments, the same defaults, any task:= works. See train.launch. -->
  <arg name="task" default="walker_walk"/>
  <arg name="obs" default="pixels"/>
  <arg name="rviz" default="false"/>
  <arg name="robot_state_publisher" default="true"/>
  <arg name="sim_respawn" default="true"/>
  <arg name="sim_respawn_delay" default="1.0"/>  <!-- s before a dead simulator is restarted -->
  <arg name="device" default="cpu"/>
  <arg name="seed" default="1"/>
  <arg name="sims" default="1"/>
  <arg name="resume" default=""/>
  <arg name="k" default=""/>
  <arg name="t" default=""/>
  <arg name="config" default="$(find prospec)/config/$(arg task).yaml"/>
  <arg name="profile" default="auto"/>
  <arg name="overrides" default="[]"/>
  <arg name="mode" default="reproducible"/>
  <arg name="run_dir" default="$(env HOME)/.ros/prospec_runs/$(arg task)_$(arg obs)_seed$(arg seed)"/>
  <arg name="render_size" default="auto"/>

  <include file="$(find prospec)/launch/train.launch" pass_all_args="true"/>
</launch>
