// The whole configuration of a training run: loaded from YAML (yaml-cpp), overridable by dotted
// keys ("sac.batch_size=128"), validated with errors that name the key, and written back to YAML
// (checkpoints store it). Defaults are the paper's Table 14; anything else is commented in
// config/*.yaml and below. Each key's name, range and checkpoint rule: config_field.h. No torch
// here: ROS-only code may include this header.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "prospec/core/prospec_config.h"

namespace prospec::core {

// A configuration problem: what() names the offending key.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct EnvConfig {
  // walker_stand | walker_walk | walker_run | cartpole_swingup | finger_spin | reacher_easy |
  // cheetah_run | ball_in_cup_catch
  std::string task = "walker_walk";
  int action_repeat = 2;  // Table 14: 2 finger spin and walker walk, 8 cartpole, 4 otherwise
  std::string observation = "pixels";  // pixels | state
  int render_size = 100;  // rendered frame side; CURL renders 100 and crops 84 (not in Table 14)
  int image_size = 84;    // Table 14 "observation downsampling (84, 84)": the encoder's input side
  int frame_stack = 3;    // Table 14
  int camera = 0;
};

struct AugmentationConfig {
  // crop: random crop render_size -> image_size (offsets 0..render-image inclusive);
  // shift: pad `pad` pixels (edge replicate) then random crop back to image_size (DrQ);
  // none: centre crop only. Evaluation and acting always use the centre crop.
  std::string mode = "crop";
  int pad = 4;
  bool intensity = true;          // Table 14 "random crop & intensity"
  double intensity_scale = 0.05;  // x * (1 + scale * clamp(N(0,1), -2, 2)) per sample (SPR)
};

struct NetworkConfig {
  int num_filters = 32;         // CURL uses 32 (the ProSpec code 64: not stated in the paper)
  int num_conv_layers = 4;      // C.1: four conv layers
  int latent_dim = 50;          // CURL
  int hidden_dim = 1024;        // actor and critic MLPs (CURL)
  int state_hidden_dim = 256;   // state encoder's hidden layer (ours; not in the paper)
  int state_hidden_layers = 1;  // state encoder's hidden layers before fc->LN->tanh
  double log_std_min = -10, log_std_max = 2;  // CURL
};

struct SacConfig {
  int batch_size = 512;                                            // Table 14
  double discount = 0.99;                                          // Table 14
  double init_temperature = 0.1;                                   // Table 14
  double actor_lr = 1e-4, critic_lr = 1e-4, encoder_lr = 1e-4;     // Table 14 (encoder with critic)
  double alpha_lr = 1e-4, alpha_beta1 = 0.5, alpha_beta2 = 0.999;  // Table 14
  double beta1 = 0.9, beta2 = 0.999;   // Table 14 actor/critic/encoder Adam
  double critic_tau = 0.01;            // Table 14 Q-function EMA
  double encoder_tau = 0.05;           // Table 14 target network EMA (encoder)
  int actor_update_every_updates = 2;  // CURL: actor and temperature every 2 updates
  // Table 14 "critic target update freq 2": the twin Q targets (EMA critic_tau) every 2 updates.
  int critic_target_update_every_updates = 2;
  // Table 14 "target network update period 1": the EMA target encoder (encoder_tau, also the
  // critic target's encoder, as in CURL) and the prediction loss's g_m, every update.
  int encoder_target_update_every_updates = 1;
  // Table 14 "initial exploration steps 1K", counted in env steps like "training steps 100K"
  // beside it (docs/algorithm.md sec. 7): 500 agent steps on walker (repeat 2), 125 on cartpole.
  int64_t initial_random_env_steps = 1000;
  int updates_per_step = 1;  // one update per agent step
  // Global L2 norm the critic+encoder and the auxiliary gradients are clipped to before each
  // step; 0 = no clipping (the paper says none; the authors' release clips at 10).
  double grad_clip_norm = 0;
  double target_entropy = 0;  // 0 = automatic, -|A|
  // Rows per encoder forward/backward chunk in every encoder pass of an update (0 = the whole
  // batch at once). Each chunk is its own conv node in the autograd graph, so the result is the
  // full-batch gradient up to float summation order. 64 because CPU conv backward here is
  // super-linear above batch 128 (5.4x faster at 512, docs/studies/learning_core.md). CPU only: on
  // CUDA every pass is one (encode_in_chunks).
  int encoder_micro_batch = 64;
};

struct ReplayConfig {
  int capacity = 100000;              // Table 14
  bool store_body_positions = false;  // per-step float vector for a probe head (visualisation)
};

// Sequences sampled with the SAC batch for an AuxiliaryObjective (the ProSpec losses).
struct AuxiliaryConfig {
  // U future observations after o_0; 0 = prospec.prediction_steps (when a ProSpec loss is on).
  int sequence_length = 0;
  double lr = 1e-4;  // Adam lr of the objective's own parameters (Table 14)
};

struct TrainConfig {
  int64_t total_env_steps = 100000;      // Table 14 "training steps 100K", env steps incl. repeat
  int64_t eval_every_env_steps = 10000;  // ours (CURL evaluates every 10k env steps)
  int eval_episodes = 10;                // Table 14
  // ours: a fresh run evaluates first at 0 env steps (its untrained policy), so that each curve
  // starts at the same point; false: first at eval_every_env_steps.
  bool evaluate_at_start = true;
  int64_t checkpoint_every_env_steps = 50000;  // ours
  // Periodic checkpoints also hold the replay buffer, so that a resume continues the same run
  // (without it a resumed learner restarts from an empty replay). Pixels at Table 14's
  // capacity make that ~2 GB per checkpoint: set false where disk matters more than resuming.
  bool checkpoint_replay = true;
  // prospec_train also keeps the weights at each multiple of this (out/checkpoints/<env steps>/,
  // no replay: ~1 MB from state) for checks of the run's middle, e.g. prospec_planner_check at
  // 20k and 50k env steps; 0 = only the latest checkpoint. Resuming from one starts with an
  // empty replay.
  int64_t keep_checkpoint_every_env_steps = 0;  // ours
  int log_every_episodes = 1;
  // The evaluation protocol: false = the policy mean, planner off (the paper's supplement: "the
  // planning branch is disabled during evaluation and inference"); true = the planner acts.
  // When the planner is enabled every evaluation also runs the other mode and records both.
  bool eval_with_planner = false;
  // After each evaluation, <run dir>/eval.png from eval.csv (gnuplot, when installed; a
  // separate process, so nothing waits for it).
  bool plot_eval_curve = true;
};

struct SystemConfig {
  std::string device = "cpu";  // cpu | cuda (cuda: a clear error when torch sees no GPU)
  // libtorch intra-op threads for learning and for acting. Acting is batch 1: one thread is
  // fastest there (docs/studies/ros_loop.md, "Thread counts"). learner_threads 0 = auto
  // (learner_threads_for): one run gets the machine's cores; a grid of runs side by side sets 1.
  int learner_threads = 0;
  int acting_threads = 1;
  // The learner's thread count: learner_threads, or for 0 the cores this process may run on,
  // less one (at least one) where acting runs alongside learning (the node's async mode)
  // rather than taking turns with it (prospec_train, the node's reproducible mode).
  int learner_threads_for(bool acting_alongside) const;
  // The acting copy's policy, critic and flow dynamics on packed weights without libtorch's
  // per-op dispatch (FastActing): the same actions and plans to float rounding, the same random
  // draws, about 3x less planner time per action (docs/studies/acting_and_planner.md, "ProSpec
  // components"). CPU and planner only (device cuda, and the plain policy of ProSpec-NP, act on
  // libtorch, whose sync is cheaper than repacking); false acts on the libtorch networks.
  bool fast_acting = true;
  // The pixel encoder's arithmetic (EncoderCompute in networks.h): fp32, or bf16 for its
  // convolutions and fc (fp32 weights, gradients, optimiser state, losses and TD targets). On a
  // CPU with native bf16 (AVX512-BF16 or AMX) oneDNN runs a bf16 pixel update ~2-3x faster
  // (docs/studies/pixel_updates.md, "Pixel updates in bf16"); on one without, bf16 falls back to
  // fp32 with a one-line note. Table 14 says nothing of precision: fp32 is the reference.
  std::string encoder_precision = "fp32";  // fp32 | bf16
  // NHWC activations for the encoder's convolutions (channels-last, oneDNN's native layout).
  bool encoder_channels_last = false;
  uint64_t seed = 1;
};

// How camera images are rendered (the trainer's simulator; the ROS simulator node takes its
// ~render_backend parameter instead).
struct RenderConfig {
  // osmesa | egl | auto. osmesa: Mesa's software GL, what docs/RESULTS.md measured; egl: a GPU
  // through EGL (or Mesa surfaceless on a CPU: the same pixels, test_sim_render_backends); auto:
  // EGL where a context can be made, else OSMesa with a one-line log of why.
  std::string backend = "osmesa";
};

struct Config {
  EnvConfig env;
  RenderConfig render;
  AugmentationConfig augmentation;
  NetworkConfig network;
  SacConfig sac;
  ReplayConfig replay;
  AuxiliaryConfig aux;
  TrainConfig train;
  SystemConfig system;
  ProSpecConfig prospec;

  bool pixels() const { return env.observation == "pixels"; }
  bool auxiliary_enabled() const { return prospec.prediction_loss || prospec.cycle_loss; }
  // Agent steps of uniform random exploration: sac.initial_random_env_steps / action repeat,
  // rounded up.
  int64_t initial_random_agent_steps() const;
  // The agent step count from which learner updates run (at least one transition stored).
  int64_t first_update_agent_steps() const {
    return std::max<int64_t>(1, initial_random_agent_steps());
  }
  // Whether the evaluation protocol's return is the planner's (train.eval_with_planner, and
  // only when there is a planner); otherwise the policy mean's.
  bool evaluation_protocol_plans() const {
    return train.eval_with_planner && prospec.planner_enabled;
  }
  // U of the sampled SequenceBatch (0 when no auxiliary objective runs).
  int sequence_length() const;
};

// Parses YAML text (missing keys keep their defaults; unknown keys are an error). Throws
// ConfigError naming the key on a bad type, unknown key or invalid value.
Config parse_config(const std::string& yaml_text);
Config load_config_file(const std::string& path);  // also ConfigError when the file is missing
// Applies "a.b=value" overrides in order (value parsed as YAML), then validates.
void apply_overrides(Config& config, const std::vector<std::string>& assignments);
// Applies a partial config file (sections and keys as in config/*.yaml, e.g. a hardware
// profile such as config/profiles/cpu_state.yaml) on top of `config`, as overrides in file
// order, then validates. ConfigError naming the file and key; `config` unchanged on error.
void apply_profile_file(Config& config, const std::string& path);
void validate(const Config& config);        // ConfigError naming the key
std::string to_yaml(const Config& config);  // parse_config(to_yaml(c)) reproduces c

}  // namespace prospec::core
