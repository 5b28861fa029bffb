<launch>
  <!-- roslaunch prospec train.launch [task:=walker_walk] [obs:=pixels|state] [rviz:=false]
       [device:=cpu] [seed:=1] [resume:=<checkpoint dir>|latest] [k:=3] [t:=6] [config:=...]
       task: walker_stand | walker_walk | walker_run | cartpole_swingup | finger_spin |
       reacher_easy | cheetah_run | ball_in_cup_catch (config/<task>.yaml: the paper's settings).
       Starts the MuJoCo simulator (lock-step, /clock), robot_state_publisher for tasks with a
       URDF (the walker's tf from robot_description and the simulator's joint_states), the
       prospec agent (node /prospec) and, with rviz:=true, rviz with the robot, its camera and
       the imagined trajectories. Tasks without a URDF, and robot_state_publisher:=false: the
       simulator publishes every body's tf from MuJoCo directly instead.
       sim_respawn (default true): a simulator that dies is started again and the agent goes on
       where it was (the cut episode ends there, no transition across the cut); the agent stays
       required, so its end ends the launch (resume:=latest takes up its autosave).
       sims:=N (default 1): N lock-step simulators (namespaces sim0 .. sim<N-1>, seeds seed ..
       seed + N - 1) feed the one agent, each its own stream of episodes (launch/sims.launch;
       simulators on other hosts: see there). Only sim0 publishes tf; no /clock then.
       Headless by default; progress is printed every 10 s. train_walker.launch is this file
       under its old name. -->
  <arg name="task" default="walker_walk"/>
  <arg name="obs" default="pixels"/>
  <arg name="rviz" default="false"/>
  <!-- /diagnostics_agg for rqt_robot_monitor (launch/diagnostics.launch) -->
  <arg name="diagnostics_aggregator" default="true"/>
  <arg name="robot_state_publisher" default="true"/>
  <arg name="sim_respawn" default="true"/>
  <arg name="sim_respawn_delay" default="1.0"/>  <!-- s before a dead simulator is restarted -->
  <arg name="device" default="cpu"/>
  <arg name="seed" default="1"/>
  <arg name="sims" default="1"/>
  <arg name="resume" default=""/>
  <arg name="k" default=""/>   <!-- empty: the config's planner_candidates (Table 14: 3) -->
  <arg name="t" default=""/>   <!-- empty: the config's planner_horizon (Table 14: 6) -->
  <arg name="config" default="$(find prospec)/config/$(arg task).yaml"/>
  <!-- A partial config over it, e.g. config/profiles/cpu_state.yaml; auto: the CPU pixel profile
       (config/profiles/cpu_pixels.yaml) for pixels with device cpu, else none; paper: none. -->
  <arg name="profile" default="auto"/>
  <arg name="overrides" default="[]"/>
  <arg name="mode" default="reproducible"/>
  <arg name="run_dir" default="$(env HOME)/.ros/prospec_runs/$(arg task)_$(arg obs)_seed$(arg seed)"/>
  <!-- The simulator renders env.render_size for the agent; auto: config/<task>.yaml's 100 (CURL's
       crop to 84), or the CPU pixel profile's 84 (DrQ's shift) where profile auto takes it. -->
  <arg name="render_size" default="auto"/>
  <arg name="_render_size"
       value="$(eval (84 if arg('profile') == 'auto' and arg('obs') == 'pixels' and arg('device') == 'cpu' else 100) if arg('render_size') == 'auto' else arg('render_size'))"/>
  <!-- osmesa | egl | auto: the simulator's GL (README "On a GPU"); device:=cuda pairs with egl. -->
  <arg name="render_backend" default="osmesa"/>
  <!-- The task's URDF, empty where there is none yet (only the walker has one). -->
  <arg name="urdf" default="$(eval find('prospec') + '/models/walker.urdf' if arg('task').startswith('walker_') else '')"/>

  <include if="$(eval arg('sims') == 1)" file="$(find prospec)/launch/sim.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="render" value="$(eval arg('obs') == 'pixels' or arg('rviz'))"/>
    <arg name="render_backend" value="$(arg render_backend)"/>
    <arg name="image_width" value="$(arg _render_size)"/>
    <arg name="image_height" value="$(arg _render_size)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="lock_step" value="true"/>
    <arg name="publish_clock" value="true"/>
    <arg name="respawn" value="$(arg sim_respawn)"/>
    <arg name="respawn_delay" value="$(arg sim_respawn_delay)"/>
    <arg name="publish_body_tf"
         value="$(eval not (arg('robot_state_publisher') and arg('urdf') != ''))"/>
  </include>
  <include if="$(eval arg('sims') > 1)" file="$(find prospec)/launch/sims.launch">
    <arg name="n" value="$(arg sims)"/>
    <arg name="task" value="$(arg task)"/>
    <arg name="render" value="$(eval arg('obs') == 'pixels' or arg('rviz'))"/>
    <arg name="render_backend" value="$(arg render_backend)"/>
    <arg name="render_size" value="$(arg _render_size)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="respawn" value="$(arg sim_respawn)"/>
    <arg name="respawn_delay" value="$(arg sim_respawn_delay)"/>
  </include>

  <!-- robot_state_publisher reads robot_description once, at its start: set it here rather
       than wait for the simulator to (the simulator sets the same file, checked by urdfdom). -->
  <group if="$(eval arg('sims') == 1 and arg('robot_state_publisher') and arg('urdf') != '')">
    <param name="robot_description" textfile="$(arg urdf)"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher"
          name="robot_state_publisher"/>
  </group>

  <include file="$(find prospec)/launch/agent.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="obs" value="$(arg obs)"/>
    <arg name="device" value="$(arg device)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="k" value="$(arg k)"/>
    <arg name="t" value="$(arg t)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="run_dir" value="$(arg run_dir)"/>
    <arg name="sims" value="$(arg sims)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find prospec)/rviz/prospec.rviz"/>
  <include if="$(arg diagnostics_aggregator)" file="$(find prospec)/launch/diagnostics.launch"/>
</launch>
