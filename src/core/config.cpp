#include "prospec/core/config.h"

#include <sched.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <thread>

#include <fstream>
#include <set>
#include <sstream>

#include "prospec/core/config_field.h"
#include "prospec/core/renamed_keys.h"

namespace prospec::core {
namespace {

std::set<std::string> section_names() {
  std::set<std::string> names;
  for (const auto& field : config_fields()) names.insert(field.section);
  return names;
}

const std::set<std::string>& known_sections() {
  static const std::set<std::string> names = section_names();
  return names;
}

// `node` read as the type of `prototype` (the field's current value).
ConfigValue read_value(const YAML::Node& node, const ConfigValue& prototype,
                       const std::string& dotted_key) {
  return std::visit(
      [&](const auto& like) -> ConfigValue {
        using T = std::decay_t<decltype(like)>;
        const char* expected = std::is_same_v<T, bool>          ? "a boolean"
                               : std::is_same_v<T, std::string> ? "a string"
                               : std::is_same_v<T, double>      ? "a number"
                               : std::is_same_v<T, uint64_t>    ? "a non-negative integer"
                                                                : "an integer";
        const std::string got = node.IsScalar() ? ", got '" + node.Scalar() + "'" : "";
        if (!node.IsScalar()) {
          throw ConfigError("config: '" + dotted_key + "' must be " + expected);
        }
        try {
          return node.as<T>();
        } catch (const YAML::Exception&) {
          throw ConfigError("config: '" + dotted_key + "' must be " + expected + got);
        }
      },
      prototype);
}

void read_section(const std::string& name, const YAML::Node& section, Config& config) {
  if (!section || section.IsNull()) return;
  if (!section.IsMap()) throw ConfigError("config: '" + name + "' must be a map");
  for (const auto& item : section) {
    const auto key = item.first.as<std::string>();
    const ConfigField* field = find_config_field(name, key);
    if (!field) {
      throw ConfigError("config: unknown key '" + name + "." + key + "'" +
                        renamed_key_hint(name + "." + key));
    }
    field->set(config, read_value(item.second, field->get(config), field->dotted_key()));
  }
}

void require(bool ok, const std::string& key, const std::string& why) {
  if (!ok) throw ConfigError("config: '" + key + "' " + why);
}

// Every field of `section` (all sections when empty) within its range.
void check_ranges(const Config& c, const std::string& section) {
  for (const auto& field : config_fields()) {
    if (!section.empty() && field.section != section) continue;
    const auto problem = field.range.problem(field.get(c));
    if (problem) throw ConfigError("config: '" + field.dotted_key() + "' " + *problem);
  }
}

// What the ranges of single keys cannot say.
void check_prospec_combinations(const ProSpecConfig& c) {
  require(!c.cycle_loss || c.dynamics == "flow", "prospec.cycle_loss",
          "needs an invertible model (dynamics: flow); ProSpec-MLP runs with cycle_loss: false");
  require(!c.planner_enabled || c.prediction_loss, "prospec.planner_enabled",
          "needs prediction_loss: the planner imagines with a dynamics model that only "
          "prediction_loss trains (enable it or disable the planner)");
  require(!(c.cycle_loss && c.cycle_distance == "projected" && !c.prediction_loss),
          "prospec.cycle_distance",
          "'projected' needs prediction_loss: it compares through the prediction loss's heads g, "
          "q and g_m (enable it or use 'latent_mse')");
  require(c.latent_consistency_steps <= c.prediction_steps, "prospec.latent_consistency_steps",
          "must be <= prediction_steps (" + std::to_string(c.prediction_steps) +
              "): the term covers steps the prediction loss imagines");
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
    const auto name = item.first.as<std::string>();
    if (!known_sections().count(name)) throw ConfigError("config: unknown section '" + name + "'");
    read_section(name, item.second, config);
  }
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
    if (!known_sections().count(section)) {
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
      if (!known_sections().count(name))
        throw ConfigError("config: unknown section '" + name + "'");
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
  check_ranges(c, "");
  require(c.env.render_size >= c.env.image_size, "env.render_size", "must be >= env.image_size");
  require(c.augmentation.mode != "shift" || c.env.render_size == c.env.image_size,
          "augmentation.mode", "'shift' needs env.render_size == env.image_size");
  require(c.network.log_std_min < c.network.log_std_max, "network.log_std_min",
          "must be < network.log_std_max");
  check_prospec_combinations(c.prospec);
}

void validate(const ProSpecConfig& prospec) {
  Config c;
  c.prospec = prospec;
  check_ranges(c, "prospec");
  check_prospec_combinations(prospec);
}

std::string to_yaml(const Config& c) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  std::string section;
  for (const auto& field : config_fields()) {
    if (field.section != section) {
      if (!section.empty()) out << YAML::EndMap;
      section = field.section;
      out << YAML::Key << section << YAML::Value << YAML::BeginMap;
    }
    out << YAML::Key << field.key << YAML::Value;
    std::visit([&out](const auto& value) { out << value; }, field.get(c));
  }
  out << YAML::EndMap << YAML::EndMap;
  return out.c_str();
}

int SystemConfig::learner_threads_for(bool acting_alongside) const {
  if (learner_threads > 0) return learner_threads;
  cpu_set_t set;
  CPU_ZERO(&set);
  int cores = sched_getaffinity(0, sizeof set, &set) == 0
                  ? CPU_COUNT(&set)
                  : static_cast<int>(std::thread::hardware_concurrency());
  // OMP_NUM_THREADS, where set, caps it: the usual way to say "this many threads" to a
  // libtorch program (the grids and the tests set 1).
  if (const char* omp = std::getenv("OMP_NUM_THREADS")) {
    const int wanted = std::atoi(omp);
    if (wanted > 0) cores = std::min(cores, wanted);
  }
  cores = std::max(cores, 1);
  return acting_alongside ? std::max(1, cores - 1) : cores;
}

}  // namespace prospec::core
