#include "prospec/agent/progress_report.h"

#include <cmath>
#include <cstdio>

namespace prospec::agent {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buf[64];
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s < 120) {
    std::snprintf(buf, sizeof buf, "%lld s", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%lld min", s / 60);
  } else if (s < 48 * 3600) {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, s / 60 % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f days", seconds / 86400);
  }
  return buf;
}

std::string format_progress(const ProgressSample& previous, const ProgressSample& now,
                            const ProgressContext& c) {
  const double seconds = now.wall_seconds - previous.wall_seconds;
  const uint64_t steps =
      now.env_steps >= previous.env_steps ? now.env_steps - previous.env_steps : 0;
  char head[256];
  std::snprintf(head, sizeof head,
                "env steps %llu/%llu | episodes %zu, last return %.1f | last eval %.1f | %llu "
                "updates | ",
                static_cast<unsigned long long>(now.env_steps),
                static_cast<unsigned long long>(c.total_env_steps), c.episodes, c.last_return,
                c.last_eval, static_cast<unsigned long long>(now.updates));
  char tail[256];
  if (now.env_steps < previous.env_steps) {
    // A loaded checkpoint set the counters back: this interval's steps cannot be counted.
    std::snprintf(tail, sizeof tail, "counters set back from %llu env steps (a checkpoint loaded)",
                  static_cast<unsigned long long>(previous.env_steps));
  } else if (steps == 0 || !(seconds > 0)) {
    std::snprintf(tail, sizeof tail,
                  "no env step in the last %.0f s (waiting for the simulator's observations, or a "
                  "checkpoint / evaluation under way)",
                  seconds);
  } else {
    const double rate = steps / seconds;
    const double left = now.env_steps < c.total_env_steps
                            ? static_cast<double>(c.total_env_steps - now.env_steps)
                            : 0.0;
    std::snprintf(tail, sizeof tail, "%.1f env steps/s | ETA %s", rate,
                  format_duration(left / rate).c_str());
  }
  return std::string(head) + tail;
}

std::string ProgressReporter::line(const ProgressSample& now) {
  std::string out = format_progress(previous_, now, context_);
  if (now.env_steps < previous_.env_steps) {  // a checkpoint loaded: measure the pace anew
    learning_start_.reset();
    previous_ = now;
    return out;
  }
  if (!estimated_) {
    // An interval that learned from its start to its end measures the learning pace.
    if (!learning_start_ && previous_.updates > 0) learning_start_ = previous_;
    if (learning_start_ && now.updates > learning_start_->updates &&
        now.env_steps > learning_start_->env_steps) {
      const double seconds = now.wall_seconds - learning_start_->wall_seconds;
      const double rate = (now.env_steps - learning_start_->env_steps) / seconds;
      const double left = now.env_steps < context_.total_env_steps
                              ? static_cast<double>(context_.total_env_steps - now.env_steps)
                              : 0.0;
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "at the pace of the first learning (%.1f env steps/s, %s on %s) the remaining "
                    "%.0f env steps of this run take about %s",
                    rate, context_.pixels ? "pixels" : "state", context_.device.c_str(), left,
                    format_duration(left / rate).c_str());
      std::string estimate = buf;
      if (context_.pixels && context_.device == "cpu") {
        estimate +=
            "; learning from pixels on a CPU is slow: obs:=state learns from the proprioceptive "
            "state many times faster, device:=cuda (a GPU) keeps pixels fast";
      }
      pending_estimate_ = estimate;
      estimated_ = true;
    }
  }
  previous_ = now;
  return out;
}

std::optional<std::string> ProgressReporter::estimate() {
  auto out = pending_estimate_;
  pending_estimate_.reset();
  return out;
}

}  // namespace prospec::agent
