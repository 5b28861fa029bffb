#include "prospec/core/acting_model.h"

#include <sstream>
#include <stdexcept>

#include "prospec/core/fast_acting.h"
#include "prospec/core/flow_dynamics.h"
#include "prospec/core/generators.h"
#include "prospec/core/latent_dynamics.h"
#include "prospec/core/prospec_factory.h"
#include "prospec/core/step_profile.h"

namespace prospec::core {

FrameStack::FrameStack(int64_t stack, int64_t height, int64_t width)
    : stack_(stack), height_(height), width_(width) {
  if (stack < 1 || height < 1 || width < 1) {
    throw std::invalid_argument("FrameStack: stack, height and width must be >= 1");
  }
  frames_ = torch::zeros({stack, 3, height, width}, torch::kUInt8);
}

torch::Tensor FrameStack::frame_tensor(const std::vector<uint8_t>& hwc_rgb) const {
  if (hwc_rgb.size() != static_cast<size_t>(3 * height_ * width_)) {
    throw std::invalid_argument("FrameStack: frame has " + std::to_string(hwc_rgb.size()) +
                                " bytes, expected " + std::to_string(3 * height_ * width_));
  }
  return torch::from_blob(const_cast<uint8_t*>(hwc_rgb.data()), {height_, width_, 3}, torch::kUInt8)
      .permute({2, 0, 1});
}

void FrameStack::reset(const std::vector<uint8_t>& hwc_rgb) {
  auto frame = frame_tensor(hwc_rgb);
  for (int64_t i = 0; i < stack_; ++i) frames_[i].copy_(frame);
  started_ = true;
}

void FrameStack::push(const std::vector<uint8_t>& hwc_rgb) {
  if (!started_) throw std::logic_error("FrameStack::push before reset()");
  auto frame = frame_tensor(hwc_rgb);
  if (stack_ > 1) frames_.narrow(0, 0, stack_ - 1).copy_(frames_.narrow(0, 1, stack_ - 1).clone());
  frames_[stack_ - 1].copy_(frame);
}

torch::Tensor FrameStack::stacked() const {
  return frames_.reshape({3 * stack_, height_, width_}).clone();
}

ActingModel::ActingModel(const Config& config, const AgentSpec& spec)
    : config_(config),
      spec_(spec),
      device_(resolve_device(config.system)),
      acting_generator_(make_generator(config.system.seed, GeneratorRole::kActing)),
      exploration_generator_(make_generator(config.system.seed, GeneratorRole::kExploration)) {
  validate(config);
  check_spec(spec);
  const auto shape = observation_shape(config, spec);
  encoder_ = Encoder(config.network, shape, encoder_compute(config, shape));
  actor_ = Actor(config.network.latent_dim, spec.action_dim, config.network);
  critic_ = Critic(config.network.latent_dim, spec.action_dim, config.network);
  encoder_->to(device_);
  actor_->to(device_);
  critic_->to(device_);
  encoder_->eval();
  if (config.auxiliary_enabled() || config.prospec.planner_enabled) {
    dynamics_ = make_latent_dynamics(config.prospec, config.network.latent_dim, spec.action_dim);
    dynamics_->to(device_);
    if (config.prospec.planner_enabled) {
      planner_.emplace(make_prospective_planner(config.prospec, config.sac.discount));
    }
  }
  if (config.pixels()) {
    view_ = std::make_unique<Augmenter>(
        Augmenter::centre_only(config.env.render_size, config.env.image_size));
  }
  // Only where it plans: for the plain policy alone the packed path saves ~0.5 ms per action
  // while its sync (repacking) costs ~5 ms more than libtorch's copy
  // (docs/studies/acting_and_planner.md); the ProSpec-MLP ablation's dynamics has no packed form,
  // so it acts on libtorch throughout.
  auto* flow = dynamic_cast<FlowDynamics*>(dynamics_.get());
  if (config.system.fast_acting && device_.is_cpu() && planner_ && flow) {
    fast_ = std::make_unique<FastActing>();
    fast_->load(*actor_, *critic_, flow);
  }
}

ActingModel::~ActingModel() = default;

void ActingModel::sync_from(const Learner& learner) {
  std::lock_guard<std::mutex> lock(learner.weights_mutex());
  copy_parameters(*learner.encoder(), *encoder_);
  if (dynamics_ && learner.dynamics()) {
    copy_parameters(static_cast<const torch::nn::Module&>(*learner.dynamics()), *dynamics_);
  }
  if (fast_) {
    // The fast path does all of the actor's and critic's acting work, so its packed weights are
    // the acting copy: packed straight from the learner's (prospec_train syncs after every
    // update; a second copy into actor_ and critic_, which nothing would read, costs as much).
    fast_->load(*learner.actor(), *learner.critic(), dynamic_cast<FlowDynamics*>(dynamics_.get()));
    return;
  }
  copy_parameters(*learner.actor(), *actor_);
  copy_parameters(*learner.critic(), *critic_);
}

torch::Tensor ActingModel::encode(const torch::Tensor& obs) {
  if (!obs.defined()) throw std::invalid_argument("ActingModel: no observation");
  return encode_batch(obs.unsqueeze(0));
}

torch::Tensor ActingModel::encode_batch(const torch::Tensor& obs) {
  torch::NoGradGuard no_grad;
  if (config_.pixels()) {
    const int64_t c = 3 * config_.env.frame_stack, r = config_.env.render_size;
    if (obs.dim() != 4 || obs.size(0) < 1 || obs.size(1) != c || obs.size(2) != r ||
        obs.size(3) != r) {
      std::ostringstream msg;
      msg << "ActingModel: expected pixels [N, " << c << ", " << r << ", " << r << "], got "
          << obs.sizes();
      throw std::invalid_argument(msg.str());
    }
    return encoder_->forward(view_->centre(obs.to(device_)));
  }
  if (obs.dim() != 2 || obs.size(0) < 1 || obs.size(1) != spec_.state_dim) {
    std::ostringstream msg;
    msg << "ActingModel: expected state [N, " << spec_.state_dim << "], got " << obs.sizes();
    throw std::invalid_argument(msg.str());
  }
  return encoder_->forward(obs.to(device_, torch::kFloat32));
}

torch::Tensor ActingModel::imagine(const torch::Tensor& z0, const torch::Tensor& actions) {
  if (!dynamics_) throw std::logic_error("ActingModel::imagine: no dynamics model");
  torch::NoGradGuard no_grad;
  auto z = z0.reshape({1, -1}).to(device_, torch::kFloat32);
  auto a = actions.reshape({1, actions.size(0), -1}).to(device_, torch::kFloat32);
  return dynamics_->rollout(z, a).squeeze(0);
}

ActResult ActingModel::act(const torch::Tensor& obs, bool deterministic, bool with_planner) {
  if (!obs.defined()) throw std::invalid_argument("ActingModel: no observation");
  return std::move(act_batch(obs.unsqueeze(0), deterministic, with_planner).front());
}

std::vector<ActResult> ActingModel::act_batch(const torch::Tensor& obs, bool deterministic,
                                              bool with_planner) {
  torch::NoGradGuard no_grad;
  StepProfile::Phases part;
  part.next("step/act/encode");
  auto z = encode_batch(obs);
  part.next("step/act/plan_or_policy");
  const int64_t n = z.size(0);
  std::vector<ActResult> results(n);
  torch::Tensor actions;  // [N, A]
  if (with_planner && planner_ && dynamics_) {
    auto plans = fast_ ? fast_->plan_batch(*planner_, z, deterministic, acting_generator_)
                       : planner_->plan_batch(z, *actor_, *critic_, *dynamics_, deterministic,
                                              acting_generator_);
    std::vector<torch::Tensor> chosen;
    for (int64_t i = 0; i < n; ++i) {
      chosen.push_back(plans[i].action);
      results[i].plan = std::move(plans[i]);
    }
    actions = torch::stack(chosen);
  } else if (fast_) {
    actions = fast_->policy_actions(z, deterministic, acting_generator_);
  } else {
    actions = deterministic ? actor_->mean_action(z) : actor_->sample(z, acting_generator_).action;
  }
  actions = actions.to(torch::kCPU, torch::kFloat64).contiguous();
  part.finish();
  const int64_t a = actions.size(1);
  for (int64_t i = 0; i < n; ++i) {
    const double* row = actions.data_ptr<double>() + i * a;
    results[i].action.assign(row, row + a);
    results[i].latent = z[i];
  }
  return results;
}

std::vector<double> ActingModel::random_action() {
  auto u = torch::rand({spec_.action_dim}, exploration_generator_, torch::kFloat64);
  std::vector<double> action(spec_.action_dim);
  for (int64_t i = 0; i < spec_.action_dim; ++i) {
    action[i] =
        spec_.action_low[i] + (spec_.action_high[i] - spec_.action_low[i]) * u[i].item<double>();
  }
  return action;
}

void ActingModel::save(torch::serialize::OutputArchive& archive) const {
  archive.write("generator_acting", generator_state(acting_generator_));
  archive.write("generator_exploration", generator_state(exploration_generator_));
}

void ActingModel::load(torch::serialize::InputArchive& archive) {
  torch::Tensor acting, exploration;
  archive.read("generator_acting", acting);
  archive.read("generator_exploration", exploration);
  set_generator_state(acting_generator_, acting);
  set_generator_state(exploration_generator_, exploration);
}

}  // namespace prospec::core
