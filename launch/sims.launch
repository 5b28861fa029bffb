<launch>
  <!-- n lock-step simulators for one agent, in namespaces sim0 .. sim<n-1> (the names the
       agent's ~sims expects), seeds seed .. seed + n - 1. Used by train.launch with sims:=N > 1;
       includes itself for the next lower n (roslaunch has no loop). Only sim0 publishes tf
       (the walker's bodies, for rviz); none publishes /clock (the simulators' clocks differ).
       A simulator on another host: start sim.launch there inside the same namespace scheme
       (ROS_MASTER_URI of this master), e.g.
         ROS_NAMESPACE=sim2 roslaunch prospec sim.launch seed:=13 agent:=/prospec publish_clock:=false
       and list it in the agent's ~simulators. -->
  <arg name="n"/>
  <arg name="task"/>
  <arg name="render"/>
  <arg name="render_backend"/>
  <arg name="render_size"/>
  <arg name="seed"/>
  <arg name="respawn"/>
  <arg name="respawn_delay" default="1.0"/>

  <group ns="$(eval 'sim' + str(arg('n') - 1))">
    <include file="$(find prospec)/launch/sim.launch">
      <arg name="task" value="$(arg task)"/>
      <arg name="render" value="$(arg render)"/>
      <arg name="render_backend" value="$(arg render_backend)"/>
      <arg name="image_width" value="$(arg render_size)"/>
      <arg name="image_height" value="$(arg render_size)"/>
      <arg name="seed" value="$(eval arg('seed') + arg('n') - 1)"/>
      <arg name="lock_step" value="true"/>
      <arg name="publish_clock" value="false"/>
      <arg name="publish_tf" value="$(eval arg('n') == 1)"/>
      <arg name="agent" value="/prospec"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    </include>
  </group>
  <include if="$(eval arg('n') > 1)" file="$(find prospec)/launch/sims.launch">
    <arg name="n" value="$(eval arg('n') - 1)"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="render" value="$(arg render)"/>
    <arg name="render_backend" value="$(arg render_backend)"/>
    <arg name="render_size" value="$(arg render_size)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
  </include>
</launch>
