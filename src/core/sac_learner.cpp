#include "prospec/core/sac_learner.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "prospec/core/checkpoint.h"
#include "prospec/core/convolution_check.h"
#include "prospec/core/generators.h"
#include "prospec/core/latent_dynamics.h"
#include "prospec/core/precision_support.h"
#include "prospec/core/prospec_factory.h"
#include "prospec/core/step_profile.h"
#include "prospec/core/update_abandon.h"

namespace prospec::core {
namespace {

std::vector<torch::Tensor> all_parameters(const torch::optim::Optimizer& optimizer) {
  std::vector<torch::Tensor> params;
  for (const auto& group : optimizer.param_groups()) {
    params.insert(params.end(), group.params().begin(), group.params().end());
  }
  return params;
}

// Throws NonFiniteUpdate unless `value` (the named loss or norm of update `update`) is finite;
// `left` says what of the update was not applied.
void require_finite(double value, const char* what, int64_t update, const char* left) {
  if (std::isfinite(value)) return;
  throw NonFiniteUpdate("update " + std::to_string(update) + ": the " + what + " is " +
                        std::to_string(value) + " (the learner diverged; " + left + ")");
}
constexpr const char* kCriticStage =
    "the update was not applied, the weights are the last "
    "finite ones";
constexpr const char* kActorStage =
    "its actor and temperature steps were not applied, its critic step (taken with finite "
    "values) was";

// The L2 norm of the parameters' gradients together, as clip_grad_norm_ measures it, unchanged.
double gradient_norm(const std::vector<torch::Tensor>& parameters) {
  std::vector<torch::Tensor> norms;
  for (const auto& p : parameters) {
    if (p.grad().defined()) norms.push_back(p.grad().norm());
  }
  return norms.empty() ? 0.0 : torch::stack(norms).norm().item<double>();
}

}  // namespace

torch::Device resolve_device(const SystemConfig& config) {
  if (config.device == "cpu") return torch::kCPU;
  if (config.device == "cuda") {
    if (!torch::cuda::is_available()) {
      throw std::runtime_error("system.device is 'cuda' but libtorch sees no CUDA device");
    }
    return torch::kCUDA;
  }
  throw std::invalid_argument("system.device must be 'cpu' or 'cuda', got '" + config.device + "'");
}

EncoderCompute encoder_compute(const Config& config, const ObservationShape& shape,
                               std::string* note) {
  const auto& system = config.system;
  const std::string fallback = encoder_precision_note(system);
  EncoderCompute compute;
  compute.channels_last = system.encoder_channels_last;
  if (system.encoder_precision == "bf16" && fallback.empty()) compute.dtype = torch::kBFloat16;
  std::string layout;
  if (system.device == "cpu") {
    compute = checked_encoder_compute(config.network, shape, compute, &layout);
  }
  if (note)
    *note = fallback.empty() ? layout : layout.empty() ? fallback : fallback + "; " + layout;
  return compute;
}

ObservationShape observation_shape(const Config& config, const AgentSpec& spec) {
  ObservationShape shape;
  shape.pixels = config.pixels();
  shape.channels = 3 * config.env.frame_stack;
  shape.height = shape.width = config.env.image_size;
  shape.state_dim = spec.state_dim;
  return shape;
}

ReplayLayout replay_layout(const Config& config, const AgentSpec& spec) {
  ReplayLayout layout;
  layout.pixels = config.pixels();
  layout.frame_height = layout.frame_width = config.env.render_size;
  layout.state_dim = spec.state_dim;
  layout.action_dim = spec.action_dim;
  layout.extras_dim = config.replay.store_body_positions ? spec.extras_dim : 0;
  layout.frame_stack = config.env.frame_stack;
  layout.capacity = config.replay.capacity;
  return layout;
}

void check_spec(const AgentSpec& spec) {
  if (spec.action_dim < 1) throw std::invalid_argument("AgentSpec: action_dim must be >= 1");
  if (spec.action_low.size() != static_cast<size_t>(spec.action_dim) ||
      spec.action_high.size() != static_cast<size_t>(spec.action_dim)) {
    throw std::invalid_argument("AgentSpec: action bounds must have action_dim entries");
  }
  for (int64_t i = 0; i < spec.action_dim; ++i) {
    // The tanh policy covers exactly [-1, 1]; other bounds would need an affine map.
    if (spec.action_low[i] != -1.0 || spec.action_high[i] != 1.0) {
      throw std::invalid_argument("AgentSpec: action bounds must be [-1, 1] (tanh policy)");
    }
  }
}

struct Learner::Batch {
  torch::Tensor obs, next_obs, action, reward, discount;
  SequenceBatch sequence;
};

AgentSpec agent_spec(const TaskDescription& task, int64_t extras_dim) {
  AgentSpec spec;
  spec.task = task.task;
  spec.state_dim = task.state_dim;
  spec.action_dim = task.action_dim;
  spec.action_low = task.action_low;
  spec.action_high = task.action_high;
  spec.extras_dim = extras_dim;
  return spec;
}

Learner::Learner(const Config& config, const AgentSpec& spec)
    : config_(config),
      spec_(spec),
      device_(resolve_device(config.system)),
      sample_generator_(make_generator(config.system.seed, GeneratorRole::kReplay)),
      augment_generator_(make_generator(config.system.seed, GeneratorRole::kAugmentation)),
      policy_generator_(make_generator(config.system.seed, GeneratorRole::kLearnerPolicy)) {
  validate(config);
  check_spec(spec);
  if (!config.pixels() && spec.state_dim < 1) {
    throw std::invalid_argument("Learner: state observations need spec.state_dim >= 1");
  }
  // Initial weights come from the global generator (torch::nn::init has no generator
  // argument): seed it for this construction only and give the caller its stream back.
  auto& global = at::detail::getDefaultCPUGenerator();
  const auto caller_state = generator_state(global);
  torch::manual_seed(config.system.seed);
  struct RestoreGlobal {
    at::Generator& gen;
    torch::Tensor state;
    ~RestoreGlobal() { set_generator_state(gen, state); }
  } restore{const_cast<at::Generator&>(global), caller_state};
  const auto shape = observation_shape(config, spec);
  const auto compute = encoder_compute(config, shape);
  encoder_ = Encoder(config.network, shape, compute);
  target_encoder_ = Encoder(config.network, shape, compute);
  actor_ = Actor(config.network.latent_dim, spec.action_dim, config.network);
  critic_ = Critic(config.network.latent_dim, spec.action_dim, config.network);
  target_critic_ = Critic(config.network.latent_dim, spec.action_dim, config.network);
  copy_parameters(*encoder_, *target_encoder_);
  copy_parameters(*critic_, *target_critic_);
  for (auto* m : std::initializer_list<torch::nn::Module*>{encoder_.get(), target_encoder_.get(),
                                                           actor_.get(), critic_.get(),
                                                           target_critic_.get()}) {
    m->to(device_);
  }
  for (auto& p : target_encoder_->parameters()) p.set_requires_grad(false);
  for (auto& p : target_critic_->parameters()) p.set_requires_grad(false);

  log_alpha_ = torch::full({1}, std::log(config.sac.init_temperature),
                           torch::TensorOptions().device(device_).requires_grad(true));
  target_entropy_ = config.sac.target_entropy < 0 ? config.sac.target_entropy
                                                  : -static_cast<double>(spec.action_dim);
  const auto& s = config.sac;
  auto adam = [&s](double lr) { return torch::optim::AdamOptions(lr).betas({s.beta1, s.beta2}); };
  std::vector<torch::optim::OptimizerParamGroup> critic_groups;
  critic_groups.emplace_back(critic_->parameters(),
                             std::make_unique<torch::optim::AdamOptions>(adam(s.critic_lr)));
  critic_groups.emplace_back(encoder_->parameters(),
                             std::make_unique<torch::optim::AdamOptions>(adam(s.encoder_lr)));
  critic_optimizer_ =
      std::make_unique<torch::optim::Adam>(std::move(critic_groups), adam(s.critic_lr));
  actor_optimizer_ = std::make_unique<torch::optim::Adam>(actor_->parameters(), adam(s.actor_lr));
  alpha_optimizer_ = std::make_unique<torch::optim::Adam>(
      std::vector<torch::Tensor>{log_alpha_},
      torch::optim::AdamOptions(s.alpha_lr).betas({s.alpha_beta1, s.alpha_beta2}));

  if (config.auxiliary_enabled() || config.prospec.planner_enabled) {
    dynamics_ = make_latent_dynamics(config.prospec, config.network.latent_dim, spec.action_dim);
    dynamics_->to(device_);
    auxiliary_ = make_prospec_objective(config.prospec, dynamics_, config.network.latent_dim,
                                        spec.action_dim, config.system.seed);
    if (auxiliary_) {
      auxiliary_->to(device_);
      auxiliary_optimizer_ =
          std::make_unique<torch::optim::Adam>(auxiliary_->parameters(), adam(config.aux.lr));
    }
  }
  replay_ = std::make_unique<ReplayBuffer>(replay_layout(config, spec));
  if (config.pixels()) {
    augmenter_ = std::make_unique<Augmenter>(config.augmentation, config.env.render_size,
                                             config.env.image_size);
  }
}

Learner::~Learner() = default;

double Learner::alpha() const { return log_alpha_.detach().exp().item<double>(); }

Learner::Batch Learner::sample_batch() {
  const int64_t u = auxiliary_ ? config_.sequence_length() : 0;
  ReplayBatch raw;
  {
    StepProfile::Scope timed("update/replay_sample");
    raw = replay_->sample(config_.sac.batch_size, u, sample_generator_);
  }
  StepProfile::Scope timed("update/augment");
  Batch batch;
  // The replay stays on the host; on CUDA a batch goes over from page-locked memory without
  // blocking this thread (the copies and the augmentation after them are ordered on the
  // current stream, and the pinned blocks are not reused before their copy has finished).
  const bool cuda = device_.is_cuda();
  auto to_device = [&](const torch::Tensor& t) {
    return cuda ? t.pin_memory().to(device_, /*non_blocking=*/true) : t.to(device_);
  };
  auto view = [&](const torch::Tensor& t) {
    auto on_device = to_device(t);
    return augmenter_ ? augmenter_->augment(on_device, augment_generator_) : on_device;
  };
  batch.obs = view(raw.obs);
  batch.next_obs = view(raw.next_obs);
  batch.action = to_device(raw.action);
  batch.reward = to_device(raw.reward);
  batch.discount = to_device(raw.discount);
  if (u > 0) {
    batch.sequence.first_obs = batch.obs;
    batch.sequence.future_obs = view(raw.future_obs);
    batch.sequence.actions = to_device(raw.future_actions);
    batch.sequence.rewards = to_device(raw.future_rewards);
    batch.sequence.valid = to_device(raw.future_valid);
  }
  return batch;
}

// The encoder in chunks of sac.encoder_micro_batch rows (see encode_in_chunks).
torch::Tensor Learner::encode(Encoder& encoder, const torch::Tensor& obs) {
  return encode_in_chunks(*encoder, obs, config_.sac.encoder_micro_batch);
}

void Learner::update_critic(const Batch& batch, int64_t env_steps,
                            std::map<std::string, double>& stats) {
  torch::Tensor target_q;
  {
    StepProfile::Scope timed("update/critic/target_q");
    torch::NoGradGuard no_grad;
    auto next_z = encode(encoder_, batch.next_obs);
    auto next = actor_->sample(next_z, policy_generator_);
    auto next_target_z = encode(target_encoder_, batch.next_obs);
    auto next_v =
        target_critic_->min_q(next_target_z, next.action) - log_alpha_.exp() * next.log_prob;
    target_q = batch.reward + batch.discount * config_.sac.discount * next_v;
  }
  StepProfile::Phases part;
  part.next("update/critic/encode_obs");
  auto z = encode(encoder_, batch.obs);
  part.next("update/critic/q_loss");
  auto [q1, q2] = critic_->forward(z, batch.action);
  auto critic_loss = torch::mse_loss(q1, target_q) + torch::mse_loss(q2, target_q);
  auto loss = critic_loss;
  if (auxiliary_) {
    part.next("update/critic/aux_loss");
    auto aux = auxiliary_->loss(z, batch.sequence, *target_encoder_, env_steps, stats);
    stats["aux_loss"] = aux.item<double>();
    loss = loss + aux;
    auxiliary_optimizer_->zero_grad();
  }
  part.next("update/critic/backward");
  critic_optimizer_->zero_grad();
  loss.backward();
  part.next("update/critic/clip_and_step");
  throw_if_abandoned();  // the last point before a weight changes
  // Each optimizer's parameters clipped on their own norm, as the release does per module. The
  // critic's and encoder's norm is reported either way (train.csv's grad_norm): without a clip
  // (an infinite one) it is only measured, the gradients stay as they are.
  // The auxiliary modules' norm likewise (aux_grad_norm).
  const auto critic_parameters = all_parameters(*critic_optimizer_);
  if (config_.sac.grad_clip_norm > 0) {
    stats["grad_norm"] =
        torch::nn::utils::clip_grad_norm_(critic_parameters, config_.sac.grad_clip_norm);
    if (auxiliary_) {
      stats["aux_grad_norm"] =
          torch::nn::utils::clip_grad_norm_(auxiliary_->parameters(), config_.sac.grad_clip_norm);
    }
  } else {
    stats["grad_norm"] = gradient_norm(critic_parameters);
    if (auxiliary_) stats["aux_grad_norm"] = gradient_norm(auxiliary_->parameters());
  }
  // Before the first step: a diverged update changes nothing (the norms cover the gradients).
  stats["critic_loss"] = critic_loss.item<double>();
  require_finite(stats["critic_loss"], "critic loss", update_count_, kCriticStage);
  if (auxiliary_) {
    require_finite(stats["aux_loss"], "auxiliary loss", update_count_, kCriticStage);
    require_finite(stats["aux_grad_norm"], "auxiliary gradient norm", update_count_, kCriticStage);
  }
  require_finite(stats["grad_norm"], "critic and encoder gradient norm", update_count_,
                 kCriticStage);
  critic_optimizer_->step();
  if (auxiliary_) auxiliary_optimizer_->step();
  stats["q_mean"] = q1.detach().mean().item<double>();
  part.finish();
}

ActorLosses actor_and_alpha_losses(ActorImpl& actor, CriticImpl& critic, const torch::Tensor& z,
                                   const torch::Tensor& log_alpha, double target_entropy,
                                   at::Generator& gen) {
  auto latent = z.detach();
  auto policy = actor.sample(latent, gen);
  auto alpha = log_alpha.exp();
  ActorLosses losses;
  losses.actor = (alpha.detach() * policy.log_prob - critic.min_q(latent, policy.action)).mean();
  losses.alpha = (alpha * (-policy.log_prob - target_entropy).detach()).mean();
  losses.log_prob = policy.log_prob.detach();
  return losses;
}

void Learner::update_actor_and_alpha(const Batch& batch, std::map<std::string, double>& stats) {
  StepProfile::Phases part;
  part.next("update/actor/encode_obs");
  torch::Tensor z;
  {
    // The actor sees the encoder as just updated by the critic step, without gradient.
    torch::NoGradGuard no_grad;
    z = encode(encoder_, batch.obs);
  }
  part.next("update/actor/loss_and_step");
  auto losses =
      actor_and_alpha_losses(*actor_, *critic_, z, log_alpha_, target_entropy_, policy_generator_);
  stats["actor_loss"] = losses.actor.item<double>();
  stats["alpha_loss"] = losses.alpha.item<double>();
  require_finite(stats["actor_loss"], "actor loss", update_count_, kActorStage);
  require_finite(stats["alpha_loss"], "temperature loss", update_count_, kActorStage);
  actor_optimizer_->zero_grad();
  losses.actor.backward();
  actor_optimizer_->step();
  alpha_optimizer_->zero_grad();
  losses.alpha.backward();
  alpha_optimizer_->step();
  stats["entropy"] = -losses.log_prob.mean().item<double>();
}

void Learner::update_targets() {
  StepProfile::Scope timed("update/target_ema");
  const auto& s = config_.sac;
  if (update_count_ % s.critic_target_update_every_updates == 0) {
    soft_update(*critic_, *target_critic_, s.critic_tau);
  }
  if (update_count_ % s.encoder_target_update_every_updates == 0) {
    soft_update(*encoder_, *target_encoder_, s.encoder_tau);
    if (auxiliary_) auxiliary_->update_targets();
  }
}

std::map<std::string, double> Learner::update(int64_t env_steps) {
  std::map<std::string, double> stats;
  AbandonScope abandon(abandon_flag_);
  // An abandoned update gives its random draws back: resuming from a checkpoint taken after it
  // continues the streams as if it had never started.
  std::vector<at::Generator> generators{sample_generator_, augment_generator_, policy_generator_};
  if (auxiliary_) {
    for (auto& g : auxiliary_->random_generators()) generators.push_back(g);
  }
  std::vector<torch::Tensor> states;
  for (const auto& g : generators) states.push_back(generator_state(g));
  try {
    throw_if_abandoned();
    StepProfile::Scope timed("update");
    Batch batch = sample_batch();  // outside the lock: acting may sync meanwhile
    std::lock_guard<std::mutex> lock(weights_mutex_);
    update_critic(batch, env_steps, stats);
    finish_update(batch, stats);
  } catch (const UpdateAbandoned&) {
    for (size_t i = 0; i < generators.size(); ++i) set_generator_state(generators[i], states[i]);
    throw;
  }
  return stats;
}

// After the critic step: runs to the end, so that an update is either whole or not at all. A
// non-finite actor or temperature loss skips those two steps only: the update is finished and
// counted (its critic step stands), then the failure is thrown, so a checkpoint after it is
// consistent.
void Learner::finish_update(const Batch& batch, std::map<std::string, double>& stats) {
  AbandonScope never(nullptr);
  std::optional<NonFiniteUpdate> failure;
  if (update_count_ % config_.sac.actor_update_every_updates == 0) {
    try {
      update_actor_and_alpha(batch, stats);
    } catch (const NonFiniteUpdate& e) {
      failure = e;
    }
  }
  update_targets();
  ++update_count_;
  stats["alpha"] = log_alpha_.detach().exp().item<double>();
  if (failure) throw *failure;
}

void Learner::save(torch::serialize::OutputArchive& archive) const {
  std::lock_guard<std::mutex> lock(weights_mutex_);
  write_module(archive, "encoder", *encoder_);
  write_module(archive, "target_encoder", *target_encoder_);
  write_module(archive, "actor", *actor_);
  write_module(archive, "critic", *critic_);
  write_module(archive, "target_critic", *target_critic_);
  archive.write("log_alpha", log_alpha_.detach().cpu());
  write_optimizer(archive, "critic_optimizer", *critic_optimizer_);
  write_optimizer(archive, "actor_optimizer", *actor_optimizer_);
  write_optimizer(archive, "alpha_optimizer", *alpha_optimizer_);
  archive.write("update_count", torch::tensor({update_count_}, torch::kInt64));
  write_generator(archive, "generator_replay", sample_generator_);
  write_generator(archive, "generator_augmentation", augment_generator_);
  write_generator(archive, "generator_learner_policy", policy_generator_);
  if (auxiliary_) {
    torch::serialize::OutputArchive sub;
    auxiliary_->save(sub);
    archive.write("auxiliary", sub);
    write_optimizer(archive, "auxiliary_optimizer", *auxiliary_optimizer_);
  } else if (dynamics_) {
    write_module(archive, "dynamics", *dynamics_);
  }
}

void Learner::load(torch::serialize::InputArchive& archive) {
  std::lock_guard<std::mutex> lock(weights_mutex_);
  read_module(archive, "encoder", *encoder_);
  read_module(archive, "target_encoder", *target_encoder_);
  read_module(archive, "actor", *actor_);
  read_module(archive, "critic", *critic_);
  read_module(archive, "target_critic", *target_critic_);
  torch::Tensor log_alpha, count;
  archive.read("log_alpha", log_alpha);
  if (log_alpha.numel() != 1) throw std::runtime_error("checkpoint: bad 'log_alpha'");
  {
    torch::NoGradGuard no_grad;
    log_alpha_.copy_(log_alpha.view({1}));
  }
  read_optimizer(archive, "critic_optimizer", *critic_optimizer_);
  read_optimizer(archive, "actor_optimizer", *actor_optimizer_);
  read_optimizer(archive, "alpha_optimizer", *alpha_optimizer_);
  archive.read("update_count", count);
  update_count_ = count.item<int64_t>();
  read_generator(archive, "generator_replay", sample_generator_);
  read_generator(archive, "generator_augmentation", augment_generator_);
  read_generator(archive, "generator_learner_policy", policy_generator_);
  if (auxiliary_) {
    torch::serialize::InputArchive sub;
    if (!archive.try_read("auxiliary", sub)) {
      throw std::runtime_error("checkpoint: no auxiliary objective state (saved without ProSpec?)");
    }
    auxiliary_->load(sub);
    read_optimizer(archive, "auxiliary_optimizer", *auxiliary_optimizer_);
  } else if (dynamics_) {
    read_module(archive, "dynamics", *dynamics_);
  }
}

std::vector<torch::Tensor> Learner::state_tensors() const {
  std::vector<torch::Tensor> out;
  for (const torch::nn::Module* m : {static_cast<const torch::nn::Module*>(encoder_.get()),
                                     static_cast<const torch::nn::Module*>(target_encoder_.get()),
                                     static_cast<const torch::nn::Module*>(actor_.get()),
                                     static_cast<const torch::nn::Module*>(critic_.get()),
                                     static_cast<const torch::nn::Module*>(target_critic_.get())}) {
    for (const auto& p : m->parameters()) out.push_back(p.detach().cpu());
  }
  if (dynamics_) {
    for (const auto& p : static_cast<const torch::nn::Module&>(*dynamics_).parameters()) {
      out.push_back(p.detach().cpu());
    }
  }
  out.push_back(log_alpha_.detach().cpu());
  return out;
}

}  // namespace prospec::core
