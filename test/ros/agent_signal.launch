<launch>
  <!-- train.launch with the tiny test config, state observations and 1000-step episodes, for
       agent_signal_test.sh: a progress line every 0.5 s, and the only autosave the one the
       agent writes when it stops. -->
  <arg name="run_dir"/>
  <arg name="resume" default=""/>
  <arg name="overrides" default="[env.action_repeat=1]"/>
  <include file="$(find prospec)/launch/train.launch">
    <arg name="task" value="walker_walk"/>
    <arg name="obs" value="state"/>
    <arg name="robot_state_publisher" value="false"/>
    <arg name="seed" value="5"/>
    <arg name="config" value="$(find prospec)/test/agent/small_state.yaml"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="run_dir" value="$(arg run_dir)"/>
    <arg name="resume" value="$(arg resume)"/>
  </include>
  <param name="mujoco_sim/action_repeat" value="1"/>  <!-- train.launch: the task's -->
  <param name="prospec/autosave_every_env_steps" value="100000000"/>
  <param name="prospec/progress_period" value="0.5"/>
</launch>
