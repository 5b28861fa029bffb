// ProSpecConfig <-> YAML (yaml-cpp) and its validation. No torch in this TU.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>

#include "prospec/core/config.h"
#include "prospec/core/prospec_config.h"
#include "prospec/core/renamed_keys.h"

namespace prospec::core {
namespace {

const char* const kPrefix = "prospec.";

[[noreturn]] void fail(const std::string& key, const std::string& why) {
  throw ConfigError(kPrefix + key + ": " + why);
}

template <typename T>
T read_scalar(const YAML::Node& value, const std::string& key, const char* type_name) {
  if (!value.IsScalar()) fail(key, std::string("expected ") + type_name);
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, std::string("expected ") + type_name + ", got '" + value.Scalar() + "'");
  }
}

// One reader per key: parse_prospec_config looks keys up here, so an unknown key is an error.
using Reader = std::function<void(const YAML::Node&, ProSpecConfig&)>;

std::map<std::string, Reader> make_readers() {
  std::map<std::string, Reader> readers;
  auto add_bool = [&](const std::string& key, bool ProSpecConfig::*field) {
    readers[key] = [key, field](const YAML::Node& v, ProSpecConfig& c) {
      c.*field = read_scalar<bool>(v, key, "a boolean");
    };
  };
  auto add_int = [&](const std::string& key, int ProSpecConfig::*field) {
    readers[key] = [key, field](const YAML::Node& v, ProSpecConfig& c) {
      c.*field = read_scalar<int>(v, key, "an integer");
    };
  };
  auto add_int64 = [&](const std::string& key, int64_t ProSpecConfig::*field) {
    readers[key] = [key, field](const YAML::Node& v, ProSpecConfig& c) {
      c.*field = read_scalar<int64_t>(v, key, "an integer");
    };
  };
  auto add_double = [&](const std::string& key, double ProSpecConfig::*field) {
    readers[key] = [key, field](const YAML::Node& v, ProSpecConfig& c) {
      c.*field = read_scalar<double>(v, key, "a number");
    };
  };
  auto add_string = [&](const std::string& key, std::string ProSpecConfig::*field) {
    readers[key] = [key, field](const YAML::Node& v, ProSpecConfig& c) {
      c.*field = read_scalar<std::string>(v, key, "a string");
    };
  };
  add_bool("planner_enabled", &ProSpecConfig::planner_enabled);
  add_int("planner_candidates", &ProSpecConfig::planner_candidates);
  add_int("planner_horizon", &ProSpecConfig::planner_horizon);
  add_string("planner_rollout_policy", &ProSpecConfig::planner_rollout_policy);
  add_string("dynamics", &ProSpecConfig::dynamics);
  add_int("dynamics_hidden", &ProSpecConfig::dynamics_hidden);
  add_double("flow_scale_bound", &ProSpecConfig::flow_scale_bound);
  add_bool("prediction_loss", &ProSpecConfig::prediction_loss);
  add_int("prediction_steps", &ProSpecConfig::prediction_steps);
  add_double("lambda_pred", &ProSpecConfig::lambda_pred);
  add_int("projection_hidden", &ProSpecConfig::projection_hidden);
  add_int("projection_dim", &ProSpecConfig::projection_dim);
  add_double("projection_target_tau", &ProSpecConfig::projection_target_tau);
  add_int("prediction_batch", &ProSpecConfig::prediction_batch);
  add_bool("cycle_loss", &ProSpecConfig::cycle_loss);
  add_double("lambda_c", &ProSpecConfig::lambda_c);
  add_int("cycle_batch", &ProSpecConfig::cycle_batch);
  add_int("virtual_trajectories", &ProSpecConfig::virtual_trajectories);
  add_int("cycle_horizon", &ProSpecConfig::cycle_horizon);
  add_int64("cycle_rampup_end_env_steps", &ProSpecConfig::cycle_rampup_end_env_steps);
  add_string("cycle_distance", &ProSpecConfig::cycle_distance);
  add_double("cycle_action_weight", &ProSpecConfig::cycle_action_weight);
  return readers;
}

void check_range(const std::string& key, double value, double low, double high) {
  if (!(value >= low && value <= high)) {
    fail(key, "must be in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " +
                  std::to_string(value));
  }
}

}  // namespace

void validate(const ProSpecConfig& c) {
  check_range("planner_candidates", c.planner_candidates, 1, kMaxPlannerCandidates);
  check_range("planner_horizon", c.planner_horizon, 0, kMaxPlannerHorizon);
  if (c.planner_rollout_policy != "sample" && c.planner_rollout_policy != "mean") {
    fail("planner_rollout_policy",
         "must be 'sample' or 'mean', got '" + c.planner_rollout_policy + "'");
  }
  if (c.dynamics != "flow" && c.dynamics != "mlp") {
    fail("dynamics", "must be 'flow' or 'mlp', got '" + c.dynamics + "'");
  }
  check_range("dynamics_hidden", c.dynamics_hidden, 1, 65536);
  check_range("flow_scale_bound", c.flow_scale_bound, 1e-3, 20);
  check_range("prediction_steps", c.prediction_steps, 1, 64);
  check_range("lambda_pred", c.lambda_pred, 0, 1e6);
  check_range("projection_hidden", c.projection_hidden, 1, 65536);
  check_range("projection_dim", c.projection_dim, 1, 65536);
  check_range("projection_target_tau", c.projection_target_tau, 0, 1);
  check_range("lambda_c", c.lambda_c, 0, 1e6);
  check_range("cycle_batch", c.cycle_batch, 1, 1 << 20);
  check_range("virtual_trajectories", c.virtual_trajectories, 1, 4096);
  check_range("cycle_horizon", c.cycle_horizon, 1, 64);
  check_range("prediction_batch", c.prediction_batch, 0, 1 << 20);
  check_range("cycle_rampup_end_env_steps", static_cast<double>(c.cycle_rampup_end_env_steps), 0,
              1e12);
  if (c.cycle_distance != "latent_mse" && c.cycle_distance != "projected") {
    fail("cycle_distance", "must be 'latent_mse' or 'projected', got '" + c.cycle_distance + "'");
  }
  check_range("cycle_action_weight", c.cycle_action_weight, 0, 1e6);
  if (c.cycle_loss && c.dynamics != "flow") {
    fail("cycle_loss",
         "needs an invertible model (dynamics: flow); ProSpec-MLP runs with "
         "cycle_loss: false");
  }
  if (c.planner_enabled && !c.prediction_loss) {
    fail("planner_enabled",
         "the planner imagines with a dynamics model that only "
         "prediction_loss trains: enable prediction_loss or disable the planner");
  }
  if (c.cycle_loss && c.cycle_distance == "projected" && !c.prediction_loss) {
    fail("cycle_distance",
         "'projected' compares through the prediction loss's heads g, q and g_m: enable "
         "prediction_loss or use 'latent_mse'");
  }
}

ProSpecConfig parse_prospec_config(const YAML::Node& node) {
  ProSpecConfig config;
  if (!node || node.IsNull()) return config;
  if (!node.IsMap()) throw ConfigError("prospec: expected a map of ProSpec settings");
  static const std::map<std::string, Reader> readers = make_readers();
  for (const auto& entry : node) {
    const auto key = entry.first.as<std::string>();
    const auto reader = readers.find(key);
    if (reader == readers.end()) {
      fail(key, "unknown key" + renamed_key_hint(kPrefix + key));
    }
    reader->second(entry.second, config);
  }
  validate(config);
  return config;
}

void emit_prospec_config(const ProSpecConfig& c, YAML::Emitter& out) {
  out << YAML::BeginMap;
  out << YAML::Key << "planner_enabled" << YAML::Value << c.planner_enabled;
  out << YAML::Key << "planner_candidates" << YAML::Value << c.planner_candidates;
  out << YAML::Key << "planner_horizon" << YAML::Value << c.planner_horizon;
  out << YAML::Key << "planner_rollout_policy" << YAML::Value << c.planner_rollout_policy;
  out << YAML::Key << "dynamics" << YAML::Value << c.dynamics;
  out << YAML::Key << "dynamics_hidden" << YAML::Value << c.dynamics_hidden;
  out << YAML::Key << "flow_scale_bound" << YAML::Value << c.flow_scale_bound;
  out << YAML::Key << "prediction_loss" << YAML::Value << c.prediction_loss;
  out << YAML::Key << "prediction_steps" << YAML::Value << c.prediction_steps;
  out << YAML::Key << "lambda_pred" << YAML::Value << c.lambda_pred;
  out << YAML::Key << "projection_hidden" << YAML::Value << c.projection_hidden;
  out << YAML::Key << "projection_dim" << YAML::Value << c.projection_dim;
  out << YAML::Key << "projection_target_tau" << YAML::Value << c.projection_target_tau;
  out << YAML::Key << "prediction_batch" << YAML::Value << c.prediction_batch;
  out << YAML::Key << "cycle_loss" << YAML::Value << c.cycle_loss;
  out << YAML::Key << "lambda_c" << YAML::Value << c.lambda_c;
  out << YAML::Key << "cycle_batch" << YAML::Value << c.cycle_batch;
  out << YAML::Key << "virtual_trajectories" << YAML::Value << c.virtual_trajectories;
  out << YAML::Key << "cycle_horizon" << YAML::Value << c.cycle_horizon;
  out << YAML::Key << "cycle_rampup_end_env_steps" << YAML::Value << c.cycle_rampup_end_env_steps;
  out << YAML::Key << "cycle_distance" << YAML::Value << c.cycle_distance;
  out << YAML::Key << "cycle_action_weight" << YAML::Value << c.cycle_action_weight;
  out << YAML::EndMap;
}

}  // namespace prospec::core
