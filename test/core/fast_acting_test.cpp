// FastActing against the libtorch networks it replaces: the plan of ProspectivePlanner (chosen
// candidate, actions, latents, CQ) and the plain policy, to float rounding, over many random
// latents, generator seeds, k and t, stochastic and deterministic, both rollout policies; the
// generator's stream stays the one the libtorch path consumes. Then ActingModel with
// system.fast_acting on and off acts alike.
#include "prospec/core/fast_acting.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <tuple>

#include "prospec/core/acting_model.h"
#include "prospec/core/flow_dynamics.h"
#include "prospec/core/networks.h"
#include "prospec/core/sac_learner.h"

namespace prospec::core {
namespace {

constexpr int64_t kLatent = 50;
constexpr int64_t kAction = 6;

at::Generator generator(uint64_t seed) { return at::make_generator<at::CPUGeneratorImpl>(seed); }

double max_difference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

// The next draw of both generators is the same: both paths consumed the same stream.
void expect_same_stream(at::Generator& a, at::Generator& b) {
  EXPECT_TRUE(torch::randn({4}, a).equal(torch::randn({4}, b)));
}

struct Networks {
  Actor actor;
  Critic critic;
  FlowDynamics dynamics{kLatent, kAction, 64, 2.0};
  FastActing fast;

  explicit Networks(int64_t hidden)
      : actor(kLatent, kAction, sized(hidden)), critic(kLatent, kAction, sized(hidden)) {
    torch::NoGradGuard no_grad;
    // Non-zero coupling outputs (they start at zero) and a critic whose values differ between
    // candidates by more than rounding. Stronger couplings make the 6-step chain chaotic (scales
    // up to e^2 a step): float rounding then grows past any fixed tolerance on either path.
    for (auto& p : dynamics.parameters()) p.add_(0.05 * torch::randn_like(p));
    for (auto& p : critic->parameters()) p.add_(0.02 * torch::randn_like(p));
    fast.load(*actor, *critic, &dynamics);
  }
  static NetworkConfig sized(int64_t hidden) {
    NetworkConfig config;
    config.hidden_dim = hidden;
    return config;
  }
};

// The libtorch plan vs the fast one from the same latent and generator seed; whether they chose
// the same candidate.
bool expect_same_plan(Networks& n, const ProspectivePlanner& planner, const torch::Tensor& z,
                      bool deterministic, uint64_t seed) {
  auto gen_torch = generator(seed), gen_fast = generator(seed);
  const auto expected = planner.plan(z, *n.actor, *n.critic, n.dynamics, deterministic, gen_torch);
  const auto got = n.fast.plan(planner, z, deterministic, gen_fast);
  const std::string where = "k " + std::to_string(planner.candidates()) + " t " +
                            std::to_string(planner.horizon()) + " seed " + std::to_string(seed) +
                            (deterministic ? " deterministic" : " stochastic") +
                            (planner.rollout() == RolloutPolicy::kMean ? " mean" : " sample");
  if (got.latents.sizes() != expected.latents.sizes() ||
      got.actions.sizes() != expected.actions.sizes() || got.cq.sizes() != expected.cq.sizes()) {
    ADD_FAILURE() << where << ": shapes differ";
    return false;
  }
  EXPECT_LT(max_difference(got.actions, expected.actions), 2e-5) << where;
  const double latent_scale = 1 + expected.latents.abs().max().item<double>();
  EXPECT_LT(max_difference(got.latents, expected.latents), 1e-5 * latent_scale) << where;
  const double cq_scale = 1 + expected.cq.abs().max().item<double>();
  EXPECT_LT(max_difference(got.cq, expected.cq), 1e-5 * cq_scale) << where;
  // The same candidate, unless two CQs are within rounding of each other.
  if (got.best != expected.best) {
    EXPECT_LT(
        std::abs(expected.cq[got.best].item<double>() - expected.cq[expected.best].item<double>()),
        1e-5 * cq_scale)
        << where;
  }
  EXPECT_LT(max_difference(got.action, expected.actions[got.best][0]), 2e-5) << where;
  expect_same_stream(gen_torch, gen_fast);
  return got.best == expected.best;
}

TEST(FastActingTest, PlansAsTheLibtorchPlannerDoes) {
  torch::manual_seed(21);
  Networks n(128);
  int differing_best = 0, plans = 0;
  for (auto [k, t] : {std::tuple{3, 6}, {9, 3}, {1, 6}, {4, 0}, {2, 1}}) {
    for (auto rollout : {RolloutPolicy::kSample, RolloutPolicy::kMean}) {
      const ProspectivePlanner planner(k, t, 0.99, rollout);
      for (int trial = 0; trial < 12; ++trial) {
        const auto z = torch::tanh(2 * torch::randn({1, kLatent}));
        for (bool deterministic : {false, true}) {
          differing_best += !expect_same_plan(n, planner, z, deterministic, 100 + trial);
          ++plans;
        }
      }
    }
  }
  EXPECT_EQ(differing_best, 0) << "of " << plans << " plans";
}

// With a candidate temperature other than 1 (issue 26) and more candidates (k = 32).
TEST(FastActingTest, PlansAsTheLibtorchPlannerDoesWithACandidateTemperature) {
  torch::manual_seed(22);
  Networks n(128);
  int differing_best = 0, plans = 0;
  for (auto [k, temperature] : {std::tuple{5, 2.0}, {32, 0.5}, {3, 0.0}}) {
    const ProspectivePlanner planner(k, 3, 0.99, RolloutPolicy::kSample, temperature);
    for (int trial = 0; trial < 6; ++trial) {
      const auto z = torch::tanh(2 * torch::randn({1, kLatent}));
      for (bool deterministic : {false, true}) {
        differing_best += !expect_same_plan(n, planner, z, deterministic, 200 + trial);
        ++plans;
      }
    }
  }
  EXPECT_EQ(differing_best, 0) << "of " << plans << " plans";
}

// prospec.planner_pick random: both paths pick the same candidate (one draw each, from the
// acting generator after the rollouts' draws), every candidate gets picked over many plans,
// and the pick is not CQ's: the best candidate runs about 1/k of the time, not always.
TEST(FastActingTest, RandomPickIsTheSameDrawOnBothPathsAndUniform) {
  torch::manual_seed(23);
  Networks n(128);
  const int k = 4;
  const ProspectivePlanner planner(k, 3, 0.99, RolloutPolicy::kSample, 1.0, CandidatePick::kRandom);
  const ProspectivePlanner best(k, 3, 0.99, RolloutPolicy::kSample, 1.0, CandidatePick::kBest);
  std::vector<int> picked(k, 0);
  int picked_best = 0;
  const int plans = 400;
  for (int trial = 0; trial < plans; ++trial) {
    const auto z = torch::tanh(2 * torch::randn({1, kLatent}));
    EXPECT_TRUE(expect_same_plan(n, planner, z, false, 300 + trial)) << trial;
    auto gen = generator(300 + trial);
    const auto plan = planner.plan(z, *n.actor, *n.critic, n.dynamics, false, gen);
    ++picked[plan.best];
    picked_best += plan.best == plan.cq.argmax().item<int64_t>();
    EXPECT_TRUE(plan.action.equal(plan.actions[plan.best][0]));
  }
  for (int i = 0; i < k; ++i) EXPECT_GT(picked[i], plans / k / 2) << "candidate " << i;
  EXPECT_LT(picked_best, plans / 2) << "a random pick is the best candidate ~1/k of the time";
  EXPECT_EQ(parse_candidate_pick("best"), CandidatePick::kBest);
  EXPECT_EQ(parse_candidate_pick("random"), CandidatePick::kRandom);
  EXPECT_THROW(parse_candidate_pick("greedy"), std::invalid_argument);
  EXPECT_EQ(best.pick(), CandidatePick::kBest);
}

TEST(FastActingTest, PlansAsTheLibtorchPlannerDoesAtTable14Sizes) {
  torch::manual_seed(22);
  Networks n(1024);  // Table 14: actor and critic 1024 wide
  const ProspectivePlanner planner(3, 6, 0.99);
  for (int trial = 0; trial < 6; ++trial) {
    const auto z = torch::tanh(2 * torch::randn({1, kLatent}));
    for (bool deterministic : {false, true}) expect_same_plan(n, planner, z, deterministic, trial);
  }
}

// Several streams planned at once (N simulators feeding one agent): the fast batch equals the
// libtorch batch stream by stream, and without any draw (deterministic, mean rollout) each
// stream's plan is the plan of that stream alone.
TEST(FastActingTest, PlanBatchIsEachStreamsPlan) {
  torch::manual_seed(25);
  Networks n(128);
  const int64_t streams = 3;
  for (auto rollout : {RolloutPolicy::kSample, RolloutPolicy::kMean}) {
    const ProspectivePlanner planner(3, 4, 0.99, rollout);
    for (bool deterministic : {false, true}) {
      const auto z = torch::tanh(2 * torch::randn({streams, kLatent}));
      auto gen_torch = generator(7), gen_fast = generator(7);
      const auto expected =
          planner.plan_batch(z, *n.actor, *n.critic, n.dynamics, deterministic, gen_torch);
      const auto got = n.fast.plan_batch(planner, z, deterministic, gen_fast);
      ASSERT_EQ(expected.size(), static_cast<size_t>(streams));
      ASSERT_EQ(got.size(), static_cast<size_t>(streams));
      for (int64_t s = 0; s < streams; ++s) {
        EXPECT_LT(max_difference(got[s].actions, expected[s].actions), 2e-5) << "stream " << s;
        EXPECT_LT(max_difference(got[s].cq, expected[s].cq),
                  1e-5 * (1 + expected[s].cq.abs().max().item<double>()));
        EXPECT_EQ(got[s].best, expected[s].best);
        // Each stream's candidates start from its own latent.
        EXPECT_TRUE(expected[s].latents.select(1, 0).equal(z[s].expand({3, kLatent})));
        EXPECT_LT(max_difference(got[s].latents.select(1, 0), z[s].expand({3, kLatent})), 1e-7);
      }
      expect_same_stream(gen_torch, gen_fast);
      if (!deterministic || rollout != RolloutPolicy::kMean) continue;
      const ProspectivePlanner one(1, 4, 0.99, RolloutPolicy::kMean);  // draws nothing
      auto gen = generator(8);
      const auto batch = n.fast.plan_batch(one, z, true, gen);
      for (int64_t s = 0; s < streams; ++s) {
        const auto alone = n.fast.plan(one, z.narrow(0, s, 1), true, gen);
        EXPECT_LT(max_difference(batch[s].latents, alone.latents), 1e-6) << "stream " << s;
        EXPECT_LT(max_difference(batch[s].cq, alone.cq), 1e-5);
      }
    }
  }
  const auto z = torch::tanh(torch::randn({streams, kLatent}));
  auto gen = generator(9);
  const auto means = n.fast.policy_actions(z, true, gen);
  for (int64_t s = 0; s < streams; ++s) {
    EXPECT_LT(max_difference(means[s], n.actor->mean_action(z.narrow(0, s, 1))[0]), 2e-5);
  }
}

TEST(FastActingTest, PolicyActionIsTheActorsSampleOrMean) {
  torch::manual_seed(23);
  Networks n(128);
  torch::NoGradGuard no_grad;
  for (int trial = 0; trial < 20; ++trial) {
    const auto z = torch::tanh(2 * torch::randn({1, kLatent}));
    auto gen_torch = generator(trial), gen_fast = generator(trial);
    const auto sampled = n.actor->sample(z, gen_torch).action[0];
    EXPECT_LT(max_difference(n.fast.policy_actions(z, false, gen_fast)[0], sampled), 2e-5);
    expect_same_stream(gen_torch, gen_fast);
    const auto mean = n.actor->mean_action(z)[0];
    EXPECT_LT(max_difference(n.fast.policy_actions(z, true, gen_fast)[0], mean), 2e-5);
    expect_same_stream(gen_torch, gen_fast);  // the mean draws nothing
  }
}

TEST(FastActingTest, BadInputsAreRefused) {
  torch::manual_seed(24);
  Networks n(32);
  auto gen = generator(1);
  const ProspectivePlanner planner(3, 2, 0.99);
  EXPECT_THROW(n.fast.plan(planner, torch::zeros({2, kLatent}), false, gen), std::invalid_argument);
  EXPECT_THROW(n.fast.policy_actions(torch::zeros({1, kLatent + 1}), false, gen),
               std::invalid_argument);
  FastActing without_dynamics;
  without_dynamics.load(*n.actor, *n.critic, nullptr);
  EXPECT_FALSE(without_dynamics.can_plan());
  EXPECT_THROW(without_dynamics.plan(planner, torch::zeros({1, kLatent}), false, gen),
               std::logic_error);
}

// ActingModel with fast_acting on and off, synced from one learner: the same actions (the
// planner's and the plain policy's, stochastic and deterministic) for the same observations.
TEST(FastActingTest, ActingModelActsAlikeWithAndWithoutFastActing) {
  Config config = parse_config("");
  apply_overrides(config, {"env.observation=state", "network.hidden_dim=64",
                           "prospec.dynamics_hidden=32", "replay.capacity=100", "system.seed=3"});
  AgentSpec spec;
  spec.task = "toy";
  spec.state_dim = 5;
  spec.action_dim = 2;
  spec.action_low = {-1, -1};
  spec.action_high = {1, 1};
  Learner learner(config, spec);
  {
    torch::NoGradGuard no_grad;  // non-trivial dynamics, as after some training
    auto& dynamics = static_cast<torch::nn::Module&>(*learner.dynamics());
    for (auto& p : dynamics.parameters()) p.add_(0.2 * torch::randn_like(p));
  }
  ActingModel fast(config, spec);
  Config slow_config = config;
  slow_config.system.fast_acting = false;
  ActingModel slow(slow_config, spec);
  fast.sync_from(learner);
  slow.sync_from(learner);
  for (int step = 0; step < 20; ++step) {
    const auto obs = torch::randn({5});
    const bool deterministic = step % 3 == 0, with_planner = step % 4 != 1;
    const auto a = fast.act(obs, deterministic, with_planner);
    const auto b = slow.act(obs, deterministic, with_planner);
    ASSERT_EQ(a.action.size(), b.action.size());
    for (size_t i = 0; i < a.action.size(); ++i) EXPECT_NEAR(a.action[i], b.action[i], 2e-5);
    ASSERT_EQ(a.plan.has_value(), b.plan.has_value());
    if (a.plan) {
      EXPECT_EQ(a.plan->best, b.plan->best);
    }
  }
}

}  // namespace
}  // namespace prospec::core
