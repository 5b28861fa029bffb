// FastActing: packing the acting copy's modules, and the policy / plan on the packed weights.
#include "prospec/core/fast_acting.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "prospec/core/flow_dynamics.h"
#include "prospec/core/networks.h"

namespace prospec::core {
namespace {

using Parameters = torch::OrderedDict<std::string, torch::Tensor>;

// The Linear layer `prefix` (its "weight" [out, in] and "bias" [out]) of a module's parameters.
DenseLayer dense(const Parameters& parameters, const std::string& prefix) {
  const auto* weight = parameters.find(prefix + ".weight");
  const auto* bias = parameters.find(prefix + ".bias");
  if (weight == nullptr || bias == nullptr || weight->dim() != 2 || bias->dim() != 1 ||
      bias->size(0) != weight->size(0)) {
    throw std::invalid_argument("FastActing: no linear layer '" + prefix + "'");
  }
  const auto w = weight->detach().to(torch::kCPU, torch::kFloat32).contiguous();
  const auto b = bias->detach().to(torch::kCPU, torch::kFloat32).contiguous();
  return DenseLayer(w.data_ptr<float>(), b.data_ptr<float>(), w.size(1), w.size(0));
}

torch::Tensor randn(int64_t rows, int64_t cols, at::Generator& gen) {
  // ActorImpl::sample's draw, call for call: the same generator stream on both paths.
  return torch::randn({rows, cols}, gen, torch::TensorOptions().dtype(torch::kFloat32));
}

}  // namespace

void FastActing::load(const ActorImpl& actor, const CriticImpl& critic, FlowDynamics* dynamics) {
  torch::NoGradGuard no_grad;
  const auto a = actor.named_parameters();
  actor_ = FastActor(dense(a, "trunk.0"), dense(a, "trunk.2"), dense(a, "trunk.4"),
                     actor.log_std_min(), actor.log_std_max());
  const auto c = critic.named_parameters();
  critic_ = FastCritic({dense(c, "q1.0"), dense(c, "q1.2"), dense(c, "q1.4")},
                       {dense(c, "q2.0"), dense(c, "q2.2"), dense(c, "q2.4")});
  latent_dim_ = actor_.latent_dim();
  action_dim_ = actor_.action_dim();
  if (critic_.input_dim() != latent_dim_ + action_dim_) {
    throw std::invalid_argument("FastActing: the critic does not take the actor's latent + action");
  }
  has_flow_ = dynamics != nullptr;
  if (!has_flow_) return;
  auto d = dynamics->named_parameters();
  // W is the projection's weight: FlowDynamics' orthogonalised V (cached under no-grad).
  const auto w =
      dynamics->orthogonal_weight().detach().to(torch::kCPU, torch::kFloat32).contiguous();
  const auto bias = d["bias"].detach().to(torch::kCPU, torch::kFloat32).contiguous();
  flow_ = FastFlowStep(
      DenseLayer(w.data_ptr<float>(), bias.data_ptr<float>(), w.size(1), w.size(0)),
      {dense(d, "action_coupling.0"), dense(d, "action_coupling.2")},
      {dense(d, "latent_coupling.0"), dense(d, "latent_coupling.2")}, dynamics->scale_bound());
  if (flow_.latent_dim() != latent_dim_ || flow_.action_dim() != action_dim_) {
    throw std::invalid_argument("FastActing: the dynamics' sizes differ from the actor's");
  }
}

void FastActing::check_latents(const torch::Tensor& z, bool single, const char* who) const {
  if (!z.defined() || z.dim() != 2 || z.size(0) < 1 || (single && z.size(0) != 1) ||
      z.size(1) != latent_dim_) {
    throw std::invalid_argument(std::string(who) + ": z must be [" + (single ? "1" : "N") + ", " +
                                std::to_string(latent_dim_) + "]");
  }
}

const float* FastActing::latents(const torch::Tensor& z, const char* who) {
  check_latents(z, false, who);
  z_ = z.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  return z_.data_ptr<float>();
}

torch::Tensor FastActing::policy_actions(const torch::Tensor& z, bool deterministic,
                                         at::Generator& gen) {
  const float* z0 = latents(z, "FastActing::policy_actions");
  const int64_t n = z.size(0);
  auto action = torch::empty({n, action_dim_}, torch::kFloat32);
  if (deterministic) {
    actor_.mean_action(z0, n, action.data_ptr<float>());
  } else {
    const auto noise = randn(n, action_dim_, gen);
    actor_.sample(z0, n, noise.data_ptr<float>(), action.data_ptr<float>());
  }
  return action;
}

PlanResult FastActing::plan(const ProspectivePlanner& planner, const torch::Tensor& z,
                            bool deterministic, at::Generator& gen) {
  check_latents(z, true, "FastActing::plan");
  return std::move(plan_batch(planner, z, deterministic, gen).front());
}

std::vector<PlanResult> FastActing::plan_batch(const ProspectivePlanner& planner,
                                               const torch::Tensor& z, bool deterministic,
                                               at::Generator& gen) {
  if (!has_flow_) throw std::logic_error("FastActing::plan: no flow dynamics loaded");
  const float* z0 = latents(z, "FastActing::plan_batch");
  const int64_t n = z.size(0), k = planner.candidates(), t = planner.horizon(), steps = t + 1;
  const int64_t rows = n * k;  // stream-major: stream s's candidates are rows s k .. s k + k - 1
  const int64_t dim = latent_dim_, a = action_dim_;
  latents_.resize(static_cast<size_t>(steps * rows * dim));
  actions_.resize(static_cast<size_t>(steps * rows * a));
  for (int64_t r = 0; r < rows; ++r) {
    std::copy(z0 + (r / k) * dim, z0 + (r / k + 1) * dim, latents_.begin() + r * dim);
  }

  // First actions, as ProspectivePlanner draws them: in evaluation candidate 0 is the mean and
  // only the other k - 1 get noise; the trunk runs once per stream for its k copies of z.
  const int64_t noisy = deterministic ? k - 1 : k;
  auto noise = noisy > 0 ? randn(n * noisy, a, gen) : torch::Tensor();
  // The temperature scales the std: tanh(mu + (T eps) std), the same draws.
  if (noisy > 0 && planner.temperature() != 1.0) noise.mul_(planner.temperature());
  for (int64_t s = 0; s < n; ++s) {
    actor_.sample_repeated(z0 + s * dim, k,
                           noisy > 0 ? noise.data_ptr<float>() + s * noisy * a : nullptr,
                           actions_.data() + s * k * a, /*mean_first=*/deterministic);
  }
  // Imagined steps j = 1..t: the dynamics, then the policy at each imagined latent.
  for (int64_t j = 1; j <= t; ++j) {
    const float* z_prev = latents_.data() + (j - 1) * rows * dim;
    const float* a_prev = actions_.data() + (j - 1) * rows * a;
    float* z_j = latents_.data() + j * rows * dim;
    float* a_j = actions_.data() + j * rows * a;
    flow_.forward(z_prev, a_prev, rows, z_j);
    if (planner.rollout() == RolloutPolicy::kMean) {
      actor_.mean_action(z_j, rows, a_j);
    } else {
      const auto step_noise = randn(rows, a, gen);
      actor_.sample(z_j, rows, step_noise.data_ptr<float>(), a_j);
    }
  }

  auto all_latents = torch::empty({rows, steps, dim}, torch::kFloat32);
  auto all_actions = torch::empty({rows, steps, a}, torch::kFloat32);
  float* latents_out = all_latents.data_ptr<float>();
  float* actions_out = all_actions.data_ptr<float>();
  critic_input_.resize(static_cast<size_t>(rows * steps * (dim + a)));
  for (int64_t i = 0; i < rows; ++i) {
    for (int64_t j = 0; j < steps; ++j) {
      const float* z_ij = latents_.data() + (j * rows + i) * dim;
      const float* a_ij = actions_.data() + (j * rows + i) * a;
      const int64_t row = i * steps + j;
      std::copy(z_ij, z_ij + dim, latents_out + row * dim);
      std::copy(a_ij, a_ij + a, actions_out + row * a);
      float* za = critic_input_.data() + row * (dim + a);
      std::copy(z_ij, z_ij + dim, za);
      std::copy(a_ij, a_ij + a, za + dim);
    }
  }
  // CQ_i = sum_j gamma^j min(Q1, Q2)(z_j, a_j), over all N k (t+1) pairs in one critic pass;
  // the discounts in float as ProspectivePlanner's pow(gamma, arange) makes them.
  q_.resize(static_cast<size_t>(rows * steps));
  critic_.min_q(critic_input_.data(), rows * steps, q_.data());
  const float gamma = static_cast<float>(planner.discount());
  std::vector<PlanResult> results(n);
  for (int64_t s = 0; s < n; ++s) {
    auto& result = results[s];
    result.latents = all_latents.narrow(0, s * k, k);
    result.actions = all_actions.narrow(0, s * k, k);
    result.cq = torch::empty({k}, torch::kFloat32);
    float* cq = result.cq.data_ptr<float>();
    for (int64_t i = 0; i < k; ++i) {
      float sum = 0;
      for (int64_t j = 0; j < steps; ++j) {
        sum += q_[(s * k + i) * steps + j] * std::pow(gamma, static_cast<float>(j));
      }
      cq[i] = sum;
    }
    const int64_t best = pick_candidate(cq, k, planner.pick(), gen);
    result.best = best;
    result.action = result.actions.select(0, best).select(0, 0).clone();
  }
  return results;
}

}  // namespace prospec::core
