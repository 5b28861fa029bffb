// The list of configuration keys: what each may hold and whether a checkpoint fixes it. Defaults
// and meanings are in config.h and prospec_config.h, beside the members.
#include "prospec/core/config_field.h"

namespace prospec::core {
namespace {

constexpr auto kMustMatch = CheckpointRule::kMustMatch;

// Adds the fields of one section of Config to `fields`.
template <typename Section>
class SectionFields {
 public:
  // Pointers to members through aliases: clang-format 14 and 19 space `T C::*name` differently.
  using SectionMember = Section Config::*;  // the section within Config
  template <typename T>
  using Member = T Section::*;  // a field within the section

  SectionFields(std::vector<ConfigField>& fields, const char* name, SectionMember section)
      : fields_(fields), name_(name), section_(section) {}

  template <typename T>
  void add(const char* key, Member<T> member, ConfigRange range,
           CheckpointRule checkpoint = CheckpointRule::kMayDiffer) {
    const auto section = section_;
    fields_.push_back(ConfigField{
        name_, key,
        [section, member](const Config& c) { return ConfigValue((c.*section).*member); },
        [section, member](Config& c, const ConfigValue& v) {
          (c.*section).*member = std::get<T>(v);
        },
        std::move(range), checkpoint});
  }

 private:
  std::vector<ConfigField>& fields_;
  const char* name_;
  SectionMember section_;
};

std::vector<ConfigField> make_fields() {
  std::vector<ConfigField> fields;

  SectionFields<EnvConfig> env(fields, "env", &Config::env);
  // Any name: a robot's task (the observation assembler's ~task) is not one of our simulator's.
  // A misspelt simulator task is refused where a simulator is made (sim::make_task), and the
  // agent refuses a config whose task is not the one its simulator or robot describes.
  env.add("task", &EnvConfig::task, a_name(), kMustMatch);
  env.add("action_repeat", &EnvConfig::action_repeat, at_least(1));
  env.add("observation", &EnvConfig::observation, one_of({"pixels", "state"}), kMustMatch);
  env.add("render_size", &EnvConfig::render_size, within(16, 512), kMustMatch);
  env.add("image_size", &EnvConfig::image_size, within(16, 512), kMustMatch);
  env.add("frame_stack", &EnvConfig::frame_stack, within(1, 16), kMustMatch);
  env.add("camera", &EnvConfig::camera, at_least(0));

  SectionFields<RenderConfig> render(fields, "render", &Config::render);
  // The names of prospec::sim::parse_render_backend (the core does not link the simulator).
  render.add("backend", &RenderConfig::backend, one_of({"osmesa", "egl", "auto"}));

  SectionFields<AugmentationConfig> aug(fields, "augmentation", &Config::augmentation);
  aug.add("mode", &AugmentationConfig::mode, one_of({"crop", "shift", "none"}));
  aug.add("pad", &AugmentationConfig::pad, within(0, 32));
  aug.add("intensity", &AugmentationConfig::intensity, any_value());
  aug.add("intensity_scale", &AugmentationConfig::intensity_scale, from_below(0, 0.5));

  SectionFields<NetworkConfig> net(fields, "network", &Config::network);
  net.add("num_filters", &NetworkConfig::num_filters, at_least(1), kMustMatch);
  net.add("num_conv_layers", &NetworkConfig::num_conv_layers, within(1, 8), kMustMatch);
  net.add("latent_dim", &NetworkConfig::latent_dim, at_least(1), kMustMatch);
  net.add("hidden_dim", &NetworkConfig::hidden_dim, at_least(1), kMustMatch);
  net.add("state_hidden_dim", &NetworkConfig::state_hidden_dim, at_least(1), kMustMatch);
  net.add("state_hidden_layers", &NetworkConfig::state_hidden_layers, at_least(0), kMustMatch);
  net.add("log_std_min", &NetworkConfig::log_std_min, any_value(), kMustMatch);
  net.add("log_std_max", &NetworkConfig::log_std_max, any_value(), kMustMatch);

  SectionFields<SacConfig> sac(fields, "sac", &Config::sac);
  sac.add("batch_size", &SacConfig::batch_size, at_least(1));
  sac.add("discount", &SacConfig::discount, above_up_to(0, 1));
  sac.add("init_temperature", &SacConfig::init_temperature, positive());
  sac.add("actor_lr", &SacConfig::actor_lr, positive());
  sac.add("critic_lr", &SacConfig::critic_lr, positive());
  sac.add("encoder_lr", &SacConfig::encoder_lr, positive());
  sac.add("alpha_lr", &SacConfig::alpha_lr, positive());
  sac.add("alpha_beta1", &SacConfig::alpha_beta1, from_below(0, 1));
  sac.add("alpha_beta2", &SacConfig::alpha_beta2, from_below(0, 1));
  sac.add("beta1", &SacConfig::beta1, from_below(0, 1));
  sac.add("beta2", &SacConfig::beta2, from_below(0, 1));
  sac.add("critic_tau", &SacConfig::critic_tau, above_up_to(0, 1));
  sac.add("encoder_tau", &SacConfig::encoder_tau, above_up_to(0, 1));
  sac.add("actor_update_every_updates", &SacConfig::actor_update_every_updates, at_least(1));
  sac.add("critic_target_update_every_updates", &SacConfig::critic_target_update_every_updates,
          at_least(1));
  sac.add("encoder_target_update_every_updates", &SacConfig::encoder_target_update_every_updates,
          at_least(1));
  sac.add("initial_random_env_steps", &SacConfig::initial_random_env_steps, at_least(0));
  sac.add("updates_per_step", &SacConfig::updates_per_step,
          at_least(0, "0 = act only, no learning (a trained policy deployed)"));
  sac.add("grad_clip_norm", &SacConfig::grad_clip_norm, at_least(0, "0 = no clipping"));
  sac.add("target_entropy", &SacConfig::target_entropy, at_most(0, "0 = automatic -|A|"));
  sac.add("encoder_micro_batch", &SacConfig::encoder_micro_batch,
          at_least(0, "0 = the whole batch"));

  SectionFields<ReplayConfig> replay(fields, "replay", &Config::replay);
  replay.add("capacity", &ReplayConfig::capacity, at_least(2));
  replay.add("store_body_positions", &ReplayConfig::store_body_positions, any_value());

  SectionFields<AuxiliaryConfig> aux(fields, "aux", &Config::aux);
  aux.add("sequence_length", &AuxiliaryConfig::sequence_length, within(0, 64));
  aux.add("lr", &AuxiliaryConfig::lr, positive());

  SectionFields<TrainConfig> train(fields, "train", &Config::train);
  train.add("total_env_steps", &TrainConfig::total_env_steps, at_least(1));
  train.add("eval_every_env_steps", &TrainConfig::eval_every_env_steps, at_least(1));
  train.add("eval_episodes", &TrainConfig::eval_episodes, at_least(0));
  train.add("evaluate_at_start", &TrainConfig::evaluate_at_start, any_value());
  train.add("checkpoint_every_env_steps", &TrainConfig::checkpoint_every_env_steps,
            at_least(0, "0 = only at the end"));
  train.add("checkpoint_replay", &TrainConfig::checkpoint_replay, any_value());
  train.add("keep_checkpoint_every_env_steps", &TrainConfig::keep_checkpoint_every_env_steps,
            at_least(0, "0 = none kept"));
  train.add("log_every_episodes", &TrainConfig::log_every_episodes, at_least(1));
  train.add("eval_with_planner", &TrainConfig::eval_with_planner, any_value());
  train.add("plot_eval_curve", &TrainConfig::plot_eval_curve, any_value());

  SectionFields<SystemConfig> system(fields, "system", &Config::system);
  system.add("device", &SystemConfig::device, one_of({"cpu", "cuda"}));
  system.add("learner_threads", &SystemConfig::learner_threads, within(0, 256));
  system.add("acting_threads", &SystemConfig::acting_threads, within(1, 256));
  system.add("fast_acting", &SystemConfig::fast_acting, any_value());
  system.add("encoder_precision", &SystemConfig::encoder_precision, one_of({"fp32", "bf16"}));
  system.add("encoder_channels_last", &SystemConfig::encoder_channels_last, any_value());
  system.add("seed", &SystemConfig::seed, any_value());

  SectionFields<ProSpecConfig> p(fields, "prospec", &Config::prospec);
  p.add("planner_enabled", &ProSpecConfig::planner_enabled, any_value());
  p.add("planner_candidates", &ProSpecConfig::planner_candidates, within(1, kMaxPlannerCandidates));
  p.add("planner_horizon", &ProSpecConfig::planner_horizon, within(0, kMaxPlannerHorizon));
  p.add("planner_candidate_temperature", &ProSpecConfig::planner_candidate_temperature,
        within(0, 100));
  p.add("planner_start_env_steps", &ProSpecConfig::planner_start_env_steps, within(0, 1e12));
  p.add("planner_rollout_policy", &ProSpecConfig::planner_rollout_policy,
        one_of({"sample", "mean"}));
  p.add("planner_pick", &ProSpecConfig::planner_pick, one_of({"best", "random"}));
  p.add("dynamics", &ProSpecConfig::dynamics, one_of({"flow", "mlp"}), kMustMatch);
  p.add("dynamics_hidden", &ProSpecConfig::dynamics_hidden, within(1, 65536), kMustMatch);
  p.add("flow_scale_bound", &ProSpecConfig::flow_scale_bound, within(1e-3, 20), kMustMatch);
  p.add("prediction_loss", &ProSpecConfig::prediction_loss, any_value(), kMustMatch);
  p.add("prediction_steps", &ProSpecConfig::prediction_steps, within(1, 64));
  p.add("lambda_pred", &ProSpecConfig::lambda_pred, within(0, 1e6));
  p.add("projection_hidden", &ProSpecConfig::projection_hidden, within(1, 65536), kMustMatch);
  p.add("projection_dim", &ProSpecConfig::projection_dim, within(1, 65536), kMustMatch);
  p.add("projection_target_tau", &ProSpecConfig::projection_target_tau, within(0, 1));
  p.add("prediction_batch", &ProSpecConfig::prediction_batch, within(0, 1 << 20));
  p.add("latent_consistency_weight", &ProSpecConfig::latent_consistency_weight, within(0, 1e6));
  p.add("latent_consistency_gradient", &ProSpecConfig::latent_consistency_gradient,
        one_of({"encoder", "dynamics"}));
  p.add("latent_consistency_decay", &ProSpecConfig::latent_consistency_decay, within(1e-6, 1));
  p.add("latent_consistency_steps", &ProSpecConfig::latent_consistency_steps, within(0, 64));
  p.add("cycle_loss", &ProSpecConfig::cycle_loss, any_value(), kMustMatch);
  p.add("lambda_c", &ProSpecConfig::lambda_c, within(0, 1e6));
  p.add("cycle_batch", &ProSpecConfig::cycle_batch, within(1, 1 << 20));
  p.add("virtual_trajectories", &ProSpecConfig::virtual_trajectories, within(1, 4096));
  p.add("cycle_horizon", &ProSpecConfig::cycle_horizon, within(1, 64));
  p.add("cycle_rampup_end_env_steps", &ProSpecConfig::cycle_rampup_end_env_steps, within(0, 1e12));
  p.add("cycle_distance", &ProSpecConfig::cycle_distance, one_of({"latent_mse", "projected"}));
  p.add("cycle_action_weight", &ProSpecConfig::cycle_action_weight, within(0, 1e6));
  return fields;
}

}  // namespace

const std::vector<ConfigField>& config_fields() {
  static const std::vector<ConfigField> fields = make_fields();
  return fields;
}

}  // namespace prospec::core
