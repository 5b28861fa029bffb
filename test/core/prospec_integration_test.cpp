// The ProSpec components plugged into the learning core: the auxiliary objective trains the
// latent dynamics jointly with the critic, the acting copy plans with it, and checkpoints carry
// the objective's state (exact resume with ProSpec on).
#include <gtest/gtest.h>

#include <filesystem>

#include "prospec/core/agent.h"
#include "prospec/core/latent_dynamics.h"
#include "toy_agent_spec.h"

namespace prospec::core {
namespace {
namespace fs = std::filesystem;

Config prospec_config() {
  Config c = parse_config("");  // ProSpec on: planner, prediction and cycle losses
  apply_overrides(
      c, {"env.render_size=20", "env.image_size=16", "network.num_filters=4",
          "network.hidden_dim=32", "sac.batch_size=8", "sac.initial_random_env_steps=20",
          "replay.capacity=500", "prospec.dynamics_hidden=32", "prospec.projection_hidden=16",
          "prospec.projection_dim=16", "prospec.cycle_batch=4", "prospec.virtual_trajectories=2",
          "prospec.cycle_rampup_end_env_steps=0", "system.seed=5"});
  return c;
}

// Frames whose brightness follows a simple action-driven state: deterministic given actions.
struct ToyPixels {
  double x = 0.3;
  int t = 0;
  AgentObservation observation() const {
    AgentObservation o;
    o.image.assign(20 * 20 * 3, static_cast<uint8_t>(128 + 100 * x));
    for (size_t i = 0; i < o.image.size(); i += 7) o.image[i] = static_cast<uint8_t>(i + t);
    return o;
  }
  double step(const std::vector<double>& a) {
    x = 0.8 * x + 0.2 * a[0] * a[1];
    ++t;
    return x;
  }
  bool last() const { return t % 8 == 0; }
};

std::map<std::string, double> train(Agent& agent, ToyPixels& env, int steps) {
  std::map<std::string, double> stats;
  for (int i = 0; i < steps; ++i) {
    if (env.t % 8 == 0) agent.begin_episode(env.observation());
    auto action = agent.act(false).action;
    const double r = env.step(action);
    agent.observe(action, r, 1.0, env.observation(), env.last());
    auto s = agent.update();
    if (!s.empty()) stats = s;
    agent.sync();
  }
  return stats;
}

// Latents from two passes of the encoder (a batch of one and a batch of several, or the agent's
// and a direct call) agree to float rounding, not bit for bit: batched and single kernels sum
// in different orders (libtorch 2.6 on Debian 13 differed beyond allclose's default atol of
// 1e-8 on latents near 0). 1e-5 is the bound the actions of the same passes are held to.
bool same_latent(const torch::Tensor& a, const torch::Tensor& b) {
  return torch::allclose(a, b, /*rtol=*/1e-5, /*atol=*/1e-5);
}

TEST(ProSpecIntegrationTest, AuxiliaryLossTrainsDynamicsAndPlannerActs) {
  Agent agent(prospec_config(), toy_agent_spec(0));
  ASSERT_NE(agent.learner().auxiliary(), nullptr);
  ASSERT_TRUE(agent.acting().planner_enabled());
  auto dynamics = agent.learner().dynamics();
  std::vector<torch::Tensor> before;
  for (const auto& p : static_cast<torch::nn::Module&>(*dynamics).parameters()) {
    before.push_back(p.detach().clone());
  }
  ToyPixels env;
  auto stats = train(agent, env, 24);
  EXPECT_TRUE(stats.count("aux_loss"));
  EXPECT_TRUE(stats.count("prospec/pred_loss"));
  EXPECT_TRUE(std::isfinite(stats["critic_loss"]));
  bool changed = false;
  auto after = static_cast<torch::nn::Module&>(*dynamics).parameters();
  for (size_t i = 0; i < before.size(); ++i) changed |= !torch::equal(before[i], after[i]);
  EXPECT_TRUE(changed) << "the auxiliary objective did not train the dynamics";
  agent.begin_evaluation_episode(env.observation());
  auto result = agent.act(true);
  ASSERT_TRUE(result.plan.has_value());
  EXPECT_EQ(result.plan->latents.sizes(), (std::vector<int64_t>{3, 7, 50}));  // k=3, t=6
  EXPECT_EQ(result.action.size(), 2u);
}

// The evaluation protocol's two modes: the policy mean with the planner off (the paper's
// default), and the planner with candidate 0 the mean.
TEST(ProSpecIntegrationTest, EvaluationActsWithThePolicyOrThePlanner) {
  Agent agent(prospec_config(), toy_agent_spec(0));
  ToyPixels env;
  train(agent, env, 24);
  agent.begin_evaluation_episode(env.observation());
  const auto policy = agent.act(true, false);
  EXPECT_FALSE(policy.plan.has_value());
  const auto planned = agent.act(true, true);
  ASSERT_TRUE(planned.plan.has_value());
  // The plain policy's action is the actor's mean on the acting copy's latent.
  torch::NoGradGuard no_grad;
  FrameStack frames(3, 20, 20);  // what begin_evaluation_episode made of the same frame
  frames.reset(env.observation().image);
  const auto z = agent.acting().encode(frames.stacked());
  const auto mean = agent.learner().actor()->mean_action(z)[0].to(torch::kFloat64);
  ASSERT_EQ(policy.action.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(policy.action[i], mean[i].item<double>(), 1e-6);
  // Each result carries the latent it acted from: the encoder's (the plan's z_0 when planned).
  ASSERT_TRUE(policy.latent.defined());
  EXPECT_TRUE(same_latent(policy.latent, z[0]));
  EXPECT_TRUE(same_latent(planned.latent, z[0]));
  EXPECT_TRUE(same_latent(planned.plan->latents[0][0], z[0]));
}

// prospec.planner_start_env_steps: training actions are the policy's own draws until then (as
// ProSpec-NP's), the planner's from then on; evaluation plans whenever it is asked to.
TEST(ProSpecIntegrationTest, PlannerCollectsDataFromItsStartStep) {
  Config c = prospec_config();
  const int64_t start = 30 * c.env.action_repeat;  // after 30 agent steps
  apply_overrides(c, {"prospec.planner_start_env_steps=" + std::to_string(start)});
  Agent agent(c, toy_agent_spec(0));
  ToyPixels env;
  train(agent, env, 24);  // past the initial random steps, before the planner's start
  ASSERT_GT(agent.progress().agent_steps, c.initial_random_agent_steps());
  ASSERT_LT(agent.progress().env_steps, start);
  const auto before = agent.act(false);
  EXPECT_FALSE(before.plan.has_value());
  EXPECT_TRUE(before.latent.defined());  // the policy acted, not the random exploration
  train(agent, env, 6);
  ASSERT_EQ(agent.progress().env_steps, start);
  EXPECT_TRUE(agent.act(false).plan.has_value());
  EXPECT_FALSE(agent.act(false, false).plan.has_value());  // the policy when asked for it
}

// Before the start, evaluation still plans when asked to (the protocol's planner-on mode).
TEST(ProSpecIntegrationTest, EvaluationPlansBeforeThePlannersStartStep) {
  Config c = prospec_config();
  apply_overrides(c, {"prospec.planner_start_env_steps=1000000"});
  Agent agent(c, toy_agent_spec(0));
  ToyPixels env;
  train(agent, env, 24);
  agent.begin_evaluation_episode(env.observation());
  EXPECT_TRUE(agent.act(true, true).plan.has_value());
  EXPECT_FALSE(agent.act(true, false).plan.has_value());
}

// Several streams (simulators) acted on at once: each keeps its own frame stack, and the batched
// pass gives each stream what acting on it alone gives (compared where nothing is drawn: the
// policy mean, and the planner's candidate 0, the mean, from the stream's own latent).
TEST(ProSpecIntegrationTest, SeveralStreamsActInOneBatch) {
  Agent agent(prospec_config(), toy_agent_spec(0));
  ToyPixels env;
  train(agent, env, 24);
  ToyPixels other;
  other.x = -0.6;
  other.t = 3;
  agent.begin_evaluation_episode(env.observation(), 0);
  agent.begin_evaluation_episode(other.observation(), 2);
  const auto alone0 = agent.act(true, false, 0), alone2 = agent.act(true, false, 2);
  EXPECT_NE(alone0.action, alone2.action);  // two observations, two actions
  // Policy requests of both streams and a planner request, in one call: two batches.
  const auto batch = agent.act({{2, true, false}, {0, true, false}});
  ASSERT_EQ(batch.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(batch[0].action[i], alone2.action[i], 1e-6);
    EXPECT_NEAR(batch[1].action[i], alone0.action[i], 1e-6);
  }
  const auto planned = agent.act({{0, true, true}, {2, true, true}});
  ASSERT_TRUE(planned[0].plan && planned[1].plan);
  EXPECT_TRUE(same_latent(planned[0].plan->latents[0][0], alone0.latent));
  EXPECT_TRUE(same_latent(planned[1].plan->latents[0][0], alone2.latent));
  for (int i = 0; i < 2; ++i) {  // candidate 0's first action: the stream's policy mean
    EXPECT_NEAR(planned[1].plan->actions[0][0][i].item<double>(), alone2.action[i], 1e-5);
  }
  EXPECT_THROW(agent.act({{0, true, false}, {0, true, true}}), std::invalid_argument);  // twice
  EXPECT_THROW(agent.act(true, false, 1), std::logic_error);  // stream 1 never began
  EXPECT_THROW(agent.act(true, false, ReplayBuffer::kMaxStreams), std::invalid_argument);
}

TEST(ProSpecIntegrationTest, ResumeIsExactWithTheAuxiliaryObjective) {
  const auto dir =
      (fs::temp_directory_path() / ("prospec_aux_ckpt_" + std::to_string(::getpid()))).string();
  Agent a(prospec_config(), toy_agent_spec(0));
  ToyPixels env;
  train(a, env, 24);  // 3 episodes
  a.save_checkpoint(dir, true);
  ToyPixels env_at_save = env;
  train(a, env, 16);
  Agent b(prospec_config(), toy_agent_spec(0));
  b.load_checkpoint(dir);
  train(b, env_at_save, 16);
  auto ta = a.learner().state_tensors(), tb = b.learner().state_tensors();
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) EXPECT_TRUE(torch::equal(ta[i], tb[i])) << "tensor " << i;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace prospec::core
