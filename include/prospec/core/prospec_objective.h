#pragma once
// The ProSpec auxiliary objective (eq. 11 without J_theta):
//   lambda_pred * L_pred + lambda_c(step) * L_c
// L_pred (eq. 4, SPR-style): from the online latent of o_0, the dynamics imagines U steps with
//   the replayed actions; the online projection g and prediction head q of each imagined latent
//   are compared by cosine with the target projection g_m of the EMA target encoder's latent of
//   the real o_u; steps outside o_0's episode are masked out.
// L_c (eqs. 7-10, Algorithm 2): from `cycle_batch` start latents, M virtual trajectories of
//   random actions (uniform in [-1, 1]) go t steps forward through h and t steps back through
//   h^{-1}; d (cycle_distance) is either 1 - cos between q(g(.)) of the recovered start latent
//   and g_m(f_m(o_0)) ("projected") or the MSE of the backward latents against the forward
//   ones ("latent_mse"), plus cycle_action_weight times the MSE of the recovered actions.
// lambda_c(i) ramps up as exp(-5 (1 - i / cycle_rampup_end_env_steps)^2), i in env steps
// (Laine & Aila 2017).

#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "prospec/core/auxiliary_objective.h"
#include "prospec/core/latent_dynamics.h"
#include "prospec/core/prospec_config.h"

namespace prospec::core {

// Rows per no-grad target-encoder pass over the U future observations (pixels): CPU conv is
// super-linear in batch size, the encoder is per-sample, so chunks give the same result faster
// (CPU only: one pass on CUDA, encode_in_chunks).
inline constexpr int64_t kTargetEncoderChunk = 64;

// Online projection g, prediction head q and the EMA target projection g_m (C.1: two FC layers
// with a ReLU between, 512 hidden units).
class PredictionHeadsImpl : public torch::nn::Module {
 public:
  PredictionHeadsImpl(int64_t latent_dim, int64_t hidden, int64_t projection_dim);
  torch::Tensor online(const torch::Tensor& z);       // q(g(z))
  torch::Tensor target(const torch::Tensor& z);       // g_m(z), no grad
  std::vector<torch::Tensor> trainable_parameters();  // g and q
  void update_target(double tau);                     // g_m <- tau g + (1 - tau) g_m

 private:
  torch::nn::Sequential projection_{nullptr}, prediction_{nullptr}, target_projection_{nullptr};
};
TORCH_MODULE(PredictionHeads);

class ProSpecObjective : public AuxiliaryObjective {
 public:
  // `dynamics` must match latent_dim / action_dim and be invertible when cycle_loss is on
  // (std::invalid_argument otherwise). The random actions of the cycle loss come from the run
  // seed's GeneratorRole::kCycleLoss stream, saved with the objective. The heads' initial
  // weights come from the global generator (torch::nn::init has no generator argument).
  ProSpecObjective(const ProSpecConfig& config, std::shared_ptr<LatentDynamics> dynamics,
                   int64_t latent_dim, int64_t action_dim, uint64_t seed);

  // stats: prospec/pred_loss (eq. 4 alone), prospec/latent_consistency, prospec/cycle_loss,
  // prospec/cycle_latent_mse, prospec/cycle_action_mse, prospec/lambda_c, prospec/aux_loss
  // (those that apply).
  torch::Tensor loss(const torch::Tensor& z_online, const SequenceBatch& batch,
                     EncoderImpl& target_encoder, int64_t env_steps,
                     std::map<std::string, double>& stats) override;
  std::vector<torch::Tensor> parameters() override;  // dynamics + g + q
  void update_targets() override;                    // g_m EMA at projection_target_tau
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;
  void to(torch::Device device) override;
  std::vector<at::Generator> random_generators() override { return {cycle_generator_}; }

  // The parts of loss(), unweighted, for tests and analysis.
  torch::Tensor prediction_loss(const torch::Tensor& z_online, const SequenceBatch& batch,
                                EncoderImpl& target_encoder, std::map<std::string, double>& stats);
  // batch and target_encoder are read only by the "projected" distance (o_0's target).
  torch::Tensor cycle_loss(const torch::Tensor& z_online, const SequenceBatch& batch,
                           EncoderImpl& target_encoder, std::map<std::string, double>& stats);
  double cycle_weight(int64_t env_steps) const;  // lambda_c with the Gaussian ramp-up

  LatentDynamics& dynamics() { return *dynamics_; }
  PredictionHeadsImpl& heads() { return *heads_; }

 private:
  // The cycle loss's start latents (cycle_batch rows of z_online, each M times) and their
  // random actions [M * n, t, A], drawn from the cycle generator.
  struct CycleStart {
    int64_t starts = 0;  // n
    torch::Tensor z0, actions;
  };
  CycleStart cycle_start(const torch::Tensor& z_online);
  int64_t prediction_rows(const torch::Tensor& z_online) const;
  // The two losses from their forward rollouts: `imagined` z_hat_1..z_hat_U [b, U, D] from
  // `z_start` [b, D]; `forward` z_0..z_t of the cycle's trajectories [M * n, t + 1, D].
  torch::Tensor prediction_from(const torch::Tensor& z_start, const torch::Tensor& imagined,
                                const SequenceBatch& batch, EncoderImpl& target_encoder,
                                std::map<std::string, double>& stats);
  // The latent-consistency term (latent_consistency_*): targets f_m(o_u) [b, U, D], valid [b, U].
  torch::Tensor latent_consistency(const torch::Tensor& z_start, const torch::Tensor& imagined,
                                   const torch::Tensor& target_latents, const torch::Tensor& valid,
                                   const SequenceBatch& batch);
  torch::Tensor cycle_from(const CycleStart& start, const torch::Tensor& forward,
                           const SequenceBatch& batch, EncoderImpl& target_encoder,
                           std::map<std::string, double>& stats);
  void check_batch(const torch::Tensor& z_online, const SequenceBatch& batch) const;
  // f_m(obs) and normalize(g_m(f_m(obs))) without gradient: the target sides of the losses.
  torch::Tensor target_latent(EncoderImpl& target_encoder, const torch::Tensor& obs);
  torch::Tensor projected_target(EncoderImpl& target_encoder, const torch::Tensor& obs);

  ProSpecConfig config_;
  std::shared_ptr<LatentDynamics> dynamics_;
  PredictionHeads heads_{nullptr};
  int64_t latent_dim_, action_dim_;
  at::Generator cycle_generator_;
};

}  // namespace prospec::core
