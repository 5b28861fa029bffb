// What the user asks of the planner while a run goes (services, dynamic_reconfigure): k and t,
// applied before the next action, within ceilings never below the run's own values; and whether
// training episodes plan at all. Services write it, the acting thread reads it: thread-safe.
// No torch.
#pragma once

#include <atomic>
#include <mutex>
#include <string>

namespace prospec::agent {

struct PlannerParams {
  int k = 0, t = 0;
  bool enabled = false;  // the run has a planner (prospec.planner_enabled)
};

struct PlannerParamsResult {
  bool success = false;
  std::string message;
  PlannerParams params;  // in force after the call
};

class PlannerRequests {
 public:
  // `k`, `t`: the run's own; the ceilings are raised to them (a run started with k = 64 can be
  // set back to 64 under a ceiling of 32).
  PlannerRequests(bool enabled, int k, int t, int max_k, int max_t);

  // Asks for k candidates and horizon t from the next action on; refused (why in the message,
  // nothing changed) without a planner, below 1 or above the ceilings.
  PlannerParamsResult set(int k, int t);
  // The k and t asked for last (the run's own until a set()).
  PlannerParams params() const;
  int max_k() const { return max_k_; }
  int max_t() const { return max_t_; }

  // Training episodes plan (on) or act with the policy alone; "" or why it was refused.
  std::string set_planning(bool on);
  // Whether training episodes plan.
  bool planning() const { return enabled_ && planning_.load(); }

 private:
  const bool enabled_;
  const int max_k_, max_t_;
  mutable std::mutex mutex_;
  int k_, t_;
  std::atomic<bool> planning_{true};
};

}  // namespace prospec::agent
