// read_agent_node_options: prospec_agent's settings from its private parameters (their list:
// agent_node_params.h; their values and defaults: config/agent.yaml): the learning config (file,
// profile, launch-file conveniences, ~overrides), the runtime's options and the node's own.
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "prospec/core/precision_support.h"
#include "prospec/ros/agent_node.h"
#include "prospec/ros/agent_node_params.h"
#include "prospec/ros/checked_param.h"
#include "prospec/ros/name_list_param.h"

namespace prospec::ros_bridge {
namespace {

// Launch-file conveniences: each sets one config key, applied after the config file and before
// ~overrides; absent or empty (a launch argument left at its default ""): the config's value.
// The config's validation judges the value, as it judges ~overrides.
const std::pair<const char*, const char*> kConveniences[] = {
    {"task", "env.task"},
    {"obs", "env.observation"},
    {"device", "system.device"},
    {"seed", "system.seed"},
    {"k", "prospec.planner_candidates"},
    {"t", "prospec.planner_horizon"},
    {"eval_every_env_steps", "train.eval_every_env_steps"},
    {"eval_episodes", "train.eval_episodes"},
    {"autosave_every_env_steps", "train.checkpoint_every_env_steps"},
    {"autosave_replay", "train.checkpoint_replay"},
};

// A parameter's value as override text ("" when absent or empty).
std::string param_text(const ros::NodeHandle& nh, const char* param) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(param, v)) return "";
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(v);
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeDouble: {
      std::ostringstream text;
      text << std::setprecision(17) << static_cast<double>(v);
      return text.str();
    }
    default:
      throw std::invalid_argument("parameter ~" + std::string(param) +
                                  " must be a number, a boolean or text");
  }
}

std::vector<std::string> convenience_overrides(const ros::NodeHandle& nh) {
  std::vector<std::string> out;
  for (const auto& [param, key] : kConveniences) {
    const auto value = param_text(nh, param);
    if (!value.empty()) out.push_back(std::string(key) + "=" + value);
  }
  return out;
}

agent::RuntimeOptions read_runtime_options(const ros::NodeHandle& nh) {
  agent::RuntimeOptions o;
  std::string mode = "reproducible";
  nh.param<std::string>("mode", mode, mode);
  o.mode = agent::parse_learner_mode(mode);
  o.sync_every_updates = checked_param(nh, "sync_every_updates", o.sync_every_updates, 1);
  nh.param("overlap_updates", o.overlap_updates, o.overlap_updates);
  o.async_max_update_ratio =
      checked_param(nh, "async_max_update_ratio", o.async_max_update_ratio, 0.0);
  nh.param<std::string>("run_dir", o.run_dir, o.run_dir);
  if (o.run_dir.empty()) throw std::invalid_argument("parameter ~run_dir must not be empty");
  nh.param("save_on_shutdown", o.save_on_shutdown, o.save_on_shutdown);
  o.max_planner_candidates =
      checked_param(nh, "max_planner_candidates", o.max_planner_candidates, 1);
  o.max_planner_horizon = checked_param(nh, "max_planner_horizon", o.max_planner_horizon, 1);
  nh.param("probe", o.probe, o.probe);
  o.probe_hidden = checked_param(nh, "probe_hidden", o.probe_hidden, 1);
  o.probe_lr = checked_param(nh, "probe_lr", o.probe_lr, 0.0);
  o.probe_batch = checked_param(nh, "probe_batch", o.probe_batch, 1);
  o.probe_every_updates = checked_param(nh, "probe_every_updates", o.probe_every_updates, 1);
  nh.param<std::string>("probe_body", o.probe_body, o.probe_body);
  return o;
}

}  // namespace

// A parameter in the node's namespace that it does not know (agent_node_params.h) would be
// ignored without a word: say so, one line each.
void warn_unknown_params(const ros::NodeHandle& nh) {
  std::vector<std::string> all;
  if (!ros::param::getParamNames(all)) return;
  const std::string prefix = nh.getNamespace() + "/";
  std::vector<std::string> mine;
  for (const auto& name : all)
    if (name.rfind(prefix, 0) == 0) mine.push_back(name.substr(prefix.size()));
  for (const auto& name : unknown_agent_params(mine)) {
    ROS_WARN(
        "prospec_agent: parameter ~%s is not one of this node's (misspelt? config/agent.yaml "
        "lists them): ignored",
        name.c_str());
  }
}

AgentNodeOptions read_agent_node_options(const ros::NodeHandle& nh) {
  warn_unknown_params(nh);
  AgentNodeOptions o;
  std::string config_path;
  nh.param<std::string>("config", config_path, "");
  o.config = config_path.empty() ? core::Config{} : core::load_config_file(config_path);
  // A profile (e.g. config/profiles/cpu_state.yaml) as prospec_train's --profile: a partial
  // config over the file, under the overrides. "auto" (train.launch's default): the CPU pixel
  // profile for pixels on a CPU, where Table 14 takes days (said in one line); nothing on a GPU
  // or from state. "paper": none, Table 14 as the config file has it.
  std::string profile;
  nh.param<std::string>("profile", profile, "");
  auto overrides = convenience_overrides(nh);
  std::vector<std::string> extra;
  if (nh.getParam("overrides", extra))
    overrides.insert(overrides.end(), extra.begin(), extra.end());
  if (profile == "auto") {
    core::Config as_run = o.config;  // the observations and device the overrides choose
    core::apply_overrides(as_run, overrides);
    profile = "";
    if (as_run.pixels() && as_run.system.device == "cpu") {
      std::string dir;
      nh.param<std::string>("profiles_dir", dir, "");
      profile = (std::filesystem::path(dir) / "cpu_pixels.yaml").string();
      ROS_INFO(
          "prospec_agent: pixels without a GPU (device cpu): the CPU pixel profile %s is in "
          "force (bf16 encoder, batch 128; docs/RESULTS.md); profile:=paper runs Table 14 "
          "as it is (8-10 s per update here), device:=cuda runs it on a GPU",
          profile.c_str());
    }
  } else if (profile == "paper") {
    profile = "";
  }
  if (!profile.empty()) core::apply_profile_file(o.config, profile);
  core::apply_overrides(o.config, overrides);  // validates
  const auto precision = core::encoder_precision_note(o.config.system);
  if (!precision.empty()) ROS_WARN("prospec_agent: %s", precision.c_str());
  o.runtime = read_runtime_options(nh);
  nh.param<std::string>("resume", o.resume, "");
  o.health.warn_silence = checked_param(nh, "health_warn_silence", o.health.warn_silence, 0.0);
  o.health.error_silence = checked_param(nh, "health_error_silence", o.health.error_silence, 0.0);
  nh.param<std::string>("describe_service", o.describe_service, o.describe_service);
  o.describe_timeout = checked_param(nh, "describe_timeout", o.describe_timeout, 0.0);
  o.stats_period = checked_param(nh, "stats_period", o.stats_period, 0.01);
  o.progress_period = checked_param(nh, "progress_period", o.progress_period, 0.1);
  o.markers_every = checked_param(nh, "markers_every", o.markers_every, 1);
  nh.param<std::string>("world_frame", o.markers.frame, o.markers.frame);
  o.markers.width = checked_param(nh, "marker_width", o.markers.width, 0.0);
  o.markers.chosen_width = checked_param(nh, "chosen_marker_width", o.markers.chosen_width, 0.0);
  nh.param("exit_when_done", o.exit_when_done, o.exit_when_done);
  o.resend_after = checked_param(nh, "resend_after", o.resend_after, 0.1);
  o.allowed_observation_publishers =
      read_name_list_param(nh, "allowed_observation_publishers", ros::NodeHandle())
          .value_or(std::vector<std::string>{});
  // ~simulators names them; else ~sims N > 1 means sim0/mujoco_sim .. sim<N-1>/mujoco_sim (the
  // namespaces train.launch gives them).
  o.simulators = read_name_list_param(nh, "simulators", ros::NodeHandle())
                     .value_or(std::vector<std::string>{});
  const int sims = checked_param(nh, "sims", 1, 1);
  if (o.simulators.empty() && sims > 1) {
    for (int i = 0; i < sims; ++i) {
      o.simulators.push_back(
          ros::NodeHandle().resolveName("sim" + std::to_string(i) + "/mujoco_sim"));
    }
  }
  o.stream_timeout = checked_param(nh, "stream_timeout", o.stream_timeout, 0.01);
  o.runtime.streams = std::max<int>(1, static_cast<int>(o.simulators.size()));
  return o;
}

}  // namespace prospec::ros_bridge
