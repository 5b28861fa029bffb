#include "prospec/agent/probe_head.h"

#include <cmath>
#include <limits>

#include "prospec/core/checkpoint.h"
#include "prospec/core/generators.h"

namespace prospec::agent {

ProbeHead::ProbeHead(int64_t latent_dim, int64_t hidden, double lr, uint64_t seed)
    // Its own stream: sampling for the probe must not disturb the learner's generators.
    : generator_(core::make_generator(seed, core::GeneratorRole::kProbe)) {
  net_ = torch::nn::Sequential(torch::nn::Linear(latent_dim, hidden), torch::nn::ReLU(),
                               torch::nn::Linear(hidden, hidden), torch::nn::ReLU(),
                               torch::nn::Linear(hidden, kProbeTargetDim));
  optimizer_ =
      std::make_unique<torch::optim::Adam>(net_->parameters(), torch::optim::AdamOptions(lr));
}

torch::Tensor ProbeHead::encode_batch(core::Learner& learner, const torch::Tensor& obs) {
  const auto& config = learner.config();
  torch::NoGradGuard no_grad;  // the gradient stops at the latent
  auto input = obs.to(learner.device());
  if (config.pixels()) {
    if (!centre_) {
      centre_ = std::make_unique<core::Augmenter>(
          core::Augmenter::centre_only(config.env.render_size, config.env.image_size));
    }
    input = centre_->centre(input);
  }
  return learner.encoder()->forward(input).detach();
}

double ProbeHead::train_step(core::Learner& learner, int64_t batch) {
  if (learner.replay().num_transitions() < 1) return std::numeric_limits<double>::quiet_NaN();
  auto raw = learner.replay().sample(batch, 0, generator_);
  if (!raw.extras.defined() || raw.extras.size(1) != kProbeTargetDim) {
    throw std::logic_error("ProbeHead: the replay stores no probe targets (extras_dim != 3)");
  }
  // Steps loaded from a replay stored without targets (a prospec_train checkpoint resumed in the
  // node) have NaN targets: the step trains on the others, or not at all.
  auto targets = raw.extras.to(torch::kFloat32);
  const auto recorded = torch::isfinite(targets).all(1).nonzero().squeeze(1);
  if (recorded.numel() == 0) return std::numeric_limits<double>::quiet_NaN();
  return fit_step(encode_batch(learner, raw.obs.index_select(0, recorded)),
                  targets.index_select(0, recorded));
}

double ProbeHead::fit_step(const torch::Tensor& latents, const torch::Tensor& targets) {
  auto loss = torch::mse_loss(net_->forward(latents.to(torch::kCPU, torch::kFloat32)),
                              targets.to(torch::kCPU, torch::kFloat32));
  optimizer_->zero_grad();
  loss.backward();
  optimizer_->step();
  return loss.item<double>();
}

torch::Tensor ProbeHead::decode(const torch::Tensor& latents) {
  torch::NoGradGuard no_grad;
  return net_->forward(latents.to(torch::kCPU, torch::kFloat32));
}

void ProbeHead::copy_from(const ProbeHead& other) { core::copy_parameters(*other.net_, *net_); }

void ProbeHead::save(torch::serialize::OutputArchive& archive) const {
  core::write_module(archive, "net", *net_);
  core::write_optimizer(archive, "optimizer", *optimizer_);
  core::write_generator(archive, "generator", generator_);
}

void ProbeHead::load(torch::serialize::InputArchive& archive) {
  // Shape-checked reads (checkpoint.h), each leaving its own object unchanged on a mismatch.
  core::read_module(archive, "net", *net_);
  core::read_optimizer(archive, "optimizer", *optimizer_);
  core::read_generator(archive, "generator", generator_);
}

}  // namespace prospec::agent
