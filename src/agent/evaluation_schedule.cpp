#include "prospec/agent/evaluation_schedule.h"

namespace prospec::agent {

EvaluationSchedule::EvaluationSchedule(int64_t every_env_steps, int episodes, bool protocol_plans,
                                       bool planner_enabled, int64_t env_steps_now)
    : milestone_(every_env_steps, env_steps_now),
      episodes_(episodes),
      protocol_plans_(protocol_plans),
      planner_enabled_(planner_enabled) {}

void EvaluationSchedule::on_training_step(int64_t now) {
  if (!milestone_.reached(now)) return;
  queue_.assign(episodes_, protocol_plans_);
  if (planner_enabled_) queue_.insert(queue_.end(), episodes_, !protocol_plans_);
}

EpisodeMode EvaluationSchedule::next_episode() {
  EpisodeMode mode;
  if (queue_.empty()) return mode;
  mode.evaluation = true;
  mode.with_planner = queue_.front();
  queue_.pop_front();
  return mode;
}

void EvaluationSchedule::retry(const EpisodeMode& abandoned) {
  if (abandoned.evaluation) queue_.push_front(abandoned.with_planner);
}

void EvaluationSchedule::restart(int64_t now) {
  queue_.clear();
  milestone_.restart(now);
}

}  // namespace prospec::agent
