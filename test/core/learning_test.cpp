// SAC from state must learn: on cartpole_swingup (through prospec::sim::Environment) a short run
// must clearly beat a uniform random policy on the deterministic evaluation return, with a fixed
// seed. The test config is smaller than Table 14 so it fits a few minutes on one core: hidden
// 256, batch 128, lr 1e-3 (state-SAC's usual rate), 500 random steps. Nothing else differs.
#include <gtest/gtest.h>

#include <chrono>

#include "prospec/core/agent.h"
#include "prospec/sim/environment.h"

namespace prospec::core {
namespace {

AgentObservation observation(const sim::TimeStep& ts) { return {ts.image, ts.state, {}}; }

double run_episode(sim::Environment& env, Agent& agent, bool random, uint64_t seed) {
  auto ts = env.reset(seed);
  agent.begin_evaluation_episode(observation(ts));
  double total = 0;
  while (!ts.last) {
    auto action = random ? agent.acting().random_action() : agent.act(true).action;
    ts = env.step(action);
    total += ts.reward;
    agent.observe_evaluation(observation(ts));
  }
  return total;
}

double average_return(sim::Environment& env, Agent& agent, bool random, int episodes) {
  double sum = 0;
  for (int e = 0; e < episodes; ++e) sum += run_episode(env, agent, random, 1000 + e);
  return sum / episodes;
}

TEST(LearningTest, StateSacBeatsRandomOnCartpoleSwingup) {
  torch::set_num_threads(1);
  Config config = parse_config("");
  apply_overrides(
      config,
      {"env.task=cartpole_swingup", "env.action_repeat=8", "env.observation=state",
       "network.hidden_dim=256", "network.state_hidden_dim=256", "sac.batch_size=128",
       "sac.actor_lr=1e-3", "sac.critic_lr=1e-3", "sac.encoder_lr=1e-3", "sac.alpha_lr=1e-3",
       "sac.initial_random_env_steps=4000", "prospec.planner_enabled=false",
       "prospec.prediction_loss=false", "prospec.cycle_loss=false", "system.seed=3"});
  sim::EnvironmentOptions options;
  options.task = config.env.task;
  options.action_repeat = config.env.action_repeat;
  options.render = false;
  options.seed = 3;
  sim::Environment env(options);
  sim::Environment eval_env(options);
  Agent agent(config, agent_spec(env.spec()));

  const double random_return = average_return(eval_env, agent, /*random=*/true, 5);
  const auto start = std::chrono::steady_clock::now();
  const int64_t budget = 4000;  // agent steps = 32k env steps = 32 episodes
  auto ts = env.reset();
  agent.begin_episode(observation(ts));
  for (int64_t step = 0; step < budget; ++step) {
    auto action = agent.act(false).action;
    ts = env.step(action);
    agent.observe(action, ts.reward, ts.discount, observation(ts), ts.last);
    agent.update();
    agent.sync();
    if (ts.last) {
      ts = env.reset();
      agent.begin_episode(observation(ts));
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double trained_return = average_return(eval_env, agent, /*random=*/false, 5);
  std::printf("random %.1f  trained %.1f  (%lld agent steps in %.0f s)\n", random_return,
              trained_return, static_cast<long long>(budget), seconds);
  EXPECT_GT(trained_return, random_return + 150.0);
  EXPECT_GT(trained_return, 3.0 * random_return);
}

}  // namespace
}  // namespace prospec::core
