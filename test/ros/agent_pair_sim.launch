<launch>
  <!-- One state-only lock-step simulator of agent_pair.launch, answering the agent /ns/prospec. -->
  <arg name="ns"/>
  <arg name="seed"/>
  <!-- The simulator's lock-step recovery (seconds; the node's default 2.0). -->
  <arg name="republish_after" default="2.0"/>
  <node pkg="prospec" type="mujoco_sim" name="mujoco_sim" output="log">
    <param name="task" value="walker_walk"/>
    <param name="render" value="false"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_clock" value="false"/>
    <param name="publish_tf" value="false"/>
    <param name="urdf" value=""/>
    <param name="model_dir" value="$(find prospec)/models"/>
    <param name="republish_after" value="$(arg republish_after)"/>
    <param name="allowed_action_publishers" value="/$(arg ns)/prospec"/>
  </node>
</launch>
