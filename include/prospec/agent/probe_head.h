// A small MLP that decodes a latent state into the torso's horizontal velocity and world
// height (vx, y, z), trained on the simulator's true body positions stored in the replay, with
// the gradient stopped at the latent: it never changes the encoder and serves visualisation of
// imagined trajectories only. Absolute x is not decodable from a camera that follows the torso,
// so the track integrates vx from the true current position (candidate_trajectories.h).
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "prospec/core/sac_learner.h"

namespace prospec::agent {

// Extras stored per replay step for the probe: {vx, y, z} of the torso.
inline constexpr int64_t kProbeTargetDim = 3;

class ProbeHead {
 public:
  ProbeHead(int64_t latent_dim, int64_t hidden, double lr, uint64_t seed);

  // One Adam step on `batch` replay observations encoded by the learner's online encoder under
  // no-grad. Call on the learner's thread between updates. Returns the MSE, or NaN when the
  // replay holds nothing yet.
  double train_step(core::Learner& learner, int64_t batch);
  // One Adam step on given pairs: latents [N, D], targets [N, 3] ({vx, y, z}). Returns the MSE.
  // train_step's step; prospec_planner_check fits its probe with it on latents it collected.
  double fit_step(const torch::Tensor& latents, const torch::Tensor& targets);
  // latents [..., D] -> [..., 3], no grad.
  torch::Tensor decode(const torch::Tensor& latents);
  // Copies the weights of `other` (the training probe) into this (acting) probe.
  void copy_from(const ProbeHead& other);

  void save(torch::serialize::OutputArchive& archive) const;
  // Throws core::CheckpointError naming the entry that is missing or does not fit; the head may
  // then be part-read, so load into a fresh one (ProbeVisualiser::read does).
  void load(torch::serialize::InputArchive& archive);

 private:
  torch::Tensor encode_batch(core::Learner& learner, const torch::Tensor& obs);
  torch::nn::Sequential net_{nullptr};
  std::unique_ptr<torch::optim::Adam> optimizer_;
  at::Generator generator_;
  std::unique_ptr<core::Augmenter> centre_;
};

}  // namespace prospec::agent
