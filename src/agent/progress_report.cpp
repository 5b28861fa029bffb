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

std::string eta_text(const ProgressContext& context, uint64_t env_steps,
                     const std::optional<RecentPace>& pace) {
  if (!pace || !(pace->env_steps_per_second > 0)) return "?";
  const double left = env_steps < context.total_env_steps
                          ? static_cast<double>(context.total_env_steps - env_steps)
                          : 0.0;
  return format_duration(left / pace->env_steps_per_second);
}

std::string format_progress(const ProgressSample& previous, const ProgressSample& now,
                            const ProgressContext& c, const std::optional<RecentPace>& pace) {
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
  } else if ((steps == 0 || !(seconds > 0)) && !c.activity.empty()) {
    std::snprintf(tail, sizeof tail, "no env step in the last %.0f s: %s", seconds,
                  c.activity.c_str());
  } else if (steps == 0 || !(seconds > 0)) {
    std::snprintf(tail, sizeof tail,
                  "no env step in the last %.0f s (waiting for the simulator's observations, or a "
                  "checkpoint / evaluation under way)",
                  seconds);
  } else if (!pace) {
    std::snprintf(tail, sizeof tail, "%.1f env steps/s | ETA once learning has run a while",
                  steps / seconds);
  } else {
    std::snprintf(tail, sizeof tail,
                  "%.1f env steps/s | ETA %s at the recent pace (%.1f env steps/s over %s)",
                  steps / seconds, eta_text(c, now.env_steps, pace).c_str(),
                  pace->env_steps_per_second, format_duration(pace->over_seconds).c_str());
  }
  return std::string(head) + tail;
}

std::optional<RecentPace> ProgressReporter::pace() const {
  if (learning_.size() < 2) return std::nullopt;
  const auto& first = learning_.front();
  const auto& last = learning_.back();
  const double seconds = last.wall_seconds - first.wall_seconds;
  if (!(seconds > 0) || last.env_steps <= first.env_steps) return std::nullopt;
  return RecentPace{(last.env_steps - first.env_steps) / seconds, seconds};
}

std::string ProgressReporter::line(const ProgressSample& now) {
  if (now.env_steps < previous_.env_steps) {  // a checkpoint loaded: measure the pace anew
    learning_.clear();
  } else if (previous_.updates > 0 && now.updates > previous_.updates) {
    // An interval that learned from its start to its end: both ends measure the pace.
    if (learning_.empty() || learning_.back().wall_seconds != previous_.wall_seconds) {
      learning_.clear();  // the pace spans consecutive learning intervals only
      learning_.push_back(previous_);
    }
    learning_.push_back(now);
    while (learning_.size() > kPaceSamples) learning_.pop_front();
  }
  const auto recent = pace();
  std::string out = format_progress(previous_, now, context_, recent);
  if (!estimated_ && recent) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "at the recent pace (%.1f env steps/s, %s on %s) the remaining %.0f env steps "
                  "of this run take about %s",
                  recent->env_steps_per_second, context_.pixels ? "pixels" : "state",
                  context_.device.c_str(),
                  now.env_steps < context_.total_env_steps
                      ? static_cast<double>(context_.total_env_steps - now.env_steps)
                      : 0.0,
                  eta_text(context_, now.env_steps, recent).c_str());
    std::string estimate = buf;
    if (context_.pixels && context_.device == "cpu") {
      estimate +=
          "; learning from pixels on a CPU is slow: obs:=state learns from the proprioceptive "
          "state many times faster, device:=cuda (a GPU) keeps pixels fast";
    }
    pending_estimate_ = estimate;
    estimated_ = true;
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
