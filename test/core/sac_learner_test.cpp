// The learner's schedules, each counted in the unit its config key names: the target networks'
// update periods (in updates), the initial random exploration (in env steps) and the cycle
// loss's ramp-up (in env steps, whatever the action repeat).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "prospec/core/agent.h"
#include "prospec/core/sac_learner.h"
#include "prospec/core/update_abandon.h"
#include "toy_agent_spec.h"

namespace prospec::core {
namespace {

Config small_state_config(std::vector<std::string> extra = {}) {
  Config c = parse_config("");
  std::vector<std::string> overrides = {
      "env.observation=state",           "sac.batch_size=8",
      "sac.initial_random_env_steps=20", "network.hidden_dim=32",
      "network.state_hidden_dim=32",     "replay.capacity=500",
      "prospec.planner_enabled=false",   "prospec.prediction_loss=false",
      "prospec.cycle_loss=false",        "system.seed=3"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  apply_overrides(c, overrides);
  return c;
}

AgentObservation observation(int t) {
  AgentObservation o;
  o.state = {static_cast<float>(std::sin(0.3 * t)), static_cast<float>(std::cos(0.2 * t)), 0.5f};
  return o;
}

// `steps` transitions of an endless episode with fixed actions (no learning here).
void fill(Agent& agent, int steps) {
  agent.begin_episode(observation(0));
  for (int t = 1; t <= steps; ++t) agent.observe({0.1, -0.2}, 0.5, 1.0, observation(t), false);
}

std::vector<torch::Tensor> copy_of(const torch::nn::Module& module) {
  std::vector<torch::Tensor> out;
  for (const auto& p : module.parameters()) out.push_back(p.detach().clone());
  return out;
}

bool unchanged(const std::vector<torch::Tensor>& before, const torch::nn::Module& module) {
  const auto now = module.parameters();
  for (size_t i = 0; i < now.size(); ++i) {
    if (!torch::equal(before[i], now[i])) return false;
  }
  return true;
}

// target <- tau online + (1 - tau) target, checked on every tensor.
void expect_ema(const std::vector<torch::Tensor>& target_before, const torch::nn::Module& online,
                const torch::nn::Module& target, double tau) {
  const auto o = online.parameters();
  const auto t = target.parameters();
  ASSERT_EQ(o.size(), target_before.size());
  for (size_t i = 0; i < o.size(); ++i) {
    const auto expected = tau * o[i].detach() + (1 - tau) * target_before[i];
    EXPECT_LT((t[i].detach() - expected).abs().max().item<double>(), 1e-6) << "tensor " << i;
  }
}

// `n` more updates of both learners, then every learnable tensor of the two is the same.
void expect_same_after_updates(Agent& plain, Agent& other, int n) {
  for (int i = 0; i < n; ++i) {
    plain.learner().update(100);
    other.learner().update(100);
  }
  const auto a = plain.learner().state_tensors(), b = other.learner().state_tensors();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "tensor " << i;
}

// An update abandoned through the flag (a stop that must not wait) changes nothing: weights,
// optimiser state, the update count and every random stream are as before it, so the next
// update is the one an uninterrupted learner makes.
TEST(LearnerAbandon, AnAbandonedUpdateChangesNothingAndTheNextIsAsIfItNeverStarted) {
  const auto config = small_state_config({"prospec.prediction_loss=true", "prospec.cycle_loss=true",
                                          "prospec.cycle_batch=4", "prospec.virtual_trajectories=2",
                                          "sac.encoder_micro_batch=2"});
  Agent plain(config, toy_agent_spec(3)), abandoning(config, toy_agent_spec(3));
  fill(plain, 40);
  fill(abandoning, 40);
  plain.learner().update(100);
  abandoning.learner().update(100);
  const auto before = abandoning.learner().state_tensors();
  abandoning.abandon_flag().store(true);
  EXPECT_THROW(abandoning.learner().update(100), UpdateAbandoned);
  EXPECT_EQ(abandoning.learner().update_count(), 1);
  const auto after = abandoning.learner().state_tensors();
  ASSERT_EQ(before.size(), after.size());
  for (size_t i = 0; i < before.size(); ++i) EXPECT_TRUE(torch::equal(before[i], after[i])) << i;
  abandoning.abandon_flag().store(false);
  expect_same_after_updates(plain, abandoning, 3);
}

// A diverging learner (here: the auxiliary modules' rate at 1e30, the ProSpec losses on) is
// stopped at the first update whose loss or gradient norm is not finite, before that update's
// first optimiser step: it throws NonFiniteUpdate naming what was not finite, and every weight,
// optimiser state and the update count are those after the last finite update, all finite.
TEST(LearnerNonFinite, ADivergingUpdateThrowsBeforeItChangesAnything) {
  const auto config =
      small_state_config({"aux.lr=1e30", "prospec.prediction_loss=true", "prospec.cycle_loss=true",
                          "prospec.cycle_batch=4", "prospec.virtual_trajectories=2"});
  Agent agent(config, toy_agent_spec(3));
  fill(agent, 40);
  std::string message;
  std::vector<torch::Tensor> before;
  int64_t count_before = 0;
  for (int i = 0; i < 50 && message.empty(); ++i) {
    before = agent.learner().state_tensors();
    count_before = agent.learner().update_count();
    try {
      agent.learner().update(100);
    } catch (const NonFiniteUpdate& e) {
      message = e.what();
    }
  }
  ASSERT_FALSE(message.empty()) << "50 updates at lr 1e30 stayed finite: the test shows nothing";
  EXPECT_NE(message.find("auxiliary"), std::string::npos) << message;
  EXPECT_NE(message.find("update " + std::to_string(count_before)), std::string::npos) << message;
  EXPECT_NE(message.find("not applied"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(agent.learner().update_count(), count_before);
  const auto after = agent.learner().state_tensors();
  ASSERT_EQ(before.size(), after.size());
  for (size_t i = 0; i < after.size(); ++i) {
    EXPECT_TRUE(torch::equal(before[i], after[i])) << "tensor " << i << " changed";
    EXPECT_TRUE(torch::isfinite(after[i]).all().item<bool>()) << "tensor " << i << " not finite";
  }
}

// The critic's step itself diverging (critic rate 1e30, no auxiliary losses): the critic's loss
// was finite, its step was taken, and the actor's loss on the stepped critic is not. The actor
// and temperature steps are skipped, the rest of the update is done and counted, then it throws.
TEST(LearnerNonFinite, AnActorLossFoundNonFiniteSkipsOnlyTheActorAndTemperatureSteps) {
  Agent agent(small_state_config({"sac.critic_lr=1e30", "sac.actor_update_every_updates=1"}),
              toy_agent_spec(3));
  fill(agent, 40);
  std::string message;
  std::vector<torch::Tensor> actor_before;
  double alpha_before = 0;
  int64_t count_before = 0;
  for (int i = 0; i < 50 && message.empty(); ++i) {
    actor_before = copy_of(*agent.learner().actor());
    alpha_before = agent.learner().alpha();
    count_before = agent.learner().update_count();
    try {
      agent.learner().update(100);
    } catch (const NonFiniteUpdate& e) {
      message = e.what();
    }
  }
  ASSERT_FALSE(message.empty()) << "50 updates at critic lr 1e30 stayed finite";
  ASSERT_NE(message.find("actor"), std::string::npos) << "not the actor stage: " << message;
  EXPECT_NE(message.find("critic step (taken with finite values) was"), std::string::npos)
      << message;
  EXPECT_EQ(agent.learner().update_count(), count_before + 1) << "the update was not finished";
  EXPECT_TRUE(unchanged(actor_before, *agent.learner().actor())) << "the actor stepped";
  EXPECT_EQ(agent.learner().alpha(), alpha_before) << "the temperature stepped";
}

// The gradient norm train.csv reports (grad_norm) is measured with and without clipping: with a
// clip that never binds it is clip_grad_norm_'s figure and the updates are those of no clip.
TEST(LearnerGradientNorm, MeasuredWithoutAClipAsAClipThatNeverBindsMeasuresIt) {
  const auto unclipped = small_state_config({"sac.grad_clip_norm=0"});
  const auto loose = small_state_config({"sac.grad_clip_norm=1e12"});
  const auto tight = small_state_config({"sac.grad_clip_norm=1e-3"});
  Agent a(unclipped, toy_agent_spec(3)), b(loose, toy_agent_spec(3)), c(tight, toy_agent_spec(3));
  fill(a, 40);
  fill(b, 40);
  fill(c, 40);
  for (int i = 0; i < 3; ++i) {
    const auto sa = a.learner().update(100), sb = b.learner().update(100);
    ASSERT_TRUE(sa.count("grad_norm"));
    EXPECT_GT(sa.at("grad_norm"), 0.0);
    EXPECT_NEAR(sa.at("grad_norm"), sb.at("grad_norm"), 1e-5 * sb.at("grad_norm"));
  }
  const auto ta = a.learner().state_tensors(), tb = b.learner().state_tensors();
  for (size_t i = 0; i < ta.size(); ++i) EXPECT_TRUE(torch::equal(ta[i], tb[i])) << "tensor " << i;
  // A clip that binds reports the norm before it: the same first update's norm as no clip.
  Agent d(unclipped, toy_agent_spec(3));
  fill(d, 40);
  const double clipped = c.learner().update(100).at("grad_norm");
  const double free = d.learner().update(100).at("grad_norm");
  EXPECT_GT(free, 1e-3);  // the clip binds
  EXPECT_NEAR(clipped, free, 1e-5 * free);
}

// The flag raised from another thread at times spread over an update's length, as a signal
// handler does: wherever the update stops, it is as if it had not started (the random streams
// included: a restore missing would show in the updates after it).
TEST(LearnerAbandon, AbandonedAtAnyPointTheRunGoesOnAsIfUninterrupted) {
  const auto config = small_state_config({"prospec.prediction_loss=true", "prospec.cycle_loss=true",
                                          "prospec.cycle_batch=4", "prospec.virtual_trajectories=2",
                                          "sac.encoder_micro_batch=1", "sac.batch_size=64"});
  Agent plain(config, toy_agent_spec(3)), abandoning(config, toy_agent_spec(3));
  fill(plain, 40);
  fill(abandoning, 40);
  const auto start = std::chrono::steady_clock::now();
  plain.learner().update(100);
  const auto one_update = std::chrono::steady_clock::now() - start;
  abandoning.learner().update(100);
  int abandoned = 0;
  for (int attempt = 0; attempt < 24; ++attempt) {
    bool threw = false;
    std::thread worker([&] {
      try {
        abandoning.learner().update(100);
      } catch (const UpdateAbandoned&) {
        threw = true;
      }
    });
    std::this_thread::sleep_for(one_update * (attempt % 12) / 12);
    abandoning.abandon_flag().store(true);
    worker.join();
    abandoning.abandon_flag().store(false);
    if (threw) {
      ++abandoned;
    } else {
      plain.learner().update(100);  // it finished first: the plain one makes the same update
    }
    ASSERT_EQ(plain.learner().update_count(), abandoning.learner().update_count());
  }
  EXPECT_GT(abandoned, 0) << "no update was abandoned: the test says nothing";
  expect_same_after_updates(plain, abandoning, 2);
}

// Table 14: the target encoder every update (EMA 0.05), the Q targets every 2 (EMA 0.01).
TEST(LearnerSchedule, TargetEncoderEveryUpdateCriticTargetEverySecond) {
  Agent agent(small_state_config(), toy_agent_spec(3));
  fill(agent, 40);
  auto& l = agent.learner();
  ASSERT_EQ(l.config().sac.encoder_target_update_every_updates, 1);
  ASSERT_EQ(l.config().sac.critic_target_update_every_updates, 2);
  for (int update = 0; update < 4; ++update) {
    const auto encoder_target = copy_of(*l.target_encoder());
    const auto critic_target = copy_of(*l.target_critic());
    l.update(80);
    expect_ema(encoder_target, *l.encoder(), *l.target_encoder(), 0.05);
    if (update % 2 == 0) {
      expect_ema(critic_target, *l.critic(), *l.target_critic(), 0.01);
    } else {
      EXPECT_TRUE(unchanged(critic_target, *l.target_critic())) << "update " << update;
    }
  }
}

TEST(LearnerSchedule, EachTargetPeriodIsItsOwnValue) {
  Agent agent(small_state_config({"sac.encoder_target_update_every_updates=3",
                                  "sac.critic_target_update_every_updates=1"}),
              toy_agent_spec(3));
  fill(agent, 40);
  auto& l = agent.learner();
  for (int update = 0; update < 4; ++update) {
    const auto encoder_target = copy_of(*l.target_encoder());
    const auto critic_target = copy_of(*l.target_critic());
    l.update(80);
    expect_ema(critic_target, *l.critic(), *l.target_critic(), 0.01);
    if (update % 3 == 0) {
      expect_ema(encoder_target, *l.encoder(), *l.target_encoder(), 0.05);
    } else {
      EXPECT_TRUE(unchanged(encoder_target, *l.target_encoder())) << "update " << update;
    }
  }
}

// 1000 env steps of random actions are 500 agent steps at action repeat 2, 125 at 8, and
// 334 at 3 (rounded up).
TEST(LearnerSchedule, InitialExplorationCountsEnvSteps) {
  for (auto [repeat, agent_steps] : {std::pair{2, 500}, {8, 125}, {3, 334}}) {
    Config c = small_state_config(
        {"sac.initial_random_env_steps=1000", "env.action_repeat=" + std::to_string(repeat)});
    EXPECT_EQ(c.initial_random_agent_steps(), agent_steps);
    Agent agent(c, toy_agent_spec(3));
    fill(agent, agent_steps - 1);
    EXPECT_FALSE(agent.ready_to_update()) << "repeat " << repeat;
    agent.observe({0.1, -0.2}, 0.5, 1.0, observation(agent_steps), false);
    EXPECT_TRUE(agent.ready_to_update()) << "repeat " << repeat;
    EXPECT_EQ(agent.progress().env_steps, int64_t{agent_steps} * repeat);
  }
}

// The ramp-up's clock is the env step count the agent passes to the learner, not the learner's
// update count: 100 agent steps at repeat 2 and 25 at repeat 8 are both 200 env steps, the
// middle of a 400-env-step ramp-up, so lambda_c = exp(-5 (1 - 1/2)^2) in both, although the
// update counts differ fourfold.
TEST(LearnerSchedule, CycleRampUpCountsEnvStepsAtAnyActionRepeat) {
  for (auto [repeat, agent_steps] : {std::pair{2, 100}, {8, 25}}) {
    Config c = small_state_config({"env.action_repeat=" + std::to_string(repeat),
                                   "sac.initial_random_env_steps=0", "prospec.prediction_loss=true",
                                   "prospec.cycle_loss=true", "prospec.cycle_batch=4",
                                   "prospec.virtual_trajectories=2", "prospec.projection_hidden=16",
                                   "prospec.projection_dim=16", "prospec.dynamics_hidden=16",
                                   "prospec.cycle_rampup_end_env_steps=400"});
    Agent agent(c, toy_agent_spec(3));
    agent.begin_episode(observation(0));
    std::map<std::string, double> stats;
    for (int t = 1; t <= agent_steps; ++t) {
      agent.observe({0.1, -0.2}, 0.5, 1.0, observation(t), false);
      stats = agent.update();
    }
    ASSERT_EQ(agent.progress().env_steps, 200);
    EXPECT_EQ(agent.learner().update_count(), agent_steps);
    EXPECT_NEAR(stats.at("prospec/lambda_c"), std::exp(-1.25), 1e-12) << "repeat " << repeat;
  }
}

}  // namespace
}  // namespace prospec::core
