// FlowDynamics (the FDM): exact inverse, orthogonality of W (also after training), bounded
// scales, batch independence and input checks.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <limits>
#include <memory>

#include "prospec/core/flow_dynamics.h"

namespace prospec::core {
namespace {

constexpr int64_t kLatent = 50;
constexpr int64_t kAction = 6;
constexpr int64_t kBatch = 64;

// A flow whose couplings are not the identity (the constructor zero-inits the last layers).
// Exactness is checked in double precision, where float rounding cannot hide a wrong inverse;
// the float checks use tolerances scaled to float epsilon times the values' magnitude.
std::shared_ptr<FlowDynamics> make_random_flow(torch::Dtype dtype = torch::kDouble,
                                               double scale_bound = 2.0) {
  auto flow = std::make_shared<FlowDynamics>(kLatent, kAction, 64, scale_bound);
  flow->to(dtype);
  torch::NoGradGuard no_grad;
  for (auto& p : flow->parameters()) p.add_(0.3 * torch::randn_like(p));
  return flow;
}

torch::Tensor random_latents(int64_t batch, torch::Dtype dtype = torch::kDouble) {
  return torch::tanh(torch::randn({batch, kLatent}, dtype));
}
torch::Tensor random_actions(int64_t batch, torch::Dtype dtype = torch::kDouble) {
  return torch::rand({batch, kAction}, dtype) * 2 - 1;
}

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

double orthogonality_error(FlowDynamics& flow) {
  const auto w = flow.orthogonal_weight();
  return max_abs(torch::matmul(w, w.t()) - torch::eye(kLatent - kAction, w.options()));
}

TEST(FlowDynamicsTest, OutputHasLatentShapeAndActionHalfFirst) {
  torch::manual_seed(1);
  const auto holder = make_random_flow();
  auto& flow = *holder;
  const auto z = random_latents(kBatch);
  const auto a = random_actions(kBatch);
  const auto z_next = flow.forward(z, a);
  ASSERT_EQ(z_next.sizes(), (std::vector<int64_t>{kBatch, kLatent}));
  // The first d entries are the coupled action: with a different action they change.
  const auto other = flow.forward(z, random_actions(kBatch));
  EXPECT_GT(max_abs(z_next.narrow(1, 0, kAction) - other.narrow(1, 0, kAction)), 1e-3);
}

TEST(FlowDynamicsTest, InverseRecoversActionAndProjectedLatentExactly) {
  torch::manual_seed(2);
  const auto holder = make_random_flow();
  auto& flow = *holder;
  const auto z = random_latents(kBatch);
  const auto a = random_actions(kBatch);
  const auto w = flow.orthogonal_weight();
  auto [z_proj, a_back] = flow.uncouple(flow.forward(z, a));
  EXPECT_LT(max_abs(a_back - a), 1e-12);
  EXPECT_LT(max_abs(z_proj - flow.project(z, w)), 1e-12);
}

TEST(FlowDynamicsTest, FloatInverseIsExactToFloatPrecision) {
  torch::manual_seed(12);
  const auto holder = make_random_flow(torch::kFloat);
  auto& flow = *holder;
  const auto z = random_latents(kBatch, torch::kFloat);
  const auto a = random_actions(kBatch, torch::kFloat);
  const auto z_next = flow.forward(z, a);
  auto [z_proj, a_back] = flow.uncouple(z_next);
  // Rounding of y = x * exp(s) + t and back is a few eps times |y| * exp(-s).
  const double scale = 1.0 + max_abs(z_next) * std::exp(2.0);
  const double eps = std::numeric_limits<float>::epsilon();
  EXPECT_LT(max_abs(a_back - a), 64 * eps * scale);
  EXPECT_LT(max_abs(z_proj - flow.project(z, flow.orthogonal_weight())), 64 * eps * scale);
}

TEST(FlowDynamicsTest, InverseErrorIsExactlyThePartOutsideTheRowSpaceOfW) {
  torch::manual_seed(3);
  const auto holder = make_random_flow();
  auto& flow = *holder;
  const auto z = random_latents(kBatch);
  const auto a = random_actions(kBatch);
  const auto w = flow.orthogonal_weight();
  auto [z_back, a_back] = flow.inverse(flow.forward(z, a));
  EXPECT_LT(max_abs(a_back - a), 1e-12);
  const auto outside = z - torch::matmul(z, w.t()).matmul(w);  // (I - W^T W) z
  EXPECT_LT(max_abs((z - z_back) - outside), 1e-12);
  // Generic latents do have a part outside the (D-d)-dim row space: the error is not zero...
  EXPECT_GT(max_abs(outside), 1e-2);
  // ...and a latent inside the row space comes back exactly.
  const auto inside = torch::matmul(torch::randn({kBatch, kLatent - kAction}, w.options()), w);
  auto [inside_back, unused] = flow.inverse(flow.forward(inside, a));
  EXPECT_LT(max_abs(inside_back - inside), 1e-12);
}

TEST(FlowDynamicsTest, WeightIsOrthogonalForAnyParameterValue) {
  torch::manual_seed(4);
  const auto holder = make_random_flow(torch::kFloat);
  auto& flow = *holder;
  EXPECT_LT(orthogonality_error(flow), 2e-6);
  {
    torch::NoGradGuard no_grad;
    // A badly scaled, far from orthogonal V.
    flow.named_parameters()["v"].copy_(torch::randn({kLatent - kAction, kLatent}) * 7 + 0.5);
  }
  EXPECT_LT(orthogonality_error(flow), 2e-6);
}

TEST(FlowDynamicsTest, StaysOrthogonalAndExactlyInvertibleAfterManyAdamSteps) {
  torch::manual_seed(5);
  const auto holder = make_random_flow(torch::kFloat);
  auto& flow = *holder;
  const auto v_start = flow.named_parameters()["v"].detach().clone();
  const auto w_start = flow.orthogonal_weight().detach().clone();
  torch::optim::Adam adam(flow.parameters(), torch::optim::AdamOptions(1e-2));
  const auto target = torch::randn({32, kLatent});
  for (int step = 0; step < 300; ++step) {
    const auto z = random_latents(32, torch::kFloat);
    const auto loss = (flow.forward(z, random_actions(32, torch::kFloat)) - target).pow(2).mean();
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  // The optimizer did move V a lot, W is still orthogonal and the inverse still exact.
  EXPECT_GT(max_abs(flow.named_parameters()["v"] - v_start), 0.1);
  EXPECT_GT(max_abs(flow.orthogonal_weight() - w_start), 0.05);
  EXPECT_LT(orthogonality_error(flow), 2e-6);
  torch::NoGradGuard no_grad;
  EXPECT_LT(orthogonality_error(flow), 2e-6);  // the no-grad cache saw the update too
  // The trained flow is still exactly invertible (checked in double, the same weights).
  flow.to(torch::kDouble);
  const auto z = random_latents(kBatch);
  const auto a = random_actions(kBatch);
  auto [z_proj, a_back] = flow.uncouple(flow.forward(z, a));
  EXPECT_LT(max_abs(a_back - a), 1e-12);
  EXPECT_LT(max_abs(z_proj - flow.project(z, flow.orthogonal_weight())), 1e-12);
}

TEST(FlowDynamicsTest, NoGradWeightCacheFollowsParameterUpdates) {
  torch::manual_seed(6);
  const auto holder = make_random_flow(torch::kFloat);
  auto& flow = *holder;
  torch::NoGradGuard no_grad;
  const auto before = flow.orthogonal_weight().clone();
  EXPECT_TRUE(flow.orthogonal_weight().equal(before));  // cached, unchanged
  flow.named_parameters()["v"].add_(0.5 * torch::randn({kLatent - kAction, kLatent}));
  const auto after = flow.orthogonal_weight();
  EXPECT_GT(max_abs(after - before), 1e-3);
  EXPECT_LT(max_abs(torch::matmul(after, after.t()) - torch::eye(kLatent - kAction)), 2e-6);
}

TEST(FlowDynamicsTest, GradientsReachEveryParameter) {
  torch::manual_seed(7);
  const auto holder = make_random_flow();
  auto& flow = *holder;
  const auto z = random_latents(16).requires_grad_(true);
  flow.forward(z, random_actions(16)).pow(2).sum().backward();
  for (const auto& p : flow.named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0) << p.key();
  }
  EXPECT_GT(z.grad().abs().sum().item<double>(), 0);
}

TEST(FlowDynamicsTest, LogScalesAreBoundedAndInverseStillExact) {
  torch::manual_seed(8);
  const double bound = 2.0;
  const auto holder = make_random_flow(torch::kDouble, bound);
  auto& flow = *holder;
  {
    torch::NoGradGuard no_grad;
    // Raw log-scale of the action coupling (first d outputs of its last layer) at +100.
    auto params = flow.named_parameters();
    params["action_coupling.2.bias"].narrow(0, 0, kAction).fill_(100.0);
    params["action_coupling.2.weight"].narrow(0, 0, kAction).zero_();
  }
  const auto z = random_latents(kBatch);
  const auto zero = torch::zeros({kBatch, kAction}, torch::kDouble);
  const auto one = torch::ones({kBatch, kAction}, torch::kDouble);
  // y1(a = 1) - y1(a = 0) = exp(sc2): clamped to e^bound instead of e^100.
  const auto gain =
      flow.forward(z, one).narrow(1, 0, kAction) - flow.forward(z, zero).narrow(1, 0, kAction);
  EXPECT_LT(max_abs(gain - std::exp(bound)), 1e-9);
  auto [z_proj, a_back] = flow.uncouple(flow.forward(z, one));
  EXPECT_LT(max_abs(a_back - one), 1e-12);
}

TEST(FlowDynamicsTest, ResultsDoNotDependOnTheRestOfTheBatch) {
  torch::manual_seed(9);
  const auto holder = make_random_flow();
  auto& flow = *holder;
  const auto z = random_latents(kBatch);
  const auto a = random_actions(kBatch);
  const auto z_next = flow.forward(z, a);
  auto [z_all, a_all] = flow.inverse(z_next);
  auto [z_one, a_one] = flow.inverse(z_next.narrow(0, 5, 1));
  EXPECT_LT(max_abs(z_all.narrow(0, 5, 1) - z_one), 1e-12);
  EXPECT_LT(max_abs(a_all.narrow(0, 5, 1) - a_one), 1e-12);
  EXPECT_LT(max_abs(flow.forward(z.narrow(0, 5, 1), a.narrow(0, 5, 1)) - z_next.narrow(0, 5, 1)),
            1e-12);
}

TEST(FlowDynamicsTest, RolloutsMatchRepeatedSteps) {
  torch::manual_seed(10);
  const auto holder = make_random_flow();
  auto& flow = *holder;
  const auto z0 = random_latents(8);
  const auto actions = torch::rand({8, 4, kAction}, torch::kDouble) * 2 - 1;
  const auto latents = flow.rollout(z0, actions);
  ASSERT_EQ(latents.sizes(), (std::vector<int64_t>{8, 5, kLatent}));
  auto z = z0;
  for (int64_t j = 0; j < 4; ++j) {
    z = flow.forward(z, actions.select(1, j));
    EXPECT_LT(max_abs(latents.select(1, j + 1) - z), 1e-12);
  }
  auto [back, recovered] = flow.inverse_rollout(latents.select(1, 4), 4);
  ASSERT_EQ(back.sizes(), latents.sizes());
  ASSERT_EQ(recovered.sizes(), actions.sizes());
  auto [z3, a3] = flow.inverse(latents.select(1, 4));
  EXPECT_LT(max_abs(back.select(1, 3) - z3), 1e-12);
  EXPECT_LT(max_abs(recovered.select(1, 3) - actions.select(1, 3)), 1e-9);
  EXPECT_TRUE(back.select(1, 4).equal(latents.select(1, 4)));
}

TEST(FlowDynamicsTest, RejectsBadSizesAndInputs) {
  EXPECT_THROW(FlowDynamics(50, 50, 64, 2.0), std::invalid_argument);
  EXPECT_THROW(FlowDynamics(50, 0, 64, 2.0), std::invalid_argument);
  EXPECT_THROW(FlowDynamics(50, 6, 0, 2.0), std::invalid_argument);
  EXPECT_THROW(FlowDynamics(50, 6, 64, 0.0), std::invalid_argument);
  FlowDynamics flow(kLatent, kAction, 16, 2.0);
  EXPECT_THROW(flow.forward(torch::zeros({4, 49}), torch::zeros({4, kAction})),
               std::invalid_argument);
  EXPECT_THROW(flow.forward(torch::zeros({4, kLatent}), torch::zeros({3, kAction})),
               std::invalid_argument);
  EXPECT_THROW(flow.forward(torch::zeros({4, kLatent}), torch::zeros({4, 5})),
               std::invalid_argument);
  EXPECT_THROW(flow.inverse(torch::zeros({kLatent})), std::invalid_argument);
  EXPECT_THROW(flow.rollout(torch::zeros({4, kLatent}), torch::zeros({4, kAction})),
               std::invalid_argument);
  EXPECT_THROW(flow.inverse_rollout(torch::zeros({4, kLatent}), 0), std::invalid_argument);
  EXPECT_TRUE(flow.invertible());
}

}  // namespace
}  // namespace prospec::core
