<launch>
  <!-- scripts/bench_sim.sh: mujoco_sim in lock-step against a responder that answers every
       observation at once; the responder prints agent-steps/s and ends the launch. -->
  <arg name="render" default="true"/>
  <arg name="steps" default="2000"/>
  <arg name="task" default="walker_walk"/>
  <include file="$(find prospec)/launch/sim.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="render" value="$(arg render)"/>
    <arg name="output" value="log"/>
    <arg name="agent" value="sim_responder"/>
  </include>
  <node pkg="prospec" type="prospec_sim_responder" name="sim_responder" output="screen"
        required="true">
    <param name="steps" value="$(arg steps)"/>
  </node>
</launch>
