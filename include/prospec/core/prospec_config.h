#pragma once
// Configuration of the ProSpec components (flow dynamics, prospective planner, consistency
// losses): the `prospec` section of Config. No torch here: ROS code and the config tooling
// include it.
//
// Defaults are the paper's Table 14; every value the paper leaves open is a named field, and
// docs/algorithm.md says which choice it is and why.

#include <cstdint>
#include <string>

namespace prospec::core {

struct ProSpecConfig {
  // --- Prospective planner (Algorithm 1, eq. 32) ---
  bool planner_enabled = true;  // false = ProSpec-NP ablation
  int planner_candidates = 3;   // k (Table 14)
  int planner_horizon = 6;      // t (Table 14): imagined steps after the first action
  // How the policy picks the actions of imagined steps j >= 1: "sample" (Algorithm 1:
  // a ~ pi(z_hat)) or "mean" (the tanh-squashed mean, as the authors' release does).
  std::string planner_rollout_policy = "sample";
  // Which candidate's first action runs: "best" (eq. 32: the highest CQ) or "random" (one of
  // the same k candidates uniformly at random, from the acting generator): the control that
  // tells what the pick by CQ adds over acting on one policy sample (docs/algorithm.md).
  std::string planner_pick = "best";
  // Spread of the candidates' first actions (issue 26; 1 = Algorithm 1's policy samples): each
  // is tanh(mu + T * std * eps), the policy's Gaussian with its std scaled by T. T > 1 makes
  // the k candidates differ more than k policy samples do, T = 0 makes them all the mean.
  // Evaluation's candidate 0 stays the policy mean.
  double planner_candidate_temperature = 1.0;
  // Env steps before the planner chooses the actions that collect data (issue 28; 0 = the
  // paper's Algorithm 2, the planner from the first policy step): until then training acts by
  // the policy's own draw, as ProSpec-NP does. Its critic and model are untrained at first;
  // the authors' release never plans while collecting. Evaluation's modes are not affected.
  int64_t planner_start_env_steps = 0;

  // --- Latent dynamics h (eqs. 2-3, 19-22) ---
  std::string dynamics = "flow";  // "flow" (FDM) | "mlp" (ProSpec-MLP ablation, C.1)
  int dynamics_hidden = 256;      // hidden units of each coupling net / of the MLP dynamics
  // Log-scales of the coupling are soft-clamped: sc = b * tanh(raw / b), so exp(sc) lies in
  // [e^-b, e^b]; keeps long forward/backward chains finite (RealNVP's usual tanh bound).
  double flow_scale_bound = 2.0;

  // --- Prediction loss (eq. 4, SPR-style) ---
  bool prediction_loss = true;
  int prediction_steps = 5;             // U: imagined steps compared with real future observations
  double lambda_pred = 1.0;             // Table 14
  int projection_hidden = 512;          // g and q: two FC layers with 512 hidden units (C.1)
  int projection_dim = 512;             // output size of g, q and g_m
  double projection_target_tau = 0.05;  // EMA rate of g_m (Table 14 "target network EMA")
  // Rows of the SAC batch the prediction loss uses (its first rows; the batch is a uniform
  // sample): 0 = the whole SAC batch (512, what Table 14's one batch size implies); the authors'
  // release uses 128.
  int prediction_batch = 0;
  // Not in the paper (0 = the paper): adds this weight x sum over the U steps of the MSE between
  // the imagined latent z_hat_u and the target encoder's latent of o_u to eq. 4 (TD-MPC's latent
  // consistency), so that the planner's critic scores imagined latents from the distribution it
  // was trained on (docs/algorithm.md sec. 2, docs/studies/planner_value.md, "What the planner's
  // choices are worth").
  double latent_consistency_weight = 0.0;
  // Where the latent-consistency term's gradient goes (issue 26): "encoder" = through z_hat's
  // start latent into the online encoder as well as into the dynamics (as eq. 4's does);
  // "dynamics" = the start latent detached, so the term trains h alone and the representation
  // is shaped by SAC and the paper's losses only. The target side never has a gradient.
  std::string latent_consistency_gradient = "encoder";
  // Step u's term (u = 0 for z_hat_1) weighted latent_consistency_decay^u (TD-MPC2: 0.5);
  // 1 = every step alike.
  double latent_consistency_decay = 1.0;
  // Imagined steps the term covers, from the first: 0 = all U (prediction_steps); at most U.
  int latent_consistency_steps = 0;

  // --- Cycle-consistency loss (eqs. 7-10, Algorithm 2) ---
  bool cycle_loss = true;         // false = ProSpec-NC ablation
  double lambda_c = 1.0;          // Table 14
  int cycle_batch = 128;          // start latents per update (Table 14)
  int virtual_trajectories = 10;  // M (Table 14)
  int cycle_horizon = 6;          // t of Algorithm 2 (forward steps, then as many back)
  // lambda_c(i) = lambda_c * exp(-5 (1 - min(i / cycle_rampup_end_env_steps, 1))^2) with i the
  // env steps taken so far (Table 14 "ramp-up i_end = 50K" beside "training steps 100K", env
  // steps; Laine & Aila); 0 disables the ramp-up.
  int64_t cycle_rampup_end_env_steps = 50000;
  // d of eq. 10 (docs/algorithm.md sec. 3): "latent_mse" = MSE of the backward latents against
  // the forward ones; "projected" = 1 - cos between q(g(z_check_0)) of the recovered start
  // latent and g_m(f_m(o_0)) of the real first observation (PlayVirtual's, target side without
  // gradient). Both add cycle_action_weight x the MSE of the recovered actions. Default: the one
  // that learned best in the comparison of docs/studies/faithfulness.md (issue 9; walker_walk 3
  // seeds).
  std::string cycle_distance = "latent_mse";
  double cycle_action_weight = 1.0;  // weight of the recovered-action term of d in eq. 10
};

// Checks ranges and combinations; throws ConfigError (a std::invalid_argument) naming the
// offending key. Reading and writing YAML: config.h, the keys and their ranges: config_field.h.
void validate(const ProSpecConfig& config);

// Upper limits validate() enforces (sane sizes for 50-d latents and one CPU core per action).
inline constexpr int kMaxPlannerCandidates = 256;
inline constexpr int kMaxPlannerHorizon = 64;

}  // namespace prospec::core
