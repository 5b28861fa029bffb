// The probe's binding to the agent: which body it decodes (and the one-line refusals), and the
// step's real latent handed to the torch-free ImaginationProbe: the acted-on latent when the
// action came with one, else the acting encoder's latent now. The imagined tracks through the
// binding's ImagineFn are test_agent_runtime's (RealisedTracks...).
#include "prospec/agent/probe_binding.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <stdexcept>
#include <string>

#include "prospec/core/agent.h"
#include "prospec/core/sac_learner.h"
#include "prospec/sim/environment.h"

namespace prospec::agent {
namespace {

core::TaskDescription walker() {
  sim::EnvironmentOptions o;
  o.task = "walker_walk";
  o.render = false;
  return sim::Environment(o).spec();
}

TEST(ProbeBinding, TheProbeBodyIsNamedOrTheFirstAndAnUnknownOneIsRefusedInOneLine) {
  auto task = walker();
  ASSERT_GE(task.body_names.size(), 2u);
  EXPECT_EQ(probe_body_index(task, ""), 0);
  EXPECT_EQ(probe_body_index(task, task.body_names[1]), 1);
  try {
    probe_body_index(task, "no_such_body");
    FAIL() << "an unknown body was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'no_such_body'"), std::string::npos) << e.what();
  }
  task.body_names.clear();
  EXPECT_THROW(probe_body_index(task, ""), std::invalid_argument);
}

TEST(ProbeBinding, TheStepLatentIsTheActedOnOneElseTheEncodersNow) {
  const auto task = walker();
  auto config =
      core::load_config_file(std::string(PROSPEC_SOURCE_DIR) + "/test/agent/small_state.yaml");
  core::Agent agent(config, core::agent_spec(task));
  sim::EnvironmentOptions o;
  o.task = "walker_walk";
  o.render = false;
  sim::Environment env(o);
  core::AgentObservation obs;
  obs.state = env.reset(7).state;
  agent.begin_episode(obs);
  const auto now = agent.latent_now();
  const Latent encoded = step_latent(agent, nullptr);
  ASSERT_EQ(static_cast<int64_t>(encoded.size()), config.network.latent_dim);
  for (int64_t i = 0; i < now.numel(); ++i)
    EXPECT_FLOAT_EQ(encoded[i], now.reshape({-1})[i].item<float>());
  core::ActResult acted;
  acted.latent = torch::arange(config.network.latent_dim, torch::kFloat32);
  const Latent chosen = step_latent(agent, &acted);
  ASSERT_EQ(static_cast<int64_t>(chosen.size()), config.network.latent_dim);
  for (size_t i = 0; i < chosen.size(); ++i) EXPECT_EQ(chosen[i], static_cast<float>(i));
  core::ActResult random;  // initial random actions carry no latent
  EXPECT_EQ(step_latent(agent, &random), encoded);
}

}  // namespace
}  // namespace prospec::agent
