#include "prospec/core/config.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "prospec/core/renamed_keys.h"

namespace prospec::core {
namespace {

template <typename T>
void read_value(const YAML::Node& section, const std::string& section_name, const char* key,
                T& field, std::set<std::string>& known) {
  known.insert(key);
  const YAML::Node value = section[key];
  if (!value) return;
  try {
    field = value.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError("config: '" + section_name + "." + key + "' has a value of the wrong type");
  }
}

void reject_unknown(const YAML::Node& section, const std::string& name,
                    const std::set<std::string>& known) {
  for (const auto& item : section) {
    const auto key = item.first.as<std::string>();
    if (!known.count(key)) {
      throw ConfigError("config: unknown key '" + name + "." + key + "'" +
                        renamed_key_hint(name + "." + key));
    }
  }
}

// Reads one section with `fill` (which calls read_value per field).
void read_section(const YAML::Node& root, const std::string& name,
                  const std::function<void(const YAML::Node&, std::set<std::string>&)>& fill) {
  const YAML::Node section = root[name];
  if (!section || section.IsNull()) return;
  if (!section.IsMap()) throw ConfigError("config: '" + name + "' must be a map");
  std::set<std::string> known;
  fill(section, known);
  reject_unknown(section, name, known);
}

void parse_sections(const YAML::Node& root, Config& c) {
  read_section(root, "env", [&](const YAML::Node& n, std::set<std::string>& k) {
    read_value(n, "env", "task", c.env.task, k);
    read_value(n, "env", "action_repeat", c.env.action_repeat, k);
    read_value(n, "env", "observation", c.env.observation, k);
    read_value(n, "env", "render_size", c.env.render_size, k);
    read_value(n, "env", "image_size", c.env.image_size, k);
    read_value(n, "env", "frame_stack", c.env.frame_stack, k);
    read_value(n, "env", "camera", c.env.camera, k);
  });
  read_section(root, "augmentation", [&](const YAML::Node& n, std::set<std::string>& k) {
    read_value(n, "augmentation", "mode", c.augmentation.mode, k);
    read_value(n, "augmentation", "pad", c.augmentation.pad, k);
    read_value(n, "augmentation", "intensity", c.augmentation.intensity, k);
    read_value(n, "augmentation", "intensity_scale", c.augmentation.intensity_scale, k);
  });
  read_section(root, "network", [&](const YAML::Node& n, std::set<std::string>& k) {
    read_value(n, "network", "num_filters", c.network.num_filters, k);
    read_value(n, "network", "num_conv_layers", c.network.num_conv_layers, k);
    read_value(n, "network", "latent_dim", c.network.latent_dim, k);
    read_value(n, "network", "hidden_dim", c.network.hidden_dim, k);
    read_value(n, "network", "state_hidden_dim", c.network.state_hidden_dim, k);
    read_value(n, "network", "state_hidden_layers", c.network.state_hidden_layers, k);
    read_value(n, "network", "log_std_min", c.network.log_std_min, k);
    read_value(n, "network", "log_std_max", c.network.log_std_max, k);
  });
  read_section(root, "sac", [&](const YAML::Node& n, std::set<std::string>& k) {
    auto& s = c.sac;
    read_value(n, "sac", "batch_size", s.batch_size, k);
    read_value(n, "sac", "discount", s.discount, k);
    read_value(n, "sac", "init_temperature", s.init_temperature, k);
    read_value(n, "sac", "actor_lr", s.actor_lr, k);
    read_value(n, "sac", "critic_lr", s.critic_lr, k);
    read_value(n, "sac", "encoder_lr", s.encoder_lr, k);
    read_value(n, "sac", "alpha_lr", s.alpha_lr, k);
    read_value(n, "sac", "alpha_beta1", s.alpha_beta1, k);
    read_value(n, "sac", "alpha_beta2", s.alpha_beta2, k);
    read_value(n, "sac", "beta1", s.beta1, k);
    read_value(n, "sac", "beta2", s.beta2, k);
    read_value(n, "sac", "critic_tau", s.critic_tau, k);
    read_value(n, "sac", "encoder_tau", s.encoder_tau, k);
    read_value(n, "sac", "actor_update_every_updates", s.actor_update_every_updates, k);
    read_value(n, "sac", "critic_target_update_every_updates", s.critic_target_update_every_updates,
               k);
    read_value(n, "sac", "encoder_target_update_every_updates",
               s.encoder_target_update_every_updates, k);
    read_value(n, "sac", "initial_random_env_steps", s.initial_random_env_steps, k);
    read_value(n, "sac", "updates_per_step", s.updates_per_step, k);
    read_value(n, "sac", "grad_clip_norm", s.grad_clip_norm, k);
    read_value(n, "sac", "target_entropy", s.target_entropy, k);
    read_value(n, "sac", "encoder_micro_batch", s.encoder_micro_batch, k);
  });
  read_section(root, "replay", [&](const YAML::Node& n, std::set<std::string>& k) {
    read_value(n, "replay", "capacity", c.replay.capacity, k);
    read_value(n, "replay", "store_body_positions", c.replay.store_body_positions, k);
  });
  read_section(root, "aux", [&](const YAML::Node& n, std::set<std::string>& k) {
    read_value(n, "aux", "sequence_length", c.aux.sequence_length, k);
    read_value(n, "aux", "lr", c.aux.lr, k);
  });
  read_section(root, "train", [&](const YAML::Node& n, std::set<std::string>& k) {
    auto& t = c.train;
    read_value(n, "train", "total_env_steps", t.total_env_steps, k);
    read_value(n, "train", "eval_every_env_steps", t.eval_every_env_steps, k);
    read_value(n, "train", "eval_episodes", t.eval_episodes, k);
    read_value(n, "train", "checkpoint_every_env_steps", t.checkpoint_every_env_steps, k);
    read_value(n, "train", "checkpoint_replay", t.checkpoint_replay, k);
    read_value(n, "train", "log_every_episodes", t.log_every_episodes, k);
    read_value(n, "train", "eval_with_planner", t.eval_with_planner, k);
  });
  read_section(root, "system", [&](const YAML::Node& n, std::set<std::string>& k) {
    read_value(n, "system", "device", c.system.device, k);
    read_value(n, "system", "learner_threads", c.system.learner_threads, k);
    read_value(n, "system", "acting_threads", c.system.acting_threads, k);
    read_value(n, "system", "seed", c.system.seed, k);
  });
  if (root["prospec"] && !root["prospec"].IsNull()) {
    try {
      c.prospec = parse_prospec_config(root["prospec"]);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("config: prospec: ") + e.what());
    }
  }
}

const std::set<std::string> kSections = {"env", "augmentation", "network", "sac",    "replay",
                                         "aux", "train",        "system",  "prospec"};

void require(bool ok, const std::string& key, const std::string& why) {
  if (!ok) throw ConfigError("config: '" + key + "' " + why);
}

YAML::Node parse_yaml(const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(std::string("config: not valid YAML: ") + e.what());
  }
}

}  // namespace

int Config::sequence_length() const {
  if (!auxiliary_enabled()) return 0;
  return aux.sequence_length > 0 ? aux.sequence_length : std::max(1, prospec.prediction_steps);
}

int64_t Config::initial_random_agent_steps() const {
  const int64_t repeat = std::max(1, env.action_repeat);
  return (sac.initial_random_env_steps + repeat - 1) / repeat;
}

Config parse_config(const std::string& yaml_text) {
  const YAML::Node root = parse_yaml(yaml_text);
  Config config;
  if (root.IsNull()) {
    validate(config);
    return config;
  }
  if (!root.IsMap()) throw ConfigError("config: the document must be a map of sections");
  for (const auto& item : root) {
    const auto key = item.first.as<std::string>();
    if (!kSections.count(key)) throw ConfigError("config: unknown section '" + key + "'");
  }
  parse_sections(root, config);
  validate(config);
  return config;
}

Config load_config_file(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ConfigError("config: cannot read file '" + path + "'");
  std::stringstream text;
  text << file.rdbuf();
  try {
    return parse_config(text.str());
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

void apply_overrides(Config& config, const std::vector<std::string>& assignments) {
  YAML::Node root = parse_yaml(to_yaml(config));
  for (const auto& assignment : assignments) {
    const auto eq = assignment.find('=');
    const auto dot = assignment.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
        dot + 1 == eq) {
      throw ConfigError("config override '" + assignment + "': expected section.key=value");
    }
    const auto section = assignment.substr(0, dot);
    const auto key = assignment.substr(dot + 1, eq - dot - 1);
    if (!kSections.count(section)) {
      throw ConfigError("config override '" + assignment + "': unknown section '" + section + "'");
    }
    if (!root[section][key]) {
      throw ConfigError("config override '" + assignment + "': unknown key '" + section + "." +
                        key + "'" + renamed_key_hint(section + "." + key));
    }
    root[section][key] = parse_yaml(assignment.substr(eq + 1));
  }
  YAML::Emitter out;
  out << root;
  config = parse_config(out.c_str());  // parses + validates; `config` unchanged on error
}

void apply_profile_file(Config& config, const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ConfigError("config profile: cannot read file '" + path + "'");
  std::stringstream text;
  text << file.rdbuf();
  try {
    const YAML::Node root = parse_yaml(text.str());
    if (root.IsNull()) return;
    if (!root.IsMap()) throw ConfigError("config: the document must be a map of sections");
    std::vector<std::string> assignments;
    for (const auto& section : root) {
      const auto name = section.first.as<std::string>();
      if (!kSections.count(name)) throw ConfigError("config: unknown section '" + name + "'");
      if (section.second.IsNull()) continue;
      if (!section.second.IsMap()) throw ConfigError("config: '" + name + "' must be a map");
      for (const auto& item : section.second) {
        YAML::Emitter value;
        value << YAML::Flow << item.second;
        assignments.push_back(name + "." + item.first.as<std::string>() + "=" + value.c_str());
      }
    }
    apply_overrides(config, assignments);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

void validate(const Config& c) {
  // The names of prospec::sim::task_names() (the core does not link the simulator).
  static const std::set<std::string> tasks = {
      "walker_stand", "walker_walk",  "walker_run",  "cartpole_swingup",
      "finger_spin",  "reacher_easy", "cheetah_run", "ball_in_cup_catch"};
  require(tasks.count(c.env.task) > 0, "env.task",
          "must be walker_stand, walker_walk, walker_run, cartpole_swingup, finger_spin, "
          "reacher_easy, cheetah_run or ball_in_cup_catch");
  require(c.env.action_repeat >= 1, "env.action_repeat", "must be >= 1");
  require(c.env.observation == "pixels" || c.env.observation == "state", "env.observation",
          "must be 'pixels' or 'state'");
  require(c.env.image_size >= 16 && c.env.image_size <= 512, "env.image_size",
          "must be in [16, 512]");
  require(c.env.render_size >= c.env.image_size && c.env.render_size <= 512, "env.render_size",
          "must be in [env.image_size, 512]");
  require(c.env.frame_stack >= 1 && c.env.frame_stack <= 16, "env.frame_stack",
          "must be in [1, 16]");
  require(c.env.camera >= 0, "env.camera", "must be >= 0");
  const auto& a = c.augmentation;
  require(a.mode == "crop" || a.mode == "shift" || a.mode == "none", "augmentation.mode",
          "must be crop, shift or none");
  require(a.mode != "shift" || c.env.render_size == c.env.image_size, "augmentation.mode",
          "'shift' needs env.render_size == env.image_size");
  require(a.pad >= 0 && a.pad <= 32, "augmentation.pad", "must be in [0, 32]");
  require(a.intensity_scale >= 0 && a.intensity_scale < 0.5, "augmentation.intensity_scale",
          "must be in [0, 0.5)");
  const auto& n = c.network;
  require(n.num_filters >= 1, "network.num_filters", "must be >= 1");
  require(n.num_conv_layers >= 1 && n.num_conv_layers <= 8, "network.num_conv_layers",
          "must be in [1, 8]");
  require(n.latent_dim >= 1, "network.latent_dim", "must be >= 1");
  require(n.hidden_dim >= 1, "network.hidden_dim", "must be >= 1");
  require(n.state_hidden_dim >= 1, "network.state_hidden_dim", "must be >= 1");
  require(n.state_hidden_layers >= 0, "network.state_hidden_layers", "must be >= 0");
  require(n.log_std_min < n.log_std_max, "network.log_std_min", "must be < network.log_std_max");
  const auto& s = c.sac;
  require(s.batch_size >= 1, "sac.batch_size", "must be >= 1");
  require(s.discount > 0 && s.discount <= 1, "sac.discount", "must be in (0, 1]");
  require(s.init_temperature > 0, "sac.init_temperature", "must be > 0");
  require(s.actor_lr > 0, "sac.actor_lr", "must be > 0");
  require(s.critic_lr > 0, "sac.critic_lr", "must be > 0");
  require(s.encoder_lr > 0, "sac.encoder_lr", "must be > 0");
  require(s.alpha_lr > 0, "sac.alpha_lr", "must be > 0");
  for (auto [value, key] : {std::pair{s.beta1, "sac.beta1"},
                            {s.beta2, "sac.beta2"},
                            {s.alpha_beta1, "sac.alpha_beta1"},
                            {s.alpha_beta2, "sac.alpha_beta2"}}) {
    require(value >= 0 && value < 1, key, "must be in [0, 1)");
  }
  require(s.critic_tau > 0 && s.critic_tau <= 1, "sac.critic_tau", "must be in (0, 1]");
  require(s.encoder_tau > 0 && s.encoder_tau <= 1, "sac.encoder_tau", "must be in (0, 1]");
  require(s.actor_update_every_updates >= 1, "sac.actor_update_every_updates", "must be >= 1");
  require(s.critic_target_update_every_updates >= 1, "sac.critic_target_update_every_updates",
          "must be >= 1");
  require(s.encoder_target_update_every_updates >= 1, "sac.encoder_target_update_every_updates",
          "must be >= 1");
  require(s.initial_random_env_steps >= 0, "sac.initial_random_env_steps", "must be >= 0");
  require(s.updates_per_step >= 1, "sac.updates_per_step", "must be >= 1");
  require(s.grad_clip_norm >= 0, "sac.grad_clip_norm", "must be >= 0 (0 = no clipping)");
  require(s.target_entropy <= 0, "sac.target_entropy", "must be <= 0 (0 = automatic -|A|)");
  require(s.encoder_micro_batch >= 0, "sac.encoder_micro_batch", "must be >= 0");
  require(c.replay.capacity >= 2, "replay.capacity", "must be >= 2");
  require(c.aux.sequence_length >= 0 && c.aux.sequence_length <= 64, "aux.sequence_length",
          "must be in [0, 64]");
  require(c.aux.lr > 0, "aux.lr", "must be > 0");
  const auto& t = c.train;
  require(t.total_env_steps >= 1, "train.total_env_steps", "must be >= 1");
  require(t.eval_every_env_steps >= 1, "train.eval_every_env_steps", "must be >= 1");
  require(t.eval_episodes >= 0, "train.eval_episodes", "must be >= 0");
  require(t.checkpoint_every_env_steps >= 0, "train.checkpoint_every_env_steps",
          "must be >= 0 (0 = only at the end)");
  require(t.log_every_episodes >= 1, "train.log_every_episodes", "must be >= 1");
  require(c.system.device == "cpu" || c.system.device == "cuda", "system.device",
          "must be 'cpu' or 'cuda'");
  require(c.system.learner_threads >= 1 && c.system.learner_threads <= 256,
          "system.learner_threads", "must be in [1, 256]");
  require(c.system.acting_threads >= 1 && c.system.acting_threads <= 256, "system.acting_threads",
          "must be in [1, 256]");
  try {
    validate(c.prospec);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("config: prospec: ") + e.what());
  }
}

std::string to_yaml(const Config& c) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  auto section = [&out](const char* name) {
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
  };
  auto end = [&out] { out << YAML::EndMap; };
  auto kv = [&out](const char* key, const auto& value) {
    out << YAML::Key << key << YAML::Value << value;
  };
  section("env");
  kv("task", c.env.task);
  kv("action_repeat", c.env.action_repeat);
  kv("observation", c.env.observation);
  kv("render_size", c.env.render_size);
  kv("image_size", c.env.image_size);
  kv("frame_stack", c.env.frame_stack);
  kv("camera", c.env.camera);
  end();
  section("augmentation");
  kv("mode", c.augmentation.mode);
  kv("pad", c.augmentation.pad);
  kv("intensity", c.augmentation.intensity);
  kv("intensity_scale", c.augmentation.intensity_scale);
  end();
  section("network");
  kv("num_filters", c.network.num_filters);
  kv("num_conv_layers", c.network.num_conv_layers);
  kv("latent_dim", c.network.latent_dim);
  kv("hidden_dim", c.network.hidden_dim);
  kv("state_hidden_dim", c.network.state_hidden_dim);
  kv("state_hidden_layers", c.network.state_hidden_layers);
  kv("log_std_min", c.network.log_std_min);
  kv("log_std_max", c.network.log_std_max);
  end();
  const auto& s = c.sac;
  section("sac");
  kv("batch_size", s.batch_size);
  kv("discount", s.discount);
  kv("init_temperature", s.init_temperature);
  kv("actor_lr", s.actor_lr);
  kv("critic_lr", s.critic_lr);
  kv("encoder_lr", s.encoder_lr);
  kv("alpha_lr", s.alpha_lr);
  kv("alpha_beta1", s.alpha_beta1);
  kv("alpha_beta2", s.alpha_beta2);
  kv("beta1", s.beta1);
  kv("beta2", s.beta2);
  kv("critic_tau", s.critic_tau);
  kv("encoder_tau", s.encoder_tau);
  kv("actor_update_every_updates", s.actor_update_every_updates);
  kv("critic_target_update_every_updates", s.critic_target_update_every_updates);
  kv("encoder_target_update_every_updates", s.encoder_target_update_every_updates);
  kv("initial_random_env_steps", s.initial_random_env_steps);
  kv("updates_per_step", s.updates_per_step);
  kv("grad_clip_norm", s.grad_clip_norm);
  kv("target_entropy", s.target_entropy);
  kv("encoder_micro_batch", s.encoder_micro_batch);
  end();
  section("replay");
  kv("capacity", c.replay.capacity);
  kv("store_body_positions", c.replay.store_body_positions);
  end();
  section("aux");
  kv("sequence_length", c.aux.sequence_length);
  kv("lr", c.aux.lr);
  end();
  section("train");
  kv("total_env_steps", c.train.total_env_steps);
  kv("eval_every_env_steps", c.train.eval_every_env_steps);
  kv("eval_episodes", c.train.eval_episodes);
  kv("checkpoint_every_env_steps", c.train.checkpoint_every_env_steps);
  kv("checkpoint_replay", c.train.checkpoint_replay);
  kv("log_every_episodes", c.train.log_every_episodes);
  kv("eval_with_planner", c.train.eval_with_planner);
  end();
  section("system");
  kv("device", c.system.device);
  kv("learner_threads", c.system.learner_threads);
  kv("acting_threads", c.system.acting_threads);
  kv("seed", c.system.seed);
  end();
  out << YAML::Key << "prospec" << YAML::Value;
  emit_prospec_config(c.prospec, out);
  out << YAML::EndMap;
  return out.c_str();
}

}  // namespace prospec::core
