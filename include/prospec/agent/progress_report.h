// The agent's terminal progress lines, without ROS (the node prints them, tests read them):
// one line per interval with the rate over that interval and an ETA, a plain statement instead
// when the interval had no step, and once, after the first interval that was all learning, what
// the whole run will take at that pace on this device, with how to go faster for pixels on a
// CPU.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace prospec::agent {

struct ProgressSample {
  double wall_seconds = 0;  // since any fixed origin (monotonic)
  uint64_t env_steps = 0, updates = 0;
};

struct ProgressContext {
  uint64_t total_env_steps = 0;
  size_t episodes = 0;
  double last_return = 0, last_eval = 0;  // NaN: none yet
  bool pixels = false;
  std::string device = "cpu";  // config system.device
};

// "1h05m", "12 min", "45 s".
std::string format_duration(double seconds);

// One progress line for the interval from `previous` to `now`.
std::string format_progress(const ProgressSample& previous, const ProgressSample& now,
                            const ProgressContext& context);

class ProgressReporter {
 public:
  ProgressReporter(ProgressContext context, const ProgressSample& start)
      : context_(std::move(context)), previous_(start) {}
  // The progress line for this sample (the interval since the previous one); also records the
  // sample for the estimate.
  std::string line(const ProgressSample& now);
  // Once: when an interval that was all learning (updates at its start and end) has passed,
  // what the remaining run will take at that pace, plus advice for pixels on a CPU.
  std::optional<std::string> estimate();
  ProgressContext& context() { return context_; }

 private:
  ProgressContext context_;
  ProgressSample previous_;
  std::optional<ProgressSample> learning_start_;
  std::optional<std::string> pending_estimate_;
  bool estimated_ = false;
};

}  // namespace prospec::agent
