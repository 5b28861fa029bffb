// LatentDynamics: the default rollouts and the argument checks its implementations share.
#include "prospec/core/latent_dynamics.h"

#include <torch/torch.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

namespace prospec::core {

std::string LatentDynamics::shape_of(const torch::Tensor& t) {
  std::ostringstream out;
  out << t.sizes();
  return out.str();
}

void LatentDynamics::check_matrix(const torch::Tensor& t, int64_t cols, const char* who,
                                  const char* what) {
  if (!t.defined() || t.dim() != 2 || t.size(1) != cols) {
    throw std::invalid_argument(std::string(who) + ": " + what + " must be [B, " +
                                std::to_string(cols) + "], got " +
                                (t.defined() ? shape_of(t) : std::string("undefined")));
  }
}

void LatentDynamics::check_pair(const torch::Tensor& z, const torch::Tensor& a, int64_t latent_dim,
                                int64_t action_dim, const char* who) {
  check_matrix(z, latent_dim, who, "z");
  check_matrix(a, action_dim, who, "a");
  if (z.size(0) != a.size(0)) {
    throw std::invalid_argument(std::string(who) + ": z and a batch sizes differ (" + shape_of(z) +
                                " vs " + shape_of(a) + ")");
  }
}

torch::Tensor LatentDynamics::rollout(const torch::Tensor& z0, const torch::Tensor& actions) {
  if (!actions.defined() || actions.dim() != 3) {
    throw std::invalid_argument("LatentDynamics::rollout: actions must be [B, T, A]");
  }
  std::vector<torch::Tensor> latents{z0};
  for (int64_t step = 0; step < actions.size(1); ++step) {
    latents.push_back(forward(latents.back(), actions.select(1, step)));
  }
  return torch::stack(latents, 1);
}

std::pair<torch::Tensor, torch::Tensor> LatentDynamics::inverse_rollout(const torch::Tensor& z_last,
                                                                        int64_t steps) {
  if (!invertible()) {
    throw std::logic_error("LatentDynamics::inverse_rollout: this model is not invertible");
  }
  if (steps < 1) throw std::invalid_argument("LatentDynamics::inverse_rollout: steps must be >= 1");
  std::vector<torch::Tensor> latents{z_last};
  std::vector<torch::Tensor> actions;
  for (int64_t step = 0; step < steps; ++step) {
    auto [previous, action] = inverse(latents.back());
    latents.push_back(previous);
    actions.push_back(action);
  }
  std::reverse(latents.begin(), latents.end());
  std::reverse(actions.begin(), actions.end());
  return {torch::stack(latents, 1), torch::stack(actions, 1)};
}

}  // namespace prospec::core
