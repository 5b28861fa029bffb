// ProbeHead: trained on a replay of cartpole steps (random actions, the encoder fixed at its
// initialisation), it decodes the cart's {vx, y, z} from latents of episodes it never saw far
// better than the targets' mean. Cartpole because its 5-dimensional state fits in the small
// config's 16 latent dimensions, so a random encoder keeps the cart's velocity recoverable; the
// walker's 24 state dimensions squeezed through 16 layer-normalised ones do not (measured: the
// probe then explains too little even of its training data to bound anything).
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "prospec/agent/probe_head.h"
#include "prospec/core/agent.h"
#include "prospec/core/config.h"
#include "prospec/sim/environment.h"

namespace prospec::agent {
namespace {

struct Step {
  std::vector<float> state;
  std::vector<float> targets;  // {vx, y, z} of the cart
};

// Episodes of cartpole_swingup under uniform random actions, with the probe's targets; each
// episode's first step has no velocity target and is left out (as the runtime leaves a segment's
// first step out of the probe's held-out error).
std::vector<std::vector<Step>> episodes(uint64_t seed, int count, int length) {
  sim::EnvironmentOptions o;
  o.task = "cartpole_swingup";
  o.render = false;
  sim::Environment env(o);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const double dt = env.spec().control_timestep;
  std::vector<std::vector<Step>> out;
  for (int e = 0; e < count; ++e) {
    auto ts = env.reset(e == 0 ? std::optional<uint64_t>(seed) : std::nullopt);
    std::vector<Step> steps;
    double previous_x = ts.body_positions[0][0];  // the cart: cartpole's first body
    for (int n = 0; n < length && !ts.last; ++n) {
      const auto& p = ts.body_positions[0];
      if (n > 0) {
        steps.push_back({ts.state,
                         {static_cast<float>((p[0] - previous_x) / dt), static_cast<float>(p[1]),
                          static_cast<float>(p[2])}});
      }
      previous_x = p[0];
      ts = env.step({uniform(rng)});
    }
    out.push_back(std::move(steps));
  }
  return out;
}

// The small state config on cartpole_swingup, keeping the probe's targets as the runtime does.
core::Config probe_config() {
  auto config =
      core::load_config_file(std::string(PROSPEC_SOURCE_DIR) + "/test/agent/small_state.yaml");
  config.env.task = "cartpole_swingup";
  config.replay.store_body_positions = true;  // the extras, as the runtime sets it
  return config;
}

// Cartpole's dimensions, with the probe's targets as the replay's extras.
core::AgentSpec cartpole_probe_spec() {
  core::AgentSpec spec;
  spec.task = "cartpole_swingup";
  spec.state_dim = 5;
  spec.action_dim = 1;
  spec.action_low = {-1};
  spec.action_high = {1};
  spec.extras_dim = kProbeTargetDim;
  return spec;
}

TEST(ProbeHead, DecodesHeldOutLatentsFarBetterThanTheTargetsMean) {
  auto config = probe_config();
  config.replay.capacity = 4000;
  core::Agent agent(config, cartpole_probe_spec());
  for (const auto& episode : episodes(1, 8, 250)) {
    for (size_t n = 0; n < episode.size(); ++n) {
      core::AgentObservation obs;
      obs.state = episode[n].state;
      obs.extras = episode[n].targets;
      if (n == 0) {
        agent.begin_episode(obs);
      } else {
        agent.observe({0.0}, 0, 1, obs, n + 1 == episode.size());
      }
    }
  }
  ProbeHead probe(config.network.latent_dim, 128, 1e-3, 3);
  for (int i = 0; i < 2000; ++i) probe.train_step(agent.learner(), 64);

  // Held out: episodes of another seed, encoded by the same encoder.
  std::vector<Step> held_out;
  for (const auto& episode : episodes(2, 3, 250))
    held_out.insert(held_out.end(), episode.begin(), episode.end());
  double mean[3] = {0, 0, 0};
  for (const auto& s : held_out)
    for (int i = 0; i < 3; ++i) mean[i] += s.targets[i] / held_out.size();
  double error = 0, variance = 0;  // per target, as the probe's MSE
  torch::NoGradGuard no_grad;
  for (const auto& s : held_out) {
    auto z = agent.learner().encoder()->forward(torch::tensor(s.state).unsqueeze(0));
    auto decoded = probe.decode(z).squeeze(0);
    for (int i = 0; i < 3; ++i) {
      const double d = decoded[i].item<double>() - s.targets[i];
      error += d * d / (3.0 * held_out.size());
      variance += (s.targets[i] - mean[i]) * (s.targets[i] - mean[i]) / (3.0 * held_out.size());
    }
  }
  ASSERT_GT(variance, 0.1);  // the cart moves: there is something to decode
  // Predicting the held-out mean (the best constant) scores `variance`; below a quarter of it
  // the probe explains more than three quarters of what it decodes (R^2 > 0.75).
  EXPECT_LT(error, 0.25 * variance) << "variance " << variance;
}

// Steps whose targets were not recorded (NaN: loaded from a replay stored without them) are left
// out of the probe's step; a batch of nothing else changes nothing.
TEST(ProbeHead, LeavesOutStepsWithoutTargets) {
  const auto config = probe_config();
  core::Agent agent(config, cartpole_probe_spec());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto all = episodes(3, 1, 40);
  const auto& episode = all.front();
  for (size_t n = 0; n < episode.size(); ++n) {
    core::AgentObservation obs;
    obs.state = std::vector<float>(episode[n].state.begin(), episode[n].state.end());
    obs.extras.assign(kProbeTargetDim, nan);
    if (n == 0) {
      agent.begin_episode(obs);
    } else {
      agent.observe({0.0}, 0, 1, obs, n + 1 == episode.size());
    }
  }
  ProbeHead probe(config.network.latent_dim, 32, 1e-3, 3);
  const auto z = torch::zeros({1, config.network.latent_dim});
  const auto before = probe.decode(z);
  EXPECT_TRUE(std::isnan(probe.train_step(agent.learner(), 16)));
  EXPECT_TRUE(torch::equal(probe.decode(z), before));  // nothing to learn from: no step
  // With recorded targets in the replay too, the step trains on them and its loss is finite.
  for (size_t n = 0; n < episode.size(); ++n) {
    core::AgentObservation obs;
    obs.state = std::vector<float>(episode[n].state.begin(), episode[n].state.end());
    obs.extras = std::vector<float>(episode[n].targets.begin(), episode[n].targets.end());
    if (n == 0) {
      agent.begin_episode(obs);
    } else {
      agent.observe({0.0}, 0, 1, obs, n + 1 == episode.size());
    }
  }
  double loss = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 20 && std::isnan(loss); ++i) loss = probe.train_step(agent.learner(), 16);
  EXPECT_TRUE(std::isfinite(loss));
  EXPECT_FALSE(torch::equal(probe.decode(z), before));
}

}  // namespace
}  // namespace prospec::agent
