// ProspectivePlanner (Algorithm 1): argmax of CQ on hand-built critics, k = 1 is the plain
// policy, the returned trajectories are the dynamics' and the policy's, nothing is trained.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "prospec/core/flow_dynamics.h"
#include "prospec/core/networks.h"
#include "prospec/core/prospec_factory.h"
#include "prospec/core/prospective_planner.h"

namespace prospec::core {
namespace {

constexpr int64_t kLatent = 50;
constexpr int64_t kAction = 6;
constexpr double kGamma = 0.99;

NetworkConfig small_networks() {
  NetworkConfig config;
  config.hidden_dim = 64;
  return config;
}

at::Generator generator(uint64_t seed) { return at::make_generator<at::CPUGeneratorImpl>(seed); }

// Makes both Q heads compute Q(z, a) = x[input_index] + offset, with x = [z, a], as long as that
// stays positive (it passes through the ReLUs as hidden unit 0, every other weight is zero).
void make_linear_critic(CriticImpl& critic, int64_t input_index, double offset) {
  torch::NoGradGuard no_grad;
  for (auto& p : critic.parameters()) p.zero_();
  for (const auto& module : critic.modules(/*include_self=*/false)) {
    auto* linear = module->as<torch::nn::Linear>();
    if (linear == nullptr) continue;
    if (linear->weight.size(1) == kLatent + kAction) {  // first layer
      linear->weight[0][input_index] = 1.0;
      linear->bias[0] = offset;
    } else {
      linear->weight[0][0] = 1.0;
    }
  }
}

struct Fixture {
  Actor actor{kLatent, kAction, small_networks()};
  Critic critic{kLatent, kAction, small_networks()};
  FlowDynamics dynamics{kLatent, kAction, 32, 2.0};
  torch::Tensor z = torch::tanh(torch::randn({1, kLatent}));

  Fixture() {
    torch::NoGradGuard no_grad;
    for (auto& p : dynamics.parameters()) p.add_(0.1 * torch::randn_like(p));
  }
};

TEST(ProspectivePlannerTest, HandBuiltCriticOnActionsPicksTheArgmaxOfCq) {
  torch::manual_seed(1);
  Fixture f;
  make_linear_critic(*f.critic, kLatent + 0, 2.0);  // Q = a_0 + 2 > 0 for a in (-1, 1)
  ProspectivePlanner planner(9, 3, kGamma);
  const auto result = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, false, generator(3));
  ASSERT_EQ(result.latents.sizes(), (std::vector<int64_t>{9, 4, kLatent}));
  ASSERT_EQ(result.actions.sizes(), (std::vector<int64_t>{9, 4, kAction}));
  ASSERT_EQ(result.cq.sizes(), (std::vector<int64_t>{9}));
  // CQ_i = sum_j gamma^j (a_ij0 + 2), computed independently from the returned actions.
  auto expected = torch::zeros({9});
  for (int64_t j = 0; j < 4; ++j) {
    expected += std::pow(kGamma, j) * (result.actions.select(1, j).select(1, 0) + 2.0);
  }
  EXPECT_LT((result.cq - expected).abs().max().item<double>(), 1e-4);
  EXPECT_EQ(result.best, expected.argmax().item<int64_t>());
  EXPECT_TRUE(result.action.equal(result.actions[result.best][0]));
  // The candidates differ, so the choice is a real one.
  EXPECT_GT((result.cq.max() - result.cq.min()).item<double>(), 1e-3);
}

TEST(ProspectivePlannerTest, HorizonZeroPicksTheCandidateWithTheHighestQ) {
  torch::manual_seed(2);
  Fixture f;
  make_linear_critic(*f.critic, kLatent + 2, 2.0);  // Q = a_2 + 2
  ProspectivePlanner planner(16, 0, kGamma);
  const auto result = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, false, generator(4));
  const auto first = result.actions.select(1, 0);
  EXPECT_EQ(result.best, first.select(1, 2).argmax().item<int64_t>());
  EXPECT_FLOAT_EQ(result.action[2].item<float>(), first.select(1, 2).max().item<float>());
}

TEST(ProspectivePlannerTest, ScoresImaginedLatentsOfTheDynamics) {
  torch::manual_seed(3);
  Fixture f;
  make_linear_critic(*f.critic, 7, 20.0);  // Q = z_7 + 20 (positive for these latents)
  ProspectivePlanner planner(5, 4, kGamma);
  const auto result = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, false, generator(5));
  torch::NoGradGuard no_grad;
  auto expected = torch::zeros({5});
  for (int64_t j = 0; j <= 4; ++j) {
    const auto zj = result.latents.select(1, j);
    ASSERT_TRUE((zj.select(1, 7) + 20 > 0).all().item<bool>());
    expected += std::pow(kGamma, j) * (zj.select(1, 7) + 20.0);
    if (j < 4) {  // z_{j+1} = h(z_j, a_j)
      const auto next = f.dynamics.forward(zj, result.actions.select(1, j));
      EXPECT_LT((next - result.latents.select(1, j + 1)).abs().max().item<double>(), 1e-5);
    }
  }
  EXPECT_TRUE(result.latents.select(1, 0).equal(f.z.expand({5, kLatent})));
  EXPECT_LT((result.cq - expected).abs().max().item<double>(), 1e-3);
  EXPECT_EQ(result.best, expected.argmax().item<int64_t>());
}

TEST(ProspectivePlannerTest, SingleCandidateIsExactlyThePlainPolicy) {
  torch::manual_seed(4);
  Fixture f;
  ProspectivePlanner planner(1, 6, kGamma);
  for (uint64_t seed : {11u, 12u, 13u}) {
    const auto planned = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, false, generator(seed));
    const auto plain = f.actor->sample(f.z, generator(seed)).action;
    EXPECT_TRUE(planned.action.equal(plain[0])) << "seed " << seed;
    EXPECT_EQ(planned.best, 0);
  }
  const auto evaluated = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, true, generator(1));
  EXPECT_TRUE(evaluated.action.equal(f.actor->mean_action(f.z)[0]));
}

TEST(ProspectivePlannerTest, DeterministicModeMakesCandidateZeroThePolicyMean) {
  torch::manual_seed(5);
  Fixture f;
  ProspectivePlanner planner(4, 2, kGamma, RolloutPolicy::kMean);
  const auto result = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, true, generator(6));
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(result.actions[0][0].equal(f.actor->mean_action(f.z)[0]));
  // Later steps follow the mean policy at the imagined latents.
  for (int64_t j = 1; j <= 2; ++j) {
    const auto expected = f.actor->mean_action(result.latents.select(1, j));
    EXPECT_LT((result.actions.select(1, j) - expected).abs().max().item<double>(), 1e-6);
  }
  // Same generator state, same plan.
  const auto again = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, true, generator(6));
  EXPECT_TRUE(again.actions.equal(result.actions));
}

TEST(ProspectivePlannerTest, TrainsNothing) {
  torch::manual_seed(6);
  Fixture f;
  ProspectivePlanner planner(3, 6, kGamma);
  const auto z = f.z.clone().requires_grad_(true);
  const auto result = planner.plan(z, *f.actor, *f.critic, f.dynamics, false, generator(7));
  for (const auto& t : {result.action, result.latents, result.actions, result.cq}) {
    EXPECT_FALSE(t.requires_grad());
  }
  for (auto* module : std::vector<torch::nn::Module*>{f.actor.get(), f.critic.get(), &f.dynamics}) {
    for (const auto& p : module->parameters()) EXPECT_FALSE(p.grad().defined());
  }
}

TEST(ProspectivePlannerTest, ParamsChangeBetweenActionsAndBadValuesChangeNothing) {
  torch::manual_seed(7);
  Fixture f;
  ProspectivePlanner planner(3, 6, kGamma);
  planner.set_params(9, 3);
  EXPECT_EQ(planner.candidates(), 9);
  EXPECT_EQ(planner.horizon(), 3);
  auto result = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, false, generator(1));
  EXPECT_EQ(result.latents.sizes(), (std::vector<int64_t>{9, 4, kLatent}));
  EXPECT_THROW(planner.set_params(0, 3), std::invalid_argument);
  EXPECT_THROW(planner.set_params(3, -1), std::invalid_argument);
  EXPECT_THROW(planner.set_params(kMaxPlannerCandidates + 1, 3), std::invalid_argument);
  EXPECT_THROW(planner.set_params(3, kMaxPlannerHorizon + 1), std::invalid_argument);
  EXPECT_EQ(planner.candidates(), 9);
  EXPECT_EQ(planner.horizon(), 3);
  EXPECT_THROW(ProspectivePlanner(3, 6, 0.0), std::invalid_argument);
  EXPECT_THROW(ProspectivePlanner(3, 6, 1.5), std::invalid_argument);
  EXPECT_THROW(planner.plan(torch::zeros({2, kLatent}), *f.actor, *f.critic, f.dynamics, false,
                            kNoGenerator),
               std::invalid_argument);
  EXPECT_THROW(parse_rollout_policy("greedy"), std::invalid_argument);
}

// The candidate temperature T scales the std of the first actions' Gaussian: from the same
// draws, atanh(first action) - mu is T times that of the policy's sample; T = 0 gives the mean.
// Evaluation's candidate 0 stays the mean at any T.
TEST(ProspectivePlannerTest, CandidateTemperatureScalesTheFirstActionsSpread) {
  torch::manual_seed(7);
  Fixture f;
  torch::NoGradGuard no_grad;
  const auto mu = f.actor->forward(f.z).first;  // [1, A]
  auto offsets = [&](double temperature, bool deterministic) {
    ProspectivePlanner planner(5, 2, kGamma, RolloutPolicy::kSample, temperature);
    const auto r = planner.plan(f.z, *f.actor, *f.critic, f.dynamics, deterministic, generator(9));
    return torch::atanh(r.actions.select(1, 0).clamp(-1 + 1e-6, 1 - 1e-6)) - mu;  // [k, A]
  };
  const auto policy = offsets(1.0, false), wide = offsets(2.5, false);
  EXPECT_GT(policy.abs().max().item<double>(), 0.05);
  EXPECT_LT((wide - 2.5 * policy).abs().max().item<double>(), 1e-3);
  EXPECT_LT(offsets(0.0, false).abs().max().item<double>(), 1e-4);  // every candidate the mean
  const auto evaluated = offsets(2.5, true);
  EXPECT_LT(evaluated[0].abs().max().item<double>(), 1e-4);
  EXPECT_GT(evaluated.narrow(0, 1, 4).abs().max().item<double>(), 0.05);
  EXPECT_THROW(ProspectivePlanner(3, 6, kGamma, RolloutPolicy::kSample, -1), std::invalid_argument);
}

TEST(ProspectivePlannerTest, FactoryUsesTheConfig) {
  ProSpecConfig config;
  auto planner = make_prospective_planner(config, 0.99);
  EXPECT_EQ(planner.candidates(), 3);  // Table 14 k
  EXPECT_EQ(planner.horizon(), 6);     // Table 14 t
  EXPECT_EQ(planner.rollout(), RolloutPolicy::kSample);
  EXPECT_EQ(planner.temperature(), 1.0);
  config.planner_rollout_policy = "mean";
  config.planner_candidate_temperature = 2.0;
  EXPECT_EQ(make_prospective_planner(config, 0.99).rollout(), RolloutPolicy::kMean);
  EXPECT_EQ(make_prospective_planner(config, 0.99).temperature(), 2.0);
}

}  // namespace
}  // namespace prospec::core
