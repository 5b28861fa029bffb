// MlpDynamics (the ProSpec-MLP ablation): shapes, gradients, not invertible, factory choice.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "prospec/core/flow_dynamics.h"
#include "prospec/core/mlp_dynamics.h"
#include "prospec/core/prospec_factory.h"

namespace prospec::core {
namespace {

TEST(MlpDynamicsTest, PredictsLatentShapeWithGradients) {
  torch::manual_seed(1);
  MlpDynamics mlp(50, 6, 32);
  const auto z = torch::randn({8, 50}).requires_grad_(true);
  const auto out = mlp.forward(z, torch::rand({8, 6}));
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{8, 50}));
  out.pow(2).sum().backward();
  for (const auto& p : mlp.named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0) << p.key();
  }
  EXPECT_GT(z.grad().abs().sum().item<double>(), 0);
}

TEST(MlpDynamicsTest, LayerNormIsPerSampleNotPerBatch) {
  torch::manual_seed(2);
  MlpDynamics mlp(50, 6, 32);
  const auto z = torch::randn({8, 50});
  const auto a = torch::rand({8, 6});
  const auto all = mlp.forward(z, a);
  const auto one = mlp.forward(z.narrow(0, 3, 1), a.narrow(0, 3, 1));
  EXPECT_LT((all.narrow(0, 3, 1) - one).abs().max().item<double>(), 1e-6);
}

TEST(MlpDynamicsTest, IsNotInvertible) {
  MlpDynamics mlp(50, 6, 32);
  EXPECT_FALSE(mlp.invertible());
  EXPECT_THROW(mlp.inverse(torch::zeros({2, 50})), std::logic_error);
  EXPECT_THROW(mlp.inverse_rollout(torch::zeros({2, 50}), 3), std::logic_error);
  // rollout works through the default chain
  EXPECT_EQ(mlp.rollout(torch::zeros({2, 50}), torch::zeros({2, 3, 6})).sizes(),
            (std::vector<int64_t>{2, 4, 50}));
}

TEST(MlpDynamicsTest, RejectsBadInput) {
  EXPECT_THROW(MlpDynamics(0, 6, 32), std::invalid_argument);
  MlpDynamics mlp(50, 6, 32);
  EXPECT_THROW(mlp.forward(torch::zeros({2, 50}), torch::zeros({2, 5})), std::invalid_argument);
  EXPECT_THROW(mlp.forward(torch::zeros({2, 50}), torch::zeros({3, 6})), std::invalid_argument);
}

TEST(MlpDynamicsTest, FactoryBuildsTheConfiguredModel) {
  ProSpecConfig config;
  EXPECT_NE(dynamic_cast<FlowDynamics*>(make_latent_dynamics(config, 50, 6).get()), nullptr);
  config.dynamics = "mlp";
  config.cycle_loss = false;  // ProSpec-MLP: no inverse, no cycle
  auto mlp = make_latent_dynamics(config, 50, 6);
  EXPECT_NE(dynamic_cast<MlpDynamics*>(mlp.get()), nullptr);
  config.cycle_loss = true;
  EXPECT_THROW(make_latent_dynamics(config, 50, 6), std::invalid_argument);
  config.dynamics = "flow";
  EXPECT_THROW(make_latent_dynamics(config, 50, 50), std::invalid_argument);  // needs d < D
}

}  // namespace
}  // namespace prospec::core
