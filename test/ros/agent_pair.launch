<launch>
  <!-- One lock-step simulator and one agent (tiny test config) inside the caller's namespace
       `ns`: used twice by agent_reproducible.test. -->
  <arg name="ns"/>
  <arg name="mode"/>
  <node pkg="prospec" type="mujoco_sim" name="mujoco_sim" output="log">
    <param name="task" value="walker_walk"/>
    <param name="render" value="false"/>
    <param name="seed" value="3"/>
    <param name="publish_clock" value="false"/>
    <param name="publish_tf" value="false"/>
    <param name="urdf" value=""/>
    <param name="model_dir" value="$(find prospec)/models"/>
  </node>
  <include file="$(find prospec)/launch/agent.launch">
    <arg name="config" value="$(find prospec)/test/agent/small_state.yaml"/>
    <arg name="sim" value="$(arg ns)/mujoco_sim"/>
    <arg name="seed" value="5"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="run_dir" value="/tmp/prospec_reproducible_rostest/$(arg ns)"/>
    <arg name="required" value="false"/>
    <arg name="output" value="log"/>
  </include>
  <param name="prospec/autosave_every_env_steps" value="0"/>
  <param name="prospec/stats_period" value="0.5"/>
</launch>
