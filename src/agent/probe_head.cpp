#include "prospec/agent/probe_head.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "prospec/core/generators.h"

namespace prospec::agent {

ProbeHead::ProbeHead(int64_t latent_dim, int64_t hidden, double lr, uint64_t seed)
    // Its own stream: sampling for the probe must not disturb the learner's generators.
    : generator_(at::make_generator<at::CPUGeneratorImpl>(seed ^ 0x70726F6265ULL)) {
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
      core::AugmentationConfig centre_only;
      centre_only.mode = "none";
      centre_only.intensity = false;
      centre_ = std::make_unique<core::Augmenter>(centre_only, config.env.render_size,
                                                  config.env.image_size);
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
  auto z = encode_batch(learner, raw.obs).cpu();
  auto loss = torch::mse_loss(net_->forward(z), raw.extras.to(torch::kFloat32));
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
  torch::serialize::OutputArchive net, optimizer;
  net_->save(net);
  optimizer_->save(optimizer);
  archive.write("net", net);
  archive.write("optimizer", optimizer);
  archive.write("generator", core::generator_state(generator_));
}

void ProbeHead::load(torch::serialize::InputArchive& archive) {
  torch::serialize::InputArchive net, optimizer;
  if (!archive.try_read("net", net) || !archive.try_read("optimizer", optimizer)) {
    throw std::runtime_error("probe: net or optimizer state missing");
  }
  // Load into a scratch copy first: Module::load would accept any shape.
  auto scratch = std::dynamic_pointer_cast<torch::nn::SequentialImpl>(net_->clone());
  scratch->load(net);
  core::copy_parameters(*scratch, *net_);
  optimizer_->load(optimizer);
  torch::Tensor state;
  archive.read("generator", state);
  core::set_generator_state(generator_, state);
}

}  // namespace prospec::agent
