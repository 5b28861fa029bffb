// The agent's terminal progress lines, without ROS (the node prints them, tests read them):
// one line per interval with the rate over that interval and the ETA, a plain statement instead
// when the interval had no step, and once, when the pace is first known, what the whole run will
// take at that pace on this device, with how to go faster for pixels on a CPU. There is one ETA:
// both lines take it from the recent learning pace (RecentPace).
#pragma once

#include <cstdint>
#include <deque>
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
  // What the run is doing meanwhile, when known ("evaluating, episode 2 of 10"): said on a line
  // whose interval had no env step, in place of the guess.
  std::string activity;
};

// "1h05m", "12 min", "45 s".
std::string format_duration(double seconds);

// The learning pace the ETA is made from: env steps per second over the last samples during
// which the learner was updating (the random-action phase, far faster, is left out).
struct RecentPace {
  double env_steps_per_second = 0;
  double over_seconds = 0;  // the span it was measured over
};

// The time the remaining env steps take at `pace`, e.g. "6h55m" ("?" without a pace).
std::string eta_text(const ProgressContext& context, uint64_t env_steps,
                     const std::optional<RecentPace>& pace);

// One progress line for the interval from `previous` to `now`: that interval's rate and the one
// ETA, made from `pace` (or a note that it waits for learning to have run a while).
std::string format_progress(const ProgressSample& previous, const ProgressSample& now,
                            const ProgressContext& context,
                            const std::optional<RecentPace>& pace = std::nullopt);

class ProgressReporter {
 public:
  ProgressReporter(ProgressContext context, const ProgressSample& start)
      : context_(std::move(context)), previous_(start) {}
  // The progress line for this sample (the interval since the previous one), with the ETA at
  // the recent pace; also records the sample for that pace.
  std::string line(const ProgressSample& now);
  // Once, after the line that first had a pace: what the remaining run takes at that pace (the
  // same figure as that line's ETA), plus advice for pixels on a CPU.
  std::optional<std::string> estimate();
  ProgressContext& context() { return context_; }
  // Samples the pace spans at most (a line per episode: the last 30 episodes; per 10 s of the
  // node's timer: 5 minutes).
  static constexpr size_t kPaceSamples = 31;

 private:
  std::optional<RecentPace> pace() const;
  ProgressContext context_;
  ProgressSample previous_;
  std::deque<ProgressSample> learning_;  // recent samples taken while the learner updated
  std::optional<std::string> pending_estimate_;
  bool estimated_ = false;
};

}  // namespace prospec::agent
