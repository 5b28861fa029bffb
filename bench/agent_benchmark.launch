<launch>
  <!-- Benchmark of the whole ROS loop (scripts/bench_agent.sh, scripts/bench_realtime.sh):
       simulator + agent, measured by prospec_agent_latency after a warm-up; the meter is
       required, so the launch ends with it. No autosave, no evaluation, no exit at
       total_env_steps. lock_step:=false: the simulator free-runs at real_time_factor and holds
       the latest action between answers (the real-time mode; use mode:=async). -->
  <arg name="config"/>
  <arg name="overrides" default="[]"/>
  <arg name="obs" default="state"/>
  <arg name="mode" default="reproducible"/>
  <arg name="warmup" default="20"/>
  <arg name="duration" default="40"/>
  <arg name="run_dir" default="/tmp/prospec_bench_agent/ros"/>
  <arg name="probe" default="true"/>
  <arg name="overlap" default="true"/>
  <arg name="lock_step" default="true"/>
  <arg name="real_time_factor" default="1.0"/>
  <param name="use_sim_time" value="true"/>
  <node pkg="prospec" type="mujoco_sim" name="mujoco_sim" output="log">
    <param name="task" value="walker_walk"/>
    <param name="render" value="$(eval arg('obs') == 'pixels')"/>
    <param name="image_width" value="100"/>
    <param name="image_height" value="100"/>
    <param name="seed" value="1"/>
    <param name="lock_step" value="$(arg lock_step)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="model_dir" value="$(find prospec)/models"/>
  </node>
  <include file="$(find prospec)/launch/agent.launch">
    <arg name="config" value="$(arg config)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="obs" value="$(arg obs)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="run_dir" value="$(arg run_dir)"/>
    <arg name="required" value="false"/>
    <arg name="output" value="log"/>
  </include>
  <param name="prospec/autosave_every_env_steps" value="0"/>
  <!-- no evaluation episodes: the benchmark times training steps only -->
  <param name="prospec/eval_episodes" value="0"/>
  <param name="prospec/exit_when_done" value="false"/>
  <param name="prospec/probe" value="$(arg probe)"/>
  <param name="prospec/overlap_updates" value="$(arg overlap)"/>
  <node pkg="prospec" type="prospec_agent_latency" name="agent_latency" output="screen"
        required="true">
    <param name="warmup" value="$(arg warmup)"/>
    <param name="duration" value="$(arg duration)"/>
  </node>
</launch>
