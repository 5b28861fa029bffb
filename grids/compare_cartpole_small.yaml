# The earlier small-budget ProSpec vs ProSpec-NP comparison (docs/studies/learning_state.md, "ProSpec
# against ProSpec-NP (small budget, state)"): the learning test's small-network settings,
# 32k env steps, 3 seeds.  scripts/prospec_grid.py run grids/compare_cartpole_small.yaml --jobs 2
name: compare_cartpole_small
obs: state
tasks: [cartpole_swingup]
seeds: [1, 2, 3]
set: [network.hidden_dim=256, network.state_hidden_dim=256, sac.batch_size=128,
      sac.actor_lr=1e-3, sac.critic_lr=1e-3, sac.encoder_lr=1e-3, sac.alpha_lr=1e-3, aux.lr=1e-3,
      sac.initial_random_env_steps=4000, train.eval_every_env_steps=8000, train.eval_episodes=5,
      train.total_env_steps=32000]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
