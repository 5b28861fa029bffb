# ProSpec on DMControl cheetah-run from pixels. Every value is the paper's Table 14 (and C.1)
# unless its comment says otherwise; keys left out keep the defaults of
# include/prospec/core/config.h and prospec_config.h, which are Table 14 as well.
env:
  task: cheetah_run
  action_repeat: 4        # Table 14: 4 "otherwise"
  observation: pixels
  render_size: 100        # not in the paper: CURL renders 100x100 and random-crops to 84
  image_size: 84          # Table 14 observation downsampling (84, 84)
  frame_stack: 3          # Table 14
render:
  backend: osmesa         # ours: osmesa | egl | auto (README "On a GPU")
augmentation:
  mode: crop              # Table 14 random crop (offsets 0..16 inclusive)
  intensity: true         # Table 14 intensity
  intensity_scale: 0.05   # not in the paper: SPR's value
network:
  num_filters: 32         # CURL's 32 (the authors' code uses 64; the paper does not say)
  latent_dim: 50          # CURL
  hidden_dim: 1024        # CURL
sac:
  batch_size: 512         # Table 14
  discount: 0.99          # Table 14
  init_temperature: 0.1   # Table 14
  actor_lr: 1.0e-4        # Table 14
  critic_lr: 1.0e-4       # Table 14
  encoder_lr: 1.0e-4      # Table 14
  alpha_lr: 1.0e-4        # Table 14
  alpha_beta1: 0.5        # Table 14
  critic_tau: 0.01        # Table 14 Q-function EMA
  encoder_tau: 0.05       # Table 14 target network EMA
  actor_update_every_updates: 2          # CURL: actor and temperature every 2 updates
  critic_target_update_every_updates: 2  # Table 14 "critic target update freq 2"
  encoder_target_update_every_updates: 1 # Table 14 "target network update period 1" (+ g_m)
  initial_random_env_steps: 1000         # Table 14 "initial exploration steps 1K" (env steps)
  encoder_micro_batch: 64  # ours, CPU speed only (same gradients); 0 on CUDA
replay:
  capacity: 100000        # Table 14
train:
  total_env_steps: 100000     # Table 14 "training steps 100K" (env steps, action repeat incl.)
  eval_every_env_steps: 10000 # not in the paper: CURL's evaluation period
  eval_episodes: 10           # Table 14
  checkpoint_every_env_steps: 50000  # ours
system:
  device: cpu             # cuda where available (prospec_train --set system.device=cuda)
  learner_threads: 1      # ours: see docs/BENCHMARKS.md "Learning core"
  acting_threads: 1       # batch-1 inference is fastest on one thread here
  fast_acting: true       # policy + planner on packed weights (false: the libtorch modules)
prospec:
  planner_enabled: true   # Table 14 k = 3, t = 6 (prospec_config.h defaults)
  prediction_loss: true   # lambda_pred = 1 (Table 14)
  cycle_loss: true        # lambda_c = 1, M = 10, batch 128, ramp-up to 50k (Table 14)
