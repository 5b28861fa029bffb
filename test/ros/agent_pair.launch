<launch>
  <!-- One agent (tiny test config) fed by `sims` lock-step simulators inside the caller's
       namespace `ns`: mujoco_sim (sims 1) or sim0/mujoco_sim and sim1/mujoco_sim (sims 2, seeds
       3 and 4). Used twice by agent_reproducible.test. -->
  <arg name="ns"/>
  <arg name="mode"/>
  <arg name="sims" default="1"/>
  <arg name="republish_after" default="2.0"/>
  <group if="$(eval arg('sims') == 1)">
    <include file="$(find prospec)/test/ros/agent_pair_sim.launch">
      <arg name="ns" value="$(arg ns)"/>
      <arg name="seed" value="3"/>
      <arg name="republish_after" value="$(arg republish_after)"/>
    </include>
  </group>
  <group if="$(eval arg('sims') == 2)">
    <group ns="sim0">
      <include file="$(find prospec)/test/ros/agent_pair_sim.launch">
        <arg name="ns" value="$(arg ns)"/>
        <arg name="seed" value="3"/>
        <arg name="republish_after" value="$(arg republish_after)"/>
      </include>
    </group>
    <group ns="sim1">
      <include file="$(find prospec)/test/ros/agent_pair_sim.launch">
        <arg name="ns" value="$(arg ns)"/>
        <arg name="seed" value="4"/>
        <arg name="republish_after" value="$(arg republish_after)"/>
      </include>
    </group>
  </group>
  <include file="$(find prospec)/launch/agent.launch">
    <arg name="config" value="$(find prospec)/test/agent/small_state.yaml"/>
    <arg name="sim" value="$(arg ns)/mujoco_sim"/>
    <arg name="sims" value="$(arg sims)"/>
    <arg name="seed" value="5"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="run_dir" value="/tmp/prospec_reproducible_rostest/$(arg ns)"/>
    <arg name="required" value="false"/>
    <arg name="output" value="log"/>
  </include>
  <param name="prospec/autosave_every_env_steps" value="0"/>
  <param name="prospec/stats_period" value="0.5"/>
  <!-- Rounds wait for a slow-starting simulator rather than leave it out (a loaded machine). -->
  <param name="prospec/stream_timeout" value="30"/>
</launch>
