<launch>
  <!-- One state-only lock-step simulator of agent_pair.launch, answering the agent /ns/prospec. -->
  <arg name="ns"/>
  <arg name="seed"/>
  <node pkg="prospec" type="mujoco_sim" name="mujoco_sim" output="log">
    <param name="task" value="walker_walk"/>
    <param name="render" value="false"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="publish_clock" value="false"/>
    <param name="publish_tf" value="false"/>
    <param name="urdf" value=""/>
    <param name="model_dir" value="$(find prospec)/models"/>
    <param name="allowed_action_publishers" value="/$(arg ns)/prospec"/>
  </node>
</launch>
