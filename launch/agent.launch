<launch>
  <!-- The prospec_agent node alone (expects a running mujoco_sim). Node settings: config/agent.yaml;
       learning config: config/<task>.yaml (arg config), with the conveniences below applied as
       overrides (empty = keep the config's value) and then arg overrides (a YAML list). -->
  <arg name="task" default="walker_walk"/>
  <arg name="obs" default=""/>
  <arg name="device" default=""/>
  <arg name="seed" default=""/>
  <arg name="k" default=""/>
  <arg name="t" default=""/>
  <arg name="config" default="$(find prospec)/config/$(arg task).yaml"/>
  <!-- e.g. $(find prospec)/config/profiles/cpu_state.yaml; auto: cpu_pixels.yaml for pixels on a
       CPU, else none; paper or empty: none -->
  <arg name="profile" default=""/>
  <arg name="overrides" default="[]"/>
  <arg name="resume" default=""/>
  <arg name="mode" default="reproducible"/>
  <arg name="run_dir" default="$(env HOME)/.ros/prospec_runs/$(arg task)"/>
  <arg name="sim" default="mujoco_sim"/>
  <arg name="output" default="screen"/>
  <arg name="required" default="true"/>
  <!-- Observations are taken from the node behind $(arg sim)/describe only; more node names
       (e.g. a real robot driver) here, "*" = anyone. -->
  <arg name="allowed_observation_publishers" default="[]"/>
  <!-- sims > 1: the simulators sim0/mujoco_sim .. (launch/sims.launch), one stream each;
       simulators: their node names instead (e.g. "[sim0/mujoco_sim, lab2/mujoco_sim]"). -->
  <arg name="sims" default="1"/>
  <arg name="simulators" default="[]"/>

  <node pkg="prospec" type="prospec_agent" name="prospec" output="$(arg output)"
        required="$(arg required)">
    <rosparam command="load" file="$(find prospec)/config/agent.yaml"/>
    <param name="config" value="$(arg config)"/>
    <param name="task" value="$(arg task)"/>
    <param name="obs" value="$(arg obs)"/>
    <param name="device" value="$(arg device)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="k" value="$(arg k)"/>
    <param name="t" value="$(arg t)"/>
    <param name="profile" value="$(arg profile)"/>
    <param name="profiles_dir" value="$(find prospec)/config/profiles"/>
    <rosparam param="overrides" subst_value="true">$(arg overrides)</rosparam>
    <param name="resume" value="$(arg resume)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="run_dir" value="$(arg run_dir)"/>
    <param name="describe_service" value="/$(arg sim)/describe"/>
    <rosparam param="allowed_observation_publishers" subst_value="true">$(arg allowed_observation_publishers)</rosparam>
    <param name="sims" value="$(arg sims)"/>
    <rosparam param="simulators" subst_value="true">$(arg simulators)</rosparam>
    <remap from="observation" to="/$(arg sim)/observation"/>
    <remap from="action" to="/$(arg sim)/action"/>
  </node>
</launch>
