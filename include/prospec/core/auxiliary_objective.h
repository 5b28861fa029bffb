// The plug for losses trained jointly with the critic and encoder (the paper's eq. 11:
// total = J_theta + lambda_pred L_pred + lambda_c L_c). The ProSpec losses implement it.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace prospec::core {

class EncoderImpl;

// Sampled with the SAC batch, from the same start indices (row b continues row b of obs).
struct SequenceBatch {
  torch::Tensor first_obs;   // o_0 as the encoder took it (the SAC batch's obs, augmented)
  torch::Tensor future_obs;  // [B, U, C, H, W] pixels (augmented like obs) or [B, U, S] state:
                             // observations o_1..o_U after o_0
  torch::Tensor actions;     // [B, U, A]: a_0..a_{U-1}
  torch::Tensor rewards;     // [B, U]: r_1..r_U
  torch::Tensor valid;       // [B, U] float: 1 where o_u is in the same episode as o_0 (0 rows
                             // after an episode end carry a copy of the last frame, never data
                             // from another episode)
};

class AuxiliaryObjective {
 public:
  virtual ~AuxiliaryObjective() = default;
  // z_online: online encoder output for o_0, [B, D], WITH grad (shared with the critic loss).
  // env_steps: env steps taken so far (schedules such as the cycle loss's ramp-up count them).
  // Returns a scalar added to the critic loss before the joint backward pass.
  virtual torch::Tensor loss(const torch::Tensor& z_online, const SequenceBatch& batch,
                             EncoderImpl& target_encoder, int64_t env_steps,
                             std::map<std::string, double>& stats) = 0;
  virtual std::vector<torch::Tensor> parameters() = 0;  // the learner owns one Adam for these
  // EMA of its own target heads, with the target encoder's update
  // (sac.encoder_target_update_every_updates).
  virtual void update_targets() = 0;
  virtual void save(torch::serialize::OutputArchive& archive) const = 0;
  virtual void load(torch::serialize::InputArchive& archive) = 0;
  virtual void to(torch::Device device) = 0;
  // Handles to the random generators its loss draws from (the Learner puts their states back
  // when an update is abandoned, so that an abandoned update draws nothing).
  virtual std::vector<at::Generator> random_generators() { return {}; }
};

}  // namespace prospec::core
