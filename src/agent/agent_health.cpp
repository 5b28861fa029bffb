#include "prospec/agent/agent_health.h"

#include <cmath>
#include <cstdio>

namespace prospec::agent {
namespace {

std::string number(double v, const char* format = "%.2f") {
  if (!std::isfinite(v)) return "nan";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

}  // namespace

Health assess_agent_health(const AgentHealthInputs& in, const HealthThresholds& limits) {
  Health h;
  const auto& s = in.stats;
  const bool learning = static_cast<double>(s.env_steps) >= in.random_env_steps && !in.done &&
                        !in.paused && !in.evaluating;
  h.values = {{"env steps", std::to_string(s.env_steps)},
              {"updates", std::to_string(s.updates)},
              {"updates per second", number(s.updates_per_second)},
              {"agent steps per second", number(s.agent_steps_per_second)},
              {"episodes", std::to_string(s.episode)},
              {"last episode return", number(s.episode_return, "%.1f")},
              {"last evaluation return", number(s.eval_return, "%.1f")},
              {"planner latency (ms)", number(s.planner_latency_ms)},
              {"seconds since last observation",
               in.since_observation ? number(*in.since_observation, "%.1f") : "none yet"},
              {"learning paused", in.paused ? "yes" : "no"},
              {"learner error", in.learner_error.value_or("none")}};
  if (in.learner_error) {
    h.level = HealthLevel::kError;
    h.message = "learner failed, training stopped: " + *in.learner_error;
  } else if (!in.since_observation) {
    h.level = HealthLevel::kWarn;
    h.message = "no observation yet";
  } else if (*in.since_observation >= limits.error_silence) {
    h.level = HealthLevel::kError;
    h.message = "no observation for " + number(*in.since_observation, "%.0f") + " s";
  } else if (*in.since_observation >= limits.warn_silence) {
    h.level = HealthLevel::kWarn;
    h.message = "no observation for " + number(*in.since_observation, "%.0f") + " s";
  } else if (learning && !(s.updates_per_second > 0)) {
    h.level = HealthLevel::kWarn;
    h.message = "learning but no update in the last interval (learner stalled?)";
  } else {
    h.message = learning    ? "learning: " + number(s.updates_per_second, "%.1f") + " updates/s"
                : in.paused ? "learning paused (pause_learning): acting goes on"
                : in.evaluating
                    ? "evaluating (no learning meanwhile)"
                    : (in.done ? "done: training finished"
                               : "random phase (" + std::to_string(s.env_steps) + " of " +
                                     number(in.random_env_steps, "%.0f") + " env steps)");
  }
  return h;
}

}  // namespace prospec::agent
