# observation_assembler parameters for launch/robot_example.launch: mujoco_sim's cartpole on its
# standard topics stands in for a robot's drivers. A real robot's file names its own topics and
# bounds; every parameter is described in include/prospec/ros/observation_assembler_node.h.
task: cartpole_swingup          # the agent's config must say the same env.task
# State: the cart's position, the pole angle as cos and sin, then both velocities -- the layout
# of dm_control's cartpole observation, so the agent's config/cartpole_swingup.yaml fits.
state_topic: joint_states
state_type: joint_state
joint_names: [slider, hinge_1]
angle_joints: [hinge_1]
reward_topic: robot_sim/reward
command_topic: robot_sim/command    # std_msgs/Float64MultiArray, one value per actuator
action_dim: 1
action_low: -1.0
action_high: 1.0
# One joint_states message per agent step of 8 physics steps of 10 ms (the simulator repeats
# the action; a robot would publish at its control rate and say action_repeat 1).
action_repeat: 8
control_timestep: 0.08
# Episodes: 125 actions (dm_control's 1000 env steps), then the simulator is reset through
# std_srvs/Trigger; the simulator's own time limit is set longer (robot_example.launch).
episode_steps: 125
reset_service: robot_sim/reset_trigger
reset_settle: 0.05
reward_timeout: 0.5
max_sample_age: 1.0
input_timeout: 5.0
