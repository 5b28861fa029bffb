// FlowDynamics: the RealNVP coupling behind an orthogonal projection, and its exact inverse.
#include "prospec/core/flow_dynamics.h"

#include <torch/torch.h>

#include <stdexcept>
#include <string>

namespace prospec::core {
namespace {

namespace F = torch::nn::functional;

torch::nn::Sequential coupling_net(int64_t in, int64_t hidden, int64_t out) {
  torch::nn::Sequential net(torch::nn::Linear(in, hidden), torch::nn::ReLU(),
                            torch::nn::Linear(hidden, out));
  // Zero last layer: the coupling starts as the identity (sc = 0, t = 0), the usual RealNVP
  // initialisation, so early imagined chains neither explode nor vanish.
  auto last = net[2]->as<torch::nn::Linear>();
  torch::NoGradGuard no_grad;
  last->weight.zero_();
  last->bias.zero_();
  return net;
}

}  // namespace

FlowDynamics::FlowDynamics(int64_t latent_dim, int64_t action_dim, int64_t hidden,
                           double scale_bound)
    : latent_dim_(latent_dim),
      action_dim_(action_dim),
      projected_dim_(latent_dim - action_dim),
      scale_bound_(scale_bound) {
  if (action_dim < 1 || action_dim >= latent_dim) {
    throw std::invalid_argument(
        "FlowDynamics: needs 1 <= action_dim < latent_dim (got action_dim " +
        std::to_string(action_dim) + ", latent_dim " + std::to_string(latent_dim) + ")");
  }
  if (hidden < 1) throw std::invalid_argument("FlowDynamics: hidden must be >= 1");
  if (!(scale_bound > 0)) throw std::invalid_argument("FlowDynamics: scale_bound must be > 0");
  // V ~ orthogonal rows: W = V at initialisation, and V V^T is far from singular (eigh's
  // gradient involves 1 / (lambda_i - lambda_j); distinct, well separated eigenvalues follow
  // from the random start and are what OWN relies on as well).
  auto v = torch::empty({projected_dim_, latent_dim_});
  torch::nn::init::orthogonal_(v);
  v_ = register_parameter("v", v);
  bias_ = register_parameter("bias", torch::zeros({projected_dim_}));
  action_coupling_ =
      register_module("action_coupling", coupling_net(projected_dim_, hidden, 2 * action_dim_));
  latent_coupling_ =
      register_module("latent_coupling", coupling_net(action_dim_, hidden, 2 * projected_dim_));
}

torch::Tensor FlowDynamics::compute_orthogonal_weight() const {
  // W = (V V^T)^{-1/2} V (OWN). Double precision: the eigendecomposition of a 45 x 45 Gram
  // matrix in float leaves W W^T - I at ~1e-5; in double the float cast is the only error.
  const auto v = v_.to(torch::kDouble);
  auto [eigenvalues, eigenvectors] = torch::linalg_eigh(torch::matmul(v, v.t()));
  const auto inv_sqrt = torch::matmul(
      eigenvectors * eigenvalues.clamp_min(1e-12).rsqrt().unsqueeze(0), eigenvectors.t());
  return torch::matmul(inv_sqrt, v).to(v_.scalar_type());
}

torch::Tensor FlowDynamics::orthogonal_weight() {
  if (torch::GradMode::is_enabled()) return compute_orthogonal_weight();
  std::lock_guard<std::mutex> lock(cache_mutex_);
  const void* impl = v_.unsafeGetTensorImpl();
  const int64_t version = static_cast<int64_t>(v_._version());
  if (!cached_weight_.defined() || impl != cached_impl_ || version != cached_version_ ||
      cached_weight_.device() != v_.device() || cached_weight_.dtype() != v_.dtype()) {
    cached_weight_ = compute_orthogonal_weight();
    cached_impl_ = impl;
    cached_version_ = version;
  }
  return cached_weight_;
}

std::pair<torch::Tensor, torch::Tensor> FlowDynamics::scale_and_shift(torch::nn::Sequential& net,
                                                                      const torch::Tensor& input) {
  // One split rather than two narrows: the backward joins the halves once instead of padding
  // each with zeros and adding (the flow's steps are many small operations).
  const auto halves = net->forward(input).chunk(2, 1);
  // Soft clamp of the log-scale to (-b, b), the identity near 0 (documented in algorithm.md).
  const auto log_scale = scale_bound_ * torch::tanh(halves[0] / scale_bound_);
  return {log_scale, halves[1]};
}

torch::Tensor FlowDynamics::project(const torch::Tensor& z, const torch::Tensor& weight) const {
  return F::linear(z, weight, bias_);
}

torch::Tensor FlowDynamics::unproject(const torch::Tensor& z_proj,
                                      const torch::Tensor& weight) const {
  // z = W^T (z' - B), written for row vectors: (z' - B) W.
  return torch::matmul(z_proj - bias_, weight);
}

torch::Tensor FlowDynamics::couple(const torch::Tensor& z_proj, const torch::Tensor& a) {
  auto [sc2, t2] = scale_and_shift(action_coupling_, z_proj);
  const auto y1 = torch::addcmul(t2, a, torch::exp(sc2));  // a * exp(sc2) + t2
  auto [sc1, t1] = scale_and_shift(latent_coupling_, y1);
  const auto y2 = torch::addcmul(t1, z_proj, torch::exp(sc1));
  return torch::cat({y1, y2}, 1);
}

std::pair<torch::Tensor, torch::Tensor> FlowDynamics::uncouple(const torch::Tensor& z_next) {
  const auto parts = z_next.split_with_sizes({action_dim_, projected_dim_}, 1);
  const auto& y1 = parts[0];
  const auto& y2 = parts[1];
  auto [sc1, t1] = scale_and_shift(latent_coupling_, y1);
  const auto z_proj = (y2 - t1) * torch::exp(-sc1);
  auto [sc2, t2] = scale_and_shift(action_coupling_, z_proj);
  const auto a = (y1 - t2) * torch::exp(-sc2);
  return {z_proj, a};
}

torch::Tensor FlowDynamics::forward(const torch::Tensor& z, const torch::Tensor& a) {
  check_pair(z, a, latent_dim_, action_dim_, "FlowDynamics::forward");
  return couple(project(z, orthogonal_weight()), a);
}

std::pair<torch::Tensor, torch::Tensor> FlowDynamics::inverse(const torch::Tensor& z_next) {
  check_matrix(z_next, latent_dim_, "FlowDynamics::inverse", "z_next");
  auto [z_proj, a] = uncouple(z_next);
  return {unproject(z_proj, orthogonal_weight()), a};
}

torch::Tensor FlowDynamics::rollout(const torch::Tensor& z0, const torch::Tensor& actions) {
  check_matrix(z0, latent_dim_, "FlowDynamics::rollout", "z0");
  if (!actions.defined() || actions.dim() != 3 || actions.size(0) != z0.size(0) ||
      actions.size(2) != action_dim_) {
    throw std::invalid_argument("FlowDynamics::rollout: actions must be [B, T, " +
                                std::to_string(action_dim_) + "] with z0's B, got " +
                                (actions.defined() ? shape_of(actions) : "undefined"));
  }
  const auto weight = orthogonal_weight();  // once for all T steps
  std::vector<torch::Tensor> latents{z0};
  for (int64_t step = 0; step < actions.size(1); ++step) {
    latents.push_back(couple(project(latents.back(), weight), actions.select(1, step)));
  }
  return torch::stack(latents, 1);
}

std::pair<torch::Tensor, torch::Tensor> FlowDynamics::inverse_rollout(const torch::Tensor& z_last,
                                                                      int64_t steps) {
  check_matrix(z_last, latent_dim_, "FlowDynamics::inverse_rollout", "z_last");
  if (steps < 1) throw std::invalid_argument("FlowDynamics::inverse_rollout: steps must be >= 1");
  const auto weight = orthogonal_weight();
  std::vector<torch::Tensor> latents{z_last};
  std::vector<torch::Tensor> actions;
  for (int64_t step = 0; step < steps; ++step) {
    auto [z_proj, a] = uncouple(latents.back());
    latents.push_back(unproject(z_proj, weight));
    actions.push_back(a);
  }
  std::reverse(latents.begin(), latents.end());
  std::reverse(actions.begin(), actions.end());
  return {torch::stack(latents, 1), torch::stack(actions, 1)};
}

}  // namespace prospec::core
