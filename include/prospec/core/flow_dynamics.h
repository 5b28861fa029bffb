#pragma once
// The flow-based dynamics model (FDM) of ProSpec (eqs. 3, 8-9, 19-22): an orthogonal projection
// (OWN, Huang et al. 2018) of the latent to D-d dims followed by a RealNVP affine coupling with
// the action, so that one model predicts forward and, exactly, backward:
//   z'  = W z + B                                  W: (D-d) x D, W W^T = I
//   y1  = a  * exp(sc2(z')) + t2(z')               (d = action dim, the "1:d" half)
//   y2  = z' * exp(sc1(y1)) + t1(y1)               (the "d+1:D" half)
//   z_next = [y1, y2]                              (D)
// and back:
//   z'  = (y2 - t1(y1)) * exp(-sc1(y1))
//   a   = (y1 - t2(z')) * exp(-sc2(z'))
//   z   = W^T (z' - B)
// W = (V V^T)^{-1/2} V is computed from a free parameter V in double precision through a
// symmetric eigendecomposition, so W W^T = I holds to float rounding whatever V is (also after
// any number of optimizer steps); the inverse uses W^T, never a pseudo-inverse, and nothing in
// either direction depends on batch statistics. z -> z' keeps only z's part in W's row space:
// the cycle-consistency loss is what pulls latents into it.

#include <torch/torch.h>

#include <cstdint>
#include <mutex>
#include <utility>

#include "prospec/core/latent_dynamics.h"

namespace prospec::core {

class FlowDynamics : public LatentDynamics {
 public:
  // Requires 1 <= action_dim < latent_dim, hidden >= 1, scale_bound > 0
  // (std::invalid_argument otherwise).
  FlowDynamics(int64_t latent_dim, int64_t action_dim, int64_t hidden, double scale_bound);

  torch::Tensor forward(const torch::Tensor& z, const torch::Tensor& a) override;
  bool invertible() const override { return true; }
  std::pair<torch::Tensor, torch::Tensor> inverse(const torch::Tensor& z_next) override;
  torch::Tensor rollout(const torch::Tensor& z0, const torch::Tensor& actions) override;
  std::pair<torch::Tensor, torch::Tensor> inverse_rollout(const torch::Tensor& z_last,
                                                          int64_t steps) override;
  int64_t latent_dim() const override { return latent_dim_; }
  int64_t action_dim() const override { return action_dim_; }
  double scale_bound() const { return scale_bound_; }

  // W [(D-d), D] with W W^T = I. Differentiable in V (with grad mode on); under no-grad it is
  // cached until V changes (the planner calls forward t times per action).
  torch::Tensor orthogonal_weight();

  // The two halves of h, exposed for tests and analysis.
  torch::Tensor project(const torch::Tensor& z, const torch::Tensor& weight) const;  // z -> z'
  torch::Tensor unproject(const torch::Tensor& z_proj, const torch::Tensor& weight) const;
  torch::Tensor couple(const torch::Tensor& z_proj, const torch::Tensor& a);      // -> z_next
  std::pair<torch::Tensor, torch::Tensor> uncouple(const torch::Tensor& z_next);  // -> (z', a)

 private:
  // Bounded log-scale and shift of one coupling net's output [B, 2n] -> ([B, n], [B, n]).
  std::pair<torch::Tensor, torch::Tensor> scale_and_shift(torch::nn::Sequential& net,
                                                          const torch::Tensor& input);
  torch::Tensor compute_orthogonal_weight() const;

  int64_t latent_dim_, action_dim_, projected_dim_;
  double scale_bound_;
  torch::Tensor v_;                                 // free parameter of W, [(D-d), D]
  torch::Tensor bias_;                              // B, [(D-d)]
  torch::nn::Sequential action_coupling_{nullptr};  // z' -> (sc2, t2), each [d]
  torch::nn::Sequential latent_coupling_{nullptr};  // y1 -> (sc1, t1), each [D-d]

  // No-grad cache of W, keyed on V's TensorImpl, version counter, device and dtype.
  std::mutex cache_mutex_;
  torch::Tensor cached_weight_;
  const void* cached_impl_ = nullptr;
  int64_t cached_version_ = -1;
};

}  // namespace prospec::core
