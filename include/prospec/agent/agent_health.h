// The agent's health for /diagnostics (rqt_robot_monitor): one level, one line, and the figures
// behind them, from what the node knows (the latest statistics report, when the last observation
// came, the learner's error). ROS-free and torch-free, so the levels are unit-tested.
//   ERROR  the learner failed (training stopped); no observation for error_silence s
//   WARN   no observation for warn_silence s; past the random phase (sac.initial_random_env_steps)
//          and no update in the last report interval (unless learning is paused or an evaluation
//          is under way); no observation yet
//   OK     otherwise
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "prospec/agent/training_stats.h"

namespace prospec::agent {

enum class HealthLevel { kOk, kWarn, kError };

struct HealthThresholds {
  double warn_silence = 5.0;    // s (wall) without an observation
  double error_silence = 30.0;  // s (wall)
};

struct AgentHealthInputs {
  TrainingStatsRecord stats;                 // the latest report
  std::optional<double> since_observation;   // s (wall) since the last one; nullopt: none yet
  std::optional<std::string> learner_error;  // AgentRuntime::learner_error()
  double random_env_steps = 0;               // sac.initial_random_env_steps
  bool done = false;                         // train.total_env_steps reached: no more updates
  bool paused = false;                       // the user paused learning (pause_learning)
  bool evaluating = false;  // an evaluation episode is under way: no learning meanwhile
};

struct Health {
  HealthLevel level = HealthLevel::kOk;
  std::string message;                                      // one line
  std::vector<std::pair<std::string, std::string>> values;  // name, value
};

Health assess_agent_health(const AgentHealthInputs& in, const HealthThresholds& limits);

}  // namespace prospec::agent
