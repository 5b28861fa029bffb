#pragma once
// The ProSpec-MLP ablation's dynamics (the DBC-style model of the paper's C.1): two fully
// connected layers, LayerNorm + ReLU after the first. Predicts forward only: not invertible, so
// it cannot carry the cycle-consistency loss.

#include <torch/torch.h>

#include <cstdint>

#include "prospec/core/latent_dynamics.h"

namespace prospec::core {

class MlpDynamics : public LatentDynamics {
 public:
  // Requires latent_dim, action_dim, hidden >= 1 (std::invalid_argument otherwise).
  MlpDynamics(int64_t latent_dim, int64_t action_dim, int64_t hidden);

  torch::Tensor forward(const torch::Tensor& z, const torch::Tensor& a) override;
  bool invertible() const override { return false; }
  int64_t latent_dim() const override { return latent_dim_; }
  int64_t action_dim() const override { return action_dim_; }

 private:
  int64_t latent_dim_, action_dim_;
  torch::nn::Sequential net_{nullptr};
};

}  // namespace prospec::core
