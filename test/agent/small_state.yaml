# A tiny configuration for the agent's tests: state observations, small networks and batches,
# so that a few hundred steps with learning take seconds on one CPU core. Not for real runs.
env:
  task: walker_walk
  action_repeat: 2
  observation: state
network:
  latent_dim: 16
  hidden_dim: 32
  state_hidden_dim: 32
sac:
  batch_size: 16
  initial_random_env_steps: 40  # 20 agent steps (action repeat 2)
replay:
  capacity: 5000
prospec:
  planner_candidates: 3
  planner_horizon: 2
  dynamics_hidden: 32
  prediction_steps: 2
  projection_hidden: 32
  projection_dim: 32
  cycle_batch: 8
  virtual_trajectories: 2
  cycle_horizon: 2
  cycle_rampup_end_env_steps: 200
train:
  eval_every_env_steps: 1000000  # effectively never (tests set their own)
  evaluate_at_start: false       # training from the first episode (tests that evaluate say so)
system:
  seed: 7
