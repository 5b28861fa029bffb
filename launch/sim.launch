<launch>
  <!-- The MuJoCo simulator node alone. Parameters (all private to mujoco_sim):
       task            a task of include/prospec/task_table.h (walker_walk, cartpole_swingup, ...)
       action_repeat   0 = the task table's (Table 14's, as config/<task>.yaml says)
       render          false: state only, empty images, no GL context
       render_backend  osmesa | egl (a GPU, else Mesa surfaceless: the same pixels) | auto
                       (EGL where it works, else OSMesa)
       image_width/height, camera (MJCF camera id; 0 = DMC's benchmark camera)
       seed            initial seed of the simulator's random stream (std::mt19937_64)
       lock_step       true: step once per action answering the latest observation's seq;
                       false: free-run at real_time_factor with the latest action
       publish_clock   publish /clock from sim time (use_sim_time below follows it)
       publish_tf      /tf of every body + joint_states
       publish_body_tf false: joint_states and the camera's tf only, for robot_state_publisher
       model_dir, urdf MJCF directory and URDF (robot_description; default: models/<model>.urdf
                       where it exists, the walker's)
       agent           allowed_action_publishers: the node(s) whose actions step the simulator
                       (names resolved in this namespace, a list or "a, b"; "*" = anyone);
                       actions from any other node are refused (throttled warning naming it)
       republish_after lock-step: an observation without a valid answer for this long (s, wall)
                       is published again, same seq, until answered (0 = never)
       respawn         true: roslaunch restarts the simulator when it dies (after respawn_delay
                       s; a fresh episode from seq 0, which the agent takes as a restart and
                       follows, keeping its state); false: the simulator is required, its end
                       ends the launch
       Actions outside the bounds are clipped (throttled warning); wrong length or NaN/inf is
       refused (throttled error), as are stale or future seqs, and nothing is stepped. -->
  <arg name="task" default="walker_walk"/>
  <arg name="action_repeat" default="0"/>
  <arg name="render" default="true"/>
  <arg name="render_backend" default="osmesa"/>
  <arg name="image_width" default="84"/>
  <arg name="image_height" default="84"/>
  <arg name="camera" default="0"/>
  <arg name="seed" default="0"/>
  <arg name="lock_step" default="true"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="publish_clock" default="true"/>
  <arg name="publish_tf" default="true"/>
  <arg name="publish_body_tf" default="true"/>
  <arg name="agent" default="prospec"/>
  <arg name="republish_after" default="2.0"/>
  <arg name="output" default="screen"/>
  <arg name="respawn" default="false"/>
  <arg name="respawn_delay" default="1.0"/>

  <param name="use_sim_time" value="$(arg publish_clock)"/>
  <node pkg="prospec" type="mujoco_sim" name="mujoco_sim" output="$(arg output)"
        required="$(eval not arg('respawn'))" respawn="$(arg respawn)"
        respawn_delay="$(arg respawn_delay)">
    <param name="task" value="$(arg task)"/>
    <param name="action_repeat" value="$(arg action_repeat)"/>
    <param name="render" value="$(arg render)"/>
    <param name="render_backend" value="$(arg render_backend)"/>
    <param name="image_width" value="$(arg image_width)"/>
    <param name="image_height" value="$(arg image_height)"/>
    <param name="camera" value="$(arg camera)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lock_step" value="$(arg lock_step)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="publish_clock" value="$(arg publish_clock)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="publish_body_tf" value="$(arg publish_body_tf)"/>
    <param name="model_dir" value="$(find prospec)/models"/>
    <param name="allowed_action_publishers" value="$(arg agent)"/>
    <param name="republish_after" value="$(arg republish_after)"/>
  </node>
</launch>
