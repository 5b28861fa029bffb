<launch>
  <!-- robot.launch end to end without a robot: mujoco_sim, free-running, on its standard topics
       (joint_states, ~reward, ~command, ~reset_trigger) stands in for a robot's drivers, and the
       agent learns cartpole_swingup from state through the observation assembler. -->
  <arg name="real_time_factor" default="1.0"/>
  <arg name="config" default="$(find prospec)/config/cartpole_swingup.yaml"/>
  <arg name="profile" default="$(find prospec)/config/profiles/cpu_state.yaml"/>
  <arg name="overrides" default="[]"/>
  <arg name="run_dir" default="$(env HOME)/.ros/prospec_runs/robot_example"/>
  <arg name="output" default="screen"/>
  <arg name="required" default="true"/>
  <param name="use_sim_time" value="true"/>  <!-- the stamps are sim time (/clock) -->

  <node pkg="prospec" type="mujoco_sim" name="robot_sim" output="$(arg output)"
        required="$(arg required)">
    <param name="task" value="cartpole_swingup"/>
    <param name="render" value="false"/>
    <param name="lock_step" value="false"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="standard_topics" value="true"/>
    <!-- The assembler ends the episodes (125 actions) and resets the simulator: its own limit
         must not come first. -->
    <param name="episode_env_steps" value="2000"/>
    <param name="allowed_action_publishers" value="observation_assembler"/>
    <param name="model_dir" value="$(find prospec)/models"/>
  </node>
  <include file="$(find prospec)/launch/robot.launch">
    <arg name="robot" value="$(find prospec)/config/robot/cartpole_mujoco.yaml"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="run_dir" value="$(arg run_dir)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="required" value="$(arg required)"/>
  </include>
</launch>
