# Tiny networks and budgets for the runner's test: a run of a few thousand env steps takes
# seconds on one core. Not for real runs.
env:
  observation: state
network:
  latent_dim: 16
  hidden_dim: 32
  state_hidden_dim: 32
sac:
  batch_size: 16
  initial_random_env_steps: 400
replay:
  capacity: 5000
prospec:
  planner_horizon: 2
  dynamics_hidden: 16
  prediction_steps: 2
  projection_hidden: 16
  projection_dim: 16
  cycle_batch: 8
  virtual_trajectories: 2
  cycle_horizon: 2
train:
  eval_every_env_steps: 1000
  eval_episodes: 1
