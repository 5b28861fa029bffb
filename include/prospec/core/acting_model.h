// The acting side: a consistent copy of the learner's encoder, actor, critic and latent dynamics
// that selects actions (plain policy, or the prospective planner when prospec.planner_enabled),
// plus the frame stack of the current episode. A ROS node acts with it on its own thread while a
// Learner trains on another: sync_from() is the only point where weights cross over.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "prospec/core/augmentation.h"
#include "prospec/core/config.h"
#include "prospec/core/networks.h"
#include "prospec/core/prospective_planner.h"
#include "prospec/core/sac_learner.h"

namespace prospec::core {

// The last `stack` rgb frames of the current episode, as the encoder takes them (CHW, oldest
// first). reset() fills every slot with the first frame (DMC frame stacking).
class FrameStack {
 public:
  FrameStack(int64_t stack, int64_t height, int64_t width);
  void reset(const std::vector<uint8_t>& hwc_rgb);  // first frame of an episode
  void push(const std::vector<uint8_t>& hwc_rgb);   // throws std::logic_error before reset()
  torch::Tensor stacked() const;                    // uint8 [3*stack, H, W] (a copy)
  bool empty() const { return !started_; }

 private:
  torch::Tensor frame_tensor(const std::vector<uint8_t>& hwc_rgb) const;
  int64_t stack_, height_, width_;
  torch::Tensor frames_;  // [stack, 3, H, W], oldest first
  bool started_ = false;
};

struct ActResult {
  std::vector<double> action;      // what to execute, within the spec's bounds
  std::optional<PlanResult> plan;  // the imagined trajectories when the planner chose it
  // The acting encoder's latent of the observation acted on [D] (undefined for the initial
  // random actions): what that step's imagination check starts from, not encoded twice.
  torch::Tensor latent;
};

class FastActing;

class ActingModel {
 public:
  ActingModel(const Config& config, const AgentSpec& spec);
  ~ActingModel();

  // Copies the learner's online networks (and dynamics) under learner.weights_mutex(): safe to
  // call while the learner's thread runs update(); never concurrently with act() on *this.
  void sync_from(const Learner& learner);

  // obs: pixels uint8 [3*stack, R, R] (FrameStack::stacked(), centre-cropped here) or state
  // float [S]. Deterministic = evaluation (policy mean / planner candidate 0 the mean).
  // with_planner = false acts with the policy alone even when the planner is enabled (the
  // paper's evaluation protocol). Throws std::invalid_argument on a wrong shape.
  ActResult act(const torch::Tensor& obs, bool deterministic, bool with_planner = true);
  // One action per row of obs [N, ...] (N streams, each row as act() takes it), in one batched
  // pass of the encoder, the policy or the planner (k candidates per stream); N = 1 is act().
  std::vector<ActResult> act_batch(const torch::Tensor& obs, bool deterministic,
                                   bool with_planner = true);
  // Uniform in the action bounds (the initial exploration steps), from its own generator.
  std::vector<double> random_action();

  bool planner_enabled() const { return planner_.has_value(); }
  ProspectivePlanner* planner() { return planner_ ? &*planner_ : nullptr; }
  torch::Tensor encode(const torch::Tensor& obs);        // [1, D] latent of one observation
  torch::Tensor encode_batch(const torch::Tensor& obs);  // [N, D] latents of obs [N, ...]
  // The dynamics model's open-loop prediction from z0 [D] under `actions` [T, A]: [T+1, D]
  // (z0 first). Throws std::logic_error when the agent has no dynamics model.
  torch::Tensor imagine(const torch::Tensor& z0, const torch::Tensor& actions);

  void save(torch::serialize::OutputArchive& archive) const;  // generator states
  void load(torch::serialize::InputArchive& archive);

 private:
  Config config_;
  AgentSpec spec_;
  torch::Device device_;
  Encoder encoder_{nullptr};
  Actor actor_{nullptr};
  Critic critic_{nullptr};
  std::shared_ptr<LatentDynamics> dynamics_;
  std::optional<ProspectivePlanner> planner_;
  // The policy and planner on packed weights (system.fast_acting on CPU); repacked at each sync.
  std::unique_ptr<FastActing> fast_;
  std::unique_ptr<Augmenter> view_;  // centre crop
  at::Generator acting_generator_, exploration_generator_;
};

}  // namespace prospec::core
