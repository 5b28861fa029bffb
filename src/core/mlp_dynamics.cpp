// MlpDynamics: the ProSpec-MLP ablation's latent dynamics.
#include "prospec/core/mlp_dynamics.h"

#include <torch/torch.h>

#include <stdexcept>

namespace prospec::core {

MlpDynamics::MlpDynamics(int64_t latent_dim, int64_t action_dim, int64_t hidden)
    : latent_dim_(latent_dim), action_dim_(action_dim) {
  if (latent_dim < 1 || action_dim < 1 || hidden < 1) {
    throw std::invalid_argument("MlpDynamics: latent_dim, action_dim and hidden must be >= 1");
  }
  net_ = register_module(
      "net", torch::nn::Sequential(torch::nn::Linear(latent_dim + action_dim, hidden),
                                   torch::nn::LayerNorm(torch::nn::LayerNormOptions({hidden})),
                                   torch::nn::ReLU(), torch::nn::Linear(hidden, latent_dim)));
}

torch::Tensor MlpDynamics::forward(const torch::Tensor& z, const torch::Tensor& a) {
  check_pair(z, a, latent_dim_, action_dim_, "MlpDynamics::forward");
  return net_->forward(torch::cat({z, a}, 1));
}

}  // namespace prospec::core
