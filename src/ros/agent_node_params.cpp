#include "prospec/ros/agent_node_params.h"

#include <algorithm>

namespace prospec::ros_bridge {

const std::vector<NodeParam>& agent_node_params() {
  static const std::vector<NodeParam> params = {
      // The learning config and what launch files put over it.
      {"config", "the learning config file (config/<task>.yaml)"},
      {"profile", "a partial config over it: a file, auto (CPU pixel profile) or paper"},
      {"profiles_dir", "where profile auto finds cpu_pixels.yaml"},
      {"overrides", "key=value config overrides, a YAML list, applied last"},
      {"task", "launch convenience: env.task (empty: the config's)"},
      {"obs", "launch convenience: env.observation"},
      {"device", "launch convenience: system.device"},
      {"seed", "launch convenience: system.seed (empty: the config's)"},
      {"k", "launch convenience: prospec.planner_candidates (empty: the config's)"},
      {"t", "launch convenience: prospec.planner_horizon (empty: the config's)"},
      {"eval_every_env_steps", "launch convenience: train.eval_every_env_steps"},
      {"eval_episodes", "launch convenience: train.eval_episodes"},
      {"autosave_every_env_steps", "convenience: train.checkpoint_every_env_steps (0: at the end)"},
      {"autosave_replay", "convenience: train.checkpoint_replay"},
      {"resume", "checkpoint directory, latest (run_dir/autosave) or empty"},
      // The runtime.
      {"mode", "reproducible or async learner"},
      {"sync_every_updates", "the acting copy takes the learner's weights every n updates"},
      {"overlap_updates", "reproducible: the updates due run while the simulator steps"},
      {"async_max_update_ratio", "async: cap on updates per agent step (0: none)"},
      {"run_dir", "statistics, checkpoints, autosaves"},
      {"save_on_shutdown", "one more autosave when the node stops"},
      {"max_planner_candidates", "set_planner_params / reconfigure ceiling for k"},
      {"max_planner_horizon", "set_planner_params / reconfigure ceiling for t"},
      {"probe", "the probe head behind rviz's imagined tracks"},
      {"probe_hidden", "its hidden width"},
      {"probe_lr", "its learning rate"},
      {"probe_batch", "its batch"},
      {"probe_every_updates", "it trains every n learner updates"},
      {"probe_body", "the body whose track it draws (empty: the task's first)"},
      // The node.
      {"describe_service", "the simulator's (or assembler's) describe service"},
      {"describe_timeout", "s to wait for it"},
      {"stats_period", "s between training_stats messages and CSV rows"},
      {"progress_period", "s without a progress line before one comes anyway"},
      {"markers_every", "imagined trajectories every n planner actions"},
      {"world_frame", "frame of the rviz markers"},
      {"marker_width", "line width of the candidates"},
      {"chosen_marker_width", "line width of the chosen candidate"},
      {"exit_when_done", "at train.total_env_steps: the final evaluation, then stop"},
      {"resend_after", "s without a new observation before the last answer goes again"},
      {"allowed_observation_publishers", "nodes besides the simulator that may publish"},
      {"sims", "simulators sim0/mujoco_sim ..; 1: the node's own topics"},
      {"simulators", "simulator node names instead of sims"},
      {"stream_timeout", "s a reproducible round waits for a silent simulator"},
      {"health_warn_silence", "s without an observation before /diagnostics warns"},
      {"health_error_silence", "s without an observation before /diagnostics errs"},
      // Written by the node or the libraries it uses, not settings.
      {"busy_until", "written by the node: until when it handles an observation", false},
      {"planner_k", "dynamic_reconfigure's copy of k (cfg/Agent.cfg)", false},
      {"planner_t", "dynamic_reconfigure's copy of t", false},
      {"learning_paused", "dynamic_reconfigure's copy of the learning pause", false},
      {"planner_acting", "dynamic_reconfigure's: training steps plan (or the policy alone)", false},
      {"diagnostic_period", "diagnostic_updater's own: s between /diagnostics messages", false},
      {"camera", "image_transport's settings of ~camera (e.g. camera/compressed/...)", false},
  };
  return params;
}

std::vector<std::string> unknown_agent_params(const std::vector<std::string>& names) {
  std::vector<std::string> unknown;
  const auto& params = agent_node_params();
  for (const auto& name : names) {
    const std::string first = name.substr(0, name.find('/'));
    const bool known = std::any_of(params.begin(), params.end(),
                                   [&](const NodeParam& p) { return first == p.name; });
    if (!known) unknown.push_back(name);
  }
  return unknown;
}

}  // namespace prospec::ros_bridge
