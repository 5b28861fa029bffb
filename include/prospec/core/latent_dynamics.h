#pragma once
// The latent dynamics model h(z, a) of ProSpec (eq. 2): predicts the next latent state from
// the current one and an action. FlowDynamics (the paper's FDM) is invertible; MlpDynamics
// (the ProSpec-MLP ablation) is not.

#include <torch/torch.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace prospec::core {

class LatentDynamics : public torch::nn::Module {
 public:
  ~LatentDynamics() override = default;

  // z [B, D], a [B, A] -> z_next [B, D].
  virtual torch::Tensor forward(const torch::Tensor& z, const torch::Tensor& a) = 0;

  virtual bool invertible() const = 0;

  // h^{-1} (eq. 7): z_next [B, D] -> (z [B, D], a [B, A]).
  // Throws std::logic_error when the model is not invertible.
  virtual std::pair<torch::Tensor, torch::Tensor> inverse(const torch::Tensor& z_next) {
    throw std::logic_error("LatentDynamics::inverse: this dynamics model is not invertible");
  }

  // Imagined trajectory: z0 [B, D], actions [B, T, A] -> latents [B, T+1, D] (z0 first).
  // Overridden where per-call work can be shared across the T steps (FlowDynamics' W).
  virtual torch::Tensor rollout(const torch::Tensor& z0, const torch::Tensor& actions);

  // Backward chain (eq. 7, Algorithm 2): from z_T [B, D] apply h^{-1} `steps` times.
  // Returns latents [B, steps+1, D] (z_0 .. z_T, z_T given) and the recovered actions
  // [B, steps, A] (a_0 .. a_{T-1}). Throws std::logic_error when not invertible.
  virtual std::pair<torch::Tensor, torch::Tensor> inverse_rollout(const torch::Tensor& z_last,
                                                                  int64_t steps);

  virtual int64_t latent_dim() const = 0;
  virtual int64_t action_dim() const = 0;

 protected:
  // std::invalid_argument "<who>: <what> must be [B, cols], got ..." unless t is [B, cols].
  static void check_matrix(const torch::Tensor& t, int64_t cols, const char* who, const char* what);
  // The same for z [B, latent_dim] and a [B, action_dim], and that their B agree.
  static void check_pair(const torch::Tensor& z, const torch::Tensor& a, int64_t latent_dim,
                         int64_t action_dim, const char* who);
  static std::string shape_of(const torch::Tensor& t);
};

}  // namespace prospec::core
