#include "prospec/agent/planner_requests.h"

#include <algorithm>

namespace prospec::agent {

PlannerRequests::PlannerRequests(bool enabled, int k, int t, int max_k, int max_t)
    : enabled_(enabled), max_k_(std::max(max_k, k)), max_t_(std::max(max_t, t)), k_(k), t_(t) {}

PlannerParamsResult PlannerRequests::set(int k, int t) {
  PlannerParamsResult result;
  result.params = params();
  const auto asked = " (got k=" + std::to_string(k) + ", t=" + std::to_string(t) + ")";
  if (!enabled_) {
    result.message = "refused: the planner is disabled (prospec.planner_enabled is false)";
    return result;
  }
  if (k < 1 || t < 0) {  // the core's range: t = 0 scores each candidate by the critic alone
    result.message = "refused: k must be >= 1 and t >= 0" + asked;
    return result;
  }
  if (k > max_k_ || t > max_t_) {
    result.message = "refused: k must be <= " + std::to_string(max_k_) +
                     " and t <= " + std::to_string(max_t_) + asked;
    return result;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    k_ = k;
    t_ = t;
  }
  result.success = true;
  result.params = params();
  result.message =
      "k=" + std::to_string(k) + ", t=" + std::to_string(t) + " apply from the next action";
  return result;
}

PlannerParams PlannerRequests::params() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {k_, t_, enabled_};
}

std::string PlannerRequests::set_planning(bool on) {
  if (on && !enabled_) return "refused: this run has no planner (prospec.planner_enabled is false)";
  planning_.store(on);
  return "";
}

}  // namespace prospec::agent
