#include "prospec/ros/sim_health.h"

#include <cstdio>

namespace prospec::ros_bridge {
namespace {

std::string fixed(double v, const char* format = "%.2f") {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

}  // namespace

SimHealth assess_sim_health(const SimInterval& in) {
  SimHealth h;
  const double rate = in.wall_seconds > 0 ? in.sim_seconds / in.wall_seconds : 0;
  const double steps = in.wall_seconds > 0 ? static_cast<double>(in.steps) / in.wall_seconds : 0;
  h.values = {{"mode", in.lock_step ? "lock-step" : "free-running"},
              {"real-time factor", fixed(rate)},
              {"agent steps per second", fixed(steps, "%.1f")},
              {"instabilities", std::to_string(in.total_instabilities)},
              {"republished observations", std::to_string(in.total_republished)}};
  if (!in.lock_step) {
    h.values.emplace_back("real-time factor asked for", fixed(in.real_time_factor));
    if (in.wall_seconds > 0 && rate < 0.9 * in.real_time_factor) {
      h.warn = true;
      h.message = "running at " + fixed(rate) + "x real time, " + fixed(in.real_time_factor) +
                  "x asked for (~real_time_factor)";
    }
  }
  if (!h.warn && in.instabilities > 0) {
    h.warn = true;
    h.message = std::to_string(in.instabilities) + " episode(s) ended by a MuJoCo instability";
  }
  if (!h.warn && in.republished > 0) {
    h.warn = true;
    h.message = std::to_string(in.republished) +
                " observation(s) published again: the agent did not answer in time";
  }
  if (!h.warn)
    h.message = (in.lock_step ? "lock-step, " : "free-running, ") + fixed(rate) + "x real time";
  return h;
}

}  // namespace prospec::ros_bridge
