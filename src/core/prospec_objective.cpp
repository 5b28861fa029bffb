// ProSpecObjective: the prediction and cycle-consistency losses (eqs. 4, 7-11).

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "prospec/core/checkpoint.h"
#include "prospec/core/generators.h"
#include "prospec/core/networks.h"
#include "prospec/core/prospec_objective.h"
#include "prospec/core/step_profile.h"

namespace prospec::core {
namespace {

torch::nn::Sequential two_layer_head(int64_t in, int64_t hidden, int64_t out) {
  return torch::nn::Sequential(torch::nn::Linear(in, hidden), torch::nn::ReLU(),
                               torch::nn::Linear(hidden, out));
}

// Each row scaled to unit L2 norm (BYOL's cosine), x / max(|x|, 1e-12) as F::normalize has it,
// written as x * rsqrt(max(|x|^2, 1e-24)): normalize's backward through its broadcast division
// took ~1 ms of a state update at 640 rows (docs/studies/state_profile.md, "State update parts").
torch::Tensor unit_rows(const torch::Tensor& x) {
  return x * x.square().sum(1, /*keepdim=*/true).clamp_min(1e-24).rsqrt();
}

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("ProSpecObjective: " + message);
}

}  // namespace

// ----- PredictionHeads -----

PredictionHeadsImpl::PredictionHeadsImpl(int64_t latent_dim, int64_t hidden,
                                         int64_t projection_dim) {
  projection_ = register_module("projection", two_layer_head(latent_dim, hidden, projection_dim));
  prediction_ =
      register_module("prediction", two_layer_head(projection_dim, hidden, projection_dim));
  target_projection_ =
      register_module("target_projection", two_layer_head(latent_dim, hidden, projection_dim));
  copy_parameters(*projection_, *target_projection_);
  for (auto& p : target_projection_->parameters()) p.set_requires_grad(false);
}

torch::Tensor PredictionHeadsImpl::online(const torch::Tensor& z) {
  return prediction_->forward(projection_->forward(z));
}

torch::Tensor PredictionHeadsImpl::target(const torch::Tensor& z) {
  torch::NoGradGuard no_grad;
  return target_projection_->forward(z);
}

std::vector<torch::Tensor> PredictionHeadsImpl::trainable_parameters() {
  auto params = projection_->parameters();
  for (auto& p : prediction_->parameters()) params.push_back(p);
  return params;
}

void PredictionHeadsImpl::update_target(double tau) {
  soft_update(*projection_, *target_projection_, tau);
}

// ----- ProSpecObjective -----

ProSpecObjective::ProSpecObjective(const ProSpecConfig& config,
                                   std::shared_ptr<LatentDynamics> dynamics, int64_t latent_dim,
                                   int64_t action_dim, uint64_t seed)
    : config_(config),
      dynamics_(std::move(dynamics)),
      latent_dim_(latent_dim),
      action_dim_(action_dim),
      cycle_generator_(make_generator(seed, GeneratorRole::kCycleLoss)) {
  validate(config_);
  require(dynamics_ != nullptr, "dynamics is null");
  require(dynamics_->latent_dim() == latent_dim && dynamics_->action_dim() == action_dim,
          "dynamics sizes (" + std::to_string(dynamics_->latent_dim()) + ", " +
              std::to_string(dynamics_->action_dim()) + ") differ from latent_dim " +
              std::to_string(latent_dim) + ", action_dim " + std::to_string(action_dim));
  require(!config_.cycle_loss || dynamics_->invertible(),
          "cycle_loss needs an invertible dynamics model");
  heads_ = PredictionHeads(latent_dim, config_.projection_hidden, config_.projection_dim);
}

void ProSpecObjective::check_batch(const torch::Tensor& z_online,
                                   const SequenceBatch& batch) const {
  require(z_online.defined() && z_online.dim() == 2 && z_online.size(1) == latent_dim_,
          "z_online must be [B, " + std::to_string(latent_dim_) + "]");
  const int64_t b = z_online.size(0);
  const int64_t u = config_.prediction_steps;
  require(batch.actions.defined() && batch.actions.dim() == 3 && batch.actions.size(0) == b &&
              batch.actions.size(1) >= u && batch.actions.size(2) == action_dim_,
          "batch.actions must be [B, >= " + std::to_string(u) + ", " + std::to_string(action_dim_) +
              "]");
  require(batch.future_obs.defined() && batch.future_obs.dim() >= 3 &&
              batch.future_obs.size(0) == b && batch.future_obs.size(1) >= u,
          "batch.future_obs must be [B, >= " + std::to_string(u) + ", ...]");
  require(batch.valid.defined() && batch.valid.dim() == 2 && batch.valid.size(0) == b &&
              batch.valid.size(1) >= u,
          "batch.valid must be [B, >= " + std::to_string(u) + "]");
}

int64_t ProSpecObjective::prediction_rows(const torch::Tensor& z_online) const {
  // The first prediction_batch rows (0 = all): the SAC batch is a uniform replay sample.
  return config_.prediction_batch > 0
             ? std::min<int64_t>(config_.prediction_batch, z_online.size(0))
             : z_online.size(0);
}

torch::Tensor ProSpecObjective::prediction_loss(const torch::Tensor& z_online,
                                                const SequenceBatch& batch,
                                                EncoderImpl& target_encoder,
                                                std::map<std::string, double>& stats) {
  check_batch(z_online, batch);
  const int64_t b = prediction_rows(z_online);
  const int64_t u = config_.prediction_steps;
  // Imagined z_1..z_U from the online latent and the replayed actions (eq. 2).
  const auto imagined =
      dynamics_->rollout(z_online.narrow(0, 0, b), batch.actions.narrow(0, 0, b).narrow(1, 0, u))
          .narrow(1, 1, u);
  return prediction_from(z_online.narrow(0, 0, b), imagined, batch, target_encoder, stats);
}

torch::Tensor ProSpecObjective::prediction_from(const torch::Tensor& z_start,
                                                const torch::Tensor& imagined,
                                                const SequenceBatch& batch,
                                                EncoderImpl& target_encoder,
                                                std::map<std::string, double>& stats) {
  const int64_t b = imagined.size(0);
  const int64_t u = config_.prediction_steps;
  StepProfile::Phases part;
  part.next("update/critic/aux_loss/prediction_heads");
  const auto predicted =
      unit_rows(heads_->online(imagined.reshape({b * u, latent_dim_}))).reshape({b, u, -1});
  // Targets: EMA encoder + EMA projection of the real o_1..o_U, the encoder one step at a time
  // (pixels: in chunks, so the memory stays that of one encoder pass), the projection at once.
  torch::Tensor targets, target_latents;
  {
    torch::NoGradGuard no_grad;
    part.next("update/critic/aux_loss/target_encoder_future");
    std::vector<torch::Tensor> latents;
    for (int64_t step = 0; step < u; ++step) {
      latents.push_back(
          target_latent(target_encoder, batch.future_obs.narrow(0, 0, b).select(1, step)));
    }
    target_latents = torch::stack(latents, 1);  // [B, U, D]
    part.next("update/critic/aux_loss/prediction_heads");
    targets =
        unit_rows(heads_->target(target_latents.reshape({b * u, latent_dim_}))).reshape({b, u, -1});
  }
  const auto cosine = (predicted * targets).sum(2);  // [B, U]
  const auto valid = batch.valid.narrow(0, 0, b).narrow(1, 0, u).to(cosine.dtype());
  // Eq. 4 up to a constant: sum over steps of (1 - cos), mean over the batch.
  auto loss = ((1 - cosine) * valid).sum(1).mean();
  stats["prospec/pred_loss"] = loss.item<double>();
  stats["prospec/pred_cosine"] = ((cosine * valid).sum() / valid.sum().clamp_min(1)).item<double>();
  if (config_.latent_consistency_weight > 0) {
    const auto term = latent_consistency(z_start, imagined, target_latents, valid, batch);
    stats["prospec/latent_consistency"] = term.item<double>();
    loss = loss + config_.latent_consistency_weight * term;
  }
  return loss;
}

torch::Tensor ProSpecObjective::latent_consistency(const torch::Tensor& z_start,
                                                   const torch::Tensor& imagined,
                                                   const torch::Tensor& target_latents,
                                                   const torch::Tensor& valid,
                                                   const SequenceBatch& batch) {
  // Beside eq. 4 (not the paper's): z_hat_u itself on f_m(o_u), over the first s steps, step u
  // weighted decay^u.
  const int64_t b = z_start.size(0);
  const int64_t s = config_.latent_consistency_steps > 0 ? config_.latent_consistency_steps
                                                         : config_.prediction_steps;
  torch::Tensor predicted = imagined.narrow(1, 0, s);
  if (config_.latent_consistency_gradient == "dynamics") {
    // Its own rollout from the detached start: eq. 4's rollout keeps the encoder's gradient.
    predicted = dynamics_->rollout(z_start.detach(), batch.actions.narrow(0, 0, b).narrow(1, 0, s))
                    .narrow(1, 1, s);
  }
  const auto weights =
      torch::pow(config_.latent_consistency_decay, torch::arange(s, valid.options()));  // [s]
  const auto mse = (predicted - target_latents.narrow(1, 0, s)).pow(2).mean(2);         // [B, s]
  return (mse * valid.narrow(1, 0, s) * weights).sum(1).mean();
}

torch::Tensor ProSpecObjective::target_latent(EncoderImpl& target_encoder,
                                              const torch::Tensor& obs) {
  torch::NoGradGuard no_grad;
  // Pixels in chunks of rows (one 512-frame pass took ~7 s here, well under 1 s in chunks of
  // 64); a state encoder in one pass.
  return encode_in_chunks(target_encoder, obs,
                          target_encoder.shape().pixels ? kTargetEncoderChunk : 0);
}

torch::Tensor ProSpecObjective::projected_target(EncoderImpl& target_encoder,
                                                 const torch::Tensor& obs) {
  torch::NoGradGuard no_grad;
  return unit_rows(heads_->target(target_latent(target_encoder, obs)));
}

ProSpecObjective::CycleStart ProSpecObjective::cycle_start(const torch::Tensor& z_online) {
  require(z_online.defined() && z_online.dim() == 2 && z_online.size(1) == latent_dim_,
          "z_online must be [B, " + std::to_string(latent_dim_) + "]");
  // The SAC batch is already a uniform sample of the replay: its first rows are a random subset.
  CycleStart start;
  start.starts = std::min<int64_t>(config_.cycle_batch, z_online.size(0));
  const int64_t m = config_.virtual_trajectories;
  start.z0 = z_online.narrow(0, 0, start.starts).repeat({m, 1});  // [M * n, D], row r: r % n
  // torch::rand locks the generator itself. Drawn on the CPU: same actions on every device.
  start.actions = (torch::rand({m * start.starts, config_.cycle_horizon, action_dim_},
                               cycle_generator_, torch::kFloat) *
                       2 -
                   1)
                      .to(start.z0.device(), start.z0.scalar_type());  // uniform over [-1, 1]^A
  return start;
}

torch::Tensor ProSpecObjective::cycle_loss(const torch::Tensor& z_online,
                                           const SequenceBatch& batch, EncoderImpl& target_encoder,
                                           std::map<std::string, double>& stats) {
  const auto start = cycle_start(z_online);
  const auto forward = dynamics_->rollout(start.z0, start.actions);  // z_0 .. z_t
  return cycle_from(start, forward, batch, target_encoder, stats);
}

torch::Tensor ProSpecObjective::cycle_from(const CycleStart& start, const torch::Tensor& forward,
                                           const SequenceBatch& batch, EncoderImpl& target_encoder,
                                           std::map<std::string, double>& stats) {
  StepProfile::Scope timed("update/critic/aux_loss/cycle");
  const int64_t m = config_.virtual_trajectories;
  const int64_t t = config_.cycle_horizon;
  auto [backward, recovered] = dynamics_->inverse_rollout(forward.select(1, t), t);
  const auto action_mse = (recovered - start.actions).pow(2).mean();
  // d of eq. 10's latent part over the t pairs that differ (z_t is shared by construction); it
  // is the loss with latent_mse and, reported in both modes, how far the chain leaves z's row
  // space.
  const auto latent_mse = (backward.narrow(1, 0, t) - forward.narrow(1, 0, t)).pow(2).mean();
  torch::Tensor distance = latent_mse;
  if (config_.cycle_distance == "projected") {
    // The recovered start latent against the real o_0 through the BYOL heads: with an exact
    // inverse the latent MSE only sees z's part outside W's row space (docs/algorithm.md sec. 3).
    require(batch.first_obs.defined() && batch.first_obs.size(0) >= start.starts,
            "the projected cycle distance needs batch.first_obs (o_0) for its start rows");
    const auto target = projected_target(target_encoder, batch.first_obs.narrow(0, 0, start.starts))
                            .repeat({m, 1});  // the same row order as z0
    const auto predicted = unit_rows(heads_->online(backward.select(1, 0)));
    distance = (1 - (predicted * target).sum(1)).mean();
    stats["prospec/cycle_projected_distance"] = distance.item<double>();
  }
  const auto loss = distance + config_.cycle_action_weight * action_mse;
  stats["prospec/cycle_loss"] = loss.item<double>();
  stats["prospec/cycle_latent_mse"] = latent_mse.item<double>();
  stats["prospec/cycle_action_mse"] = action_mse.item<double>();
  return loss;
}

double ProSpecObjective::cycle_weight(int64_t env_steps) const {
  if (config_.cycle_rampup_end_env_steps <= 0) return config_.lambda_c;
  const double x = std::clamp(
      static_cast<double>(env_steps) / static_cast<double>(config_.cycle_rampup_end_env_steps), 0.0,
      1.0);
  return config_.lambda_c * std::exp(-5.0 * (1.0 - x) * (1.0 - x));
}

torch::Tensor ProSpecObjective::loss(const torch::Tensor& z_online, const SequenceBatch& batch,
                                     EncoderImpl& target_encoder, int64_t env_steps,
                                     std::map<std::string, double>& stats) {
  auto total = torch::zeros({}, z_online.options());
  if (config_.prediction_loss && config_.cycle_loss) {
    // Both losses from one forward rollout: the prediction's start rows with the replayed
    // actions and the cycle's virtual trajectories with theirs go through h as one batch (the
    // rows are independent; shorter action sequences are padded with zeros and their extra
    // steps dropped). Half the small operations of two rollouts, the same losses to float
    // rounding as prediction_loss() and cycle_loss() apart (test/core/prospec_objective_test).
    check_batch(z_online, batch);
    const int64_t b = prediction_rows(z_online);
    const int64_t u = config_.prediction_steps;
    const int64_t t = config_.cycle_horizon;
    const int64_t h = std::max(u, t);
    StepProfile::Phases part;
    part.next("update/critic/aux_loss/flow_rollout");
    const auto start = cycle_start(z_online);
    auto padded = [h](const torch::Tensor& actions) {
      const int64_t missing = h - actions.size(1);
      if (missing == 0) return actions;
      return torch::cat(
          {actions, torch::zeros({actions.size(0), missing, actions.size(2)}, actions.options())},
          1);
    };
    const auto joint = dynamics_->rollout(
        torch::cat({z_online.narrow(0, 0, b), start.z0}),
        torch::cat({padded(batch.actions.narrow(0, 0, b).narrow(1, 0, u)), padded(start.actions)}));
    const auto imagined = joint.narrow(0, 0, b).narrow(1, 1, u);
    const auto forward = joint.narrow(0, b, start.z0.size(0)).narrow(1, 0, t + 1);
    part.finish();
    total = total + config_.lambda_pred * prediction_from(z_online.narrow(0, 0, b), imagined, batch,
                                                          target_encoder, stats);
    const double weight = cycle_weight(env_steps);
    stats["prospec/lambda_c"] = weight;
    total = total + weight * cycle_from(start, forward, batch, target_encoder, stats);
  } else if (config_.prediction_loss) {
    total = total + config_.lambda_pred * prediction_loss(z_online, batch, target_encoder, stats);
  } else if (config_.cycle_loss) {
    const double weight = cycle_weight(env_steps);
    stats["prospec/lambda_c"] = weight;
    total = total + weight * cycle_loss(z_online, batch, target_encoder, stats);
  }
  stats["prospec/aux_loss"] = total.item<double>();
  return total;
}

std::vector<torch::Tensor> ProSpecObjective::parameters() {
  auto params = dynamics_->parameters();
  for (auto& p : heads_->trainable_parameters()) params.push_back(p);
  return params;
}

void ProSpecObjective::update_targets() { heads_->update_target(config_.projection_target_tau); }

void ProSpecObjective::save(torch::serialize::OutputArchive& archive) const {
  write_module(archive, "dynamics", *dynamics_);
  write_module(archive, "heads", *heads_);
  write_generator(archive, "cycle_generator_state", cycle_generator_);
}

void ProSpecObjective::load(torch::serialize::InputArchive& archive) {
  read_module(archive, "dynamics", *dynamics_);
  read_module(archive, "heads", *heads_);
  read_generator(archive, "cycle_generator_state", cycle_generator_);
}

void ProSpecObjective::to(torch::Device device) {
  dynamics_->to(device);
  heads_->to(device);
}

}  // namespace prospec::core
