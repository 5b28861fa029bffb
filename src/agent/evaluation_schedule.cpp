#include "prospec/agent/evaluation_schedule.h"

namespace prospec::agent {

EvaluationSettings evaluation_settings(const core::Config& config) {
  EvaluationSettings s;
  s.every_env_steps = config.train.eval_every_env_steps;
  s.episodes = config.train.eval_episodes;
  s.protocol_plans = config.evaluation_protocol_plans();
  s.planner_enabled = config.prospec.planner_enabled;
  s.at_start = config.train.evaluate_at_start;
  return s;
}

EvaluationSchedule::EvaluationSchedule(const EvaluationSettings& settings,
                                       const EvaluationsSoFar& so_far)
    : settings_(settings), milestone_(settings.every_env_steps, so_far.env_steps_now) {
  restart(so_far);
}

void EvaluationSchedule::on_training_step(int64_t now) {
  // One still to start (another stream's training step, several simulators): it stands for this
  // milestone too, rather than starting over with more episodes than one evaluation has.
  if (milestone_.reached(now) && queue_.empty()) queue_evaluation();
}

void EvaluationSchedule::evaluate_now() {
  if (queue_.empty()) queue_evaluation();
}

void EvaluationSchedule::queue_evaluation() {
  queue_.assign(settings_.episodes, settings_.protocol_plans);
  if (settings_.planner_enabled) {
    queue_.insert(queue_.end(), settings_.episodes, !settings_.protocol_plans);
  }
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

void EvaluationSchedule::restart(const EvaluationsSoFar& so_far) {
  queue_.clear();
  if (so_far.last_evaluated) {
    milestone_.restart(*so_far.last_evaluated);  // the first multiple after it
  } else if (settings_.at_start) {
    milestone_.due_at(0);
  } else {
    milestone_.restart(0);
  }
  on_training_step(so_far.env_steps_now);  // owed already: from the next episode on
}

}  // namespace prospec::agent
