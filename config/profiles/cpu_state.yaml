# CPU profile for learning from proprioceptive state on one core (prospec_train --profile).
# Table 14 stays the default of config/<task>.yaml; this profile shrinks what makes a state run
# slow on a CPU: network widths, the SAC batch, and the cycle loss's virtual trajectories
# (Table 14's 128 starts x M = 10 = 1280 six-step round trips cost ~170 ms per update here, more
# than everything else together). Kept from Table 14: k = 3, t = 6, U = 5, lambda_pred =
# lambda_c = 1, the ramp-up, EMA rates and periods, the schedules. docs/studies/state_profile.md ("CPU
# profile") has its speed against Table 14's and what it may cost.
env:
  observation: state
network:
  hidden_dim: 256          # Table 14 / CURL: 1024 (actor and critic MLPs)
  state_hidden_dim: 256
sac:
  batch_size: 128          # Table 14: 512
  actor_lr: 1.0e-3         # Table 14: 1e-4; small networks and batches learn faster with 1e-3
  critic_lr: 1.0e-3        #   (the state SAC settings of the learning test)
  encoder_lr: 1.0e-3
  alpha_lr: 1.0e-3
aux:
  lr: 1.0e-3               # with the encoder, as in Table 14's single learning rate
prospec:
  cycle_batch: 32          # Table 14: 128
  virtual_trajectories: 4  # Table 14: M = 10
  dynamics_hidden: 128     # ours: 256
  projection_hidden: 128   # C.1: 512
  projection_dim: 128      # C.1: 512
train:
  eval_every_env_steps: 5000   # so that the 25k and 50k returns are measured, not interpolated
  eval_episodes: 5             # Table 14: 10 (each evaluation runs them twice: policy, planner)
