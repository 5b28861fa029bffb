// The training side of SAC from pixels or state (CURL-style, the paper's SPR-dagger base): the
// online and target networks, their optimizers, the temperature, the replay buffer, the
// optional auxiliary objective (ProSpec losses, trained jointly with the critic, eq. 11) and the
// latent dynamics it trains. One Learner is driven by one thread; weights_mutex() guards the
// weights against an acting copy being synced from another thread.
#pragma once

#include <torch/torch.h>

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "prospec/core/augmentation.h"
#include "prospec/core/auxiliary_objective.h"
#include "prospec/core/config.h"
#include "prospec/core/networks.h"
#include "prospec/core/precision_support.h"
#include "prospec/core/replay_buffer.h"
#include "prospec/core/task_description.h"

namespace prospec::core {

class LatentDynamics;

// What the learner needs to know about the task.
struct AgentSpec {
  std::string task;
  int64_t state_dim = 0;
  int64_t action_dim = 1;
  std::vector<double> action_low, action_high;  // [-1, 1] for all our tasks (tanh policy)
  int64_t extras_dim = 0;                       // per-step float vector stored in the replay
};

// The AgentSpec of `task`, with `extras_dim` floats per step beside it in the replay.
AgentSpec agent_spec(const TaskDescription& task, int64_t extras_dim = 0);

// Resolves the device of `config` (throws std::runtime_error for cuda without a GPU).
torch::Device resolve_device(const SystemConfig& config);
// How the encoders of input `shape` compute under `config` (system.encoder_precision,
// encoder_channels_last). bf16 on a CPU without native bf16 instructions (emulated bf16 is
// slower than fp32) falls back to fp32 (encoder_precision_note in precision_support.h); on the
// CPU, a layout whose convolutions libtorch gets wrong gives way to the other one
// (checked_encoder_compute in convolution_check.h). `note`, when given, receives the one line
// that says what changed (empty where nothing did).
EncoderCompute encoder_compute(const Config& config, const ObservationShape& shape,
                               std::string* note = nullptr);
// The encoder's input shape for `config` (stacked, cropped frames or the state vector).
ObservationShape observation_shape(const Config& config, const AgentSpec& spec);
ReplayLayout replay_layout(const Config& config, const AgentSpec& spec);
// Throws std::invalid_argument naming the problem for bounds that are not [-1, 1].
void check_spec(const AgentSpec& spec);

struct ActorLosses {
  torch::Tensor actor, alpha;  // scalars
  torch::Tensor log_prob;      // [B, 1]
};
// The SAC actor and temperature losses on latents `z` that are detached here, so the actor
// loss never trains the encoder (CURL). alpha = exp(log_alpha).
ActorLosses actor_and_alpha_losses(ActorImpl& actor, CriticImpl& critic, const torch::Tensor& z,
                                   const torch::Tensor& log_alpha, double target_entropy,
                                   at::Generator& gen);

// A learner update refused because a loss or the gradient norm was not finite: the message
// names which, its value and the update's index, in one line.
class NonFiniteUpdate : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Learner {
 public:
  // Builds networks (targets start as copies), optimizers and the replay buffer; the generators
  // are seeded from config.system.seed. With prospec losses on, the dynamics and the objective
  // come from prospec_factory.h.
  Learner(const Config& config, const AgentSpec& spec);
  ~Learner();
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // One gradient update from a replay batch: critic (+ auxiliary loss, jointly) every call; actor
  // and temperature every sac.actor_update_every_updates updates; the Q targets every
  // sac.critic_target_update_every_updates, the target encoder and the auxiliary targets every
  // sac.encoder_target_update_every_updates. env_steps: env steps taken so far (the auxiliary
  // loss's schedules count them). Returns training statistics (losses, alpha, Q, entropy, aux
  // stats). Holds weights_mutex() while it changes weights. Throws std::logic_error when the
  // replay is empty. Throws UpdateAbandoned (update_abandon.h), with nothing of the update done,
  // when the abandon flag is raised before its first optimiser step. Throws NonFiniteUpdate
  // when a loss or the gradient norm is NaN or infinite (a diverging learner), before the step
  // it would spoil, so that no step is taken with non-finite values: found in the critic's or
  // auxiliary losses or the gradient norms, no weight or optimiser state changed (the random
  // streams did move); found in the actor's or temperature's loss, those two steps were skipped
  // and the rest of the update (its critic step, the targets, the count) was done.
  std::map<std::string, double> update(int64_t env_steps);
  // The flag that abandons updates while it is true (checked between encoder chunks and before
  // the first optimiser step; nullptr: never). Not owned; it must outlive its use here.
  void set_abandon_flag(const std::atomic<bool>* flag) { abandon_flag_ = flag; }

  ReplayBuffer& replay() { return *replay_; }
  const ReplayBuffer& replay() const { return *replay_; }
  int64_t update_count() const { return update_count_; }
  double alpha() const;
  const Config& config() const { return config_; }
  const AgentSpec& spec() const { return spec_; }
  torch::Device device() const { return device_; }

  // The online networks (what an acting copy syncs from) and the targets.
  Encoder& encoder() { return encoder_; }
  const Encoder& encoder() const { return encoder_; }
  const Actor& actor() const { return actor_; }
  const Critic& critic() const { return critic_; }
  Actor& actor() { return actor_; }
  Critic& critic() { return critic_; }
  Encoder& target_encoder() { return target_encoder_; }
  Critic& target_critic() { return target_critic_; }
  std::shared_ptr<LatentDynamics> dynamics() const { return dynamics_; }  // null: no ProSpec
  AuxiliaryObjective* auxiliary() { return auxiliary_.get(); }
  std::mutex& weights_mutex() const { return weights_mutex_; }

  // Every tensor of the training state except the replay (nets, targets, optimizers, log alpha,
  // counter, generators, auxiliary objective). Reading checks shapes first: on any error it
  // throws and leaves *this in an unspecified state, so load into a fresh Learner, then swap.
  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

  // All learnable tensors in a fixed order (tests compare runs with it).
  std::vector<torch::Tensor> state_tensors() const;

 private:
  struct Batch;
  Batch sample_batch();
  torch::Tensor encode(Encoder& encoder, const torch::Tensor& obs);
  void update_critic(const Batch& batch, int64_t env_steps, std::map<std::string, double>& stats);
  void update_actor_and_alpha(const Batch& batch, std::map<std::string, double>& stats);
  void finish_update(const Batch& batch, std::map<std::string, double>& stats);
  void update_targets();  // each target at its own period (update_count_ before the increment)

  Config config_;
  AgentSpec spec_;
  torch::Device device_;
  Encoder encoder_{nullptr}, target_encoder_{nullptr};
  Actor actor_{nullptr};
  Critic critic_{nullptr}, target_critic_{nullptr};
  torch::Tensor log_alpha_;
  double target_entropy_;
  std::unique_ptr<torch::optim::Adam> critic_optimizer_, actor_optimizer_, alpha_optimizer_,
      auxiliary_optimizer_;
  std::shared_ptr<LatentDynamics> dynamics_;
  std::unique_ptr<AuxiliaryObjective> auxiliary_;
  std::unique_ptr<ReplayBuffer> replay_;
  std::unique_ptr<Augmenter> augmenter_;
  at::Generator sample_generator_, augment_generator_, policy_generator_;
  int64_t update_count_ = 0;
  const std::atomic<bool>* abandon_flag_ = nullptr;
  mutable std::mutex weights_mutex_;
};

}  // namespace prospec::core
