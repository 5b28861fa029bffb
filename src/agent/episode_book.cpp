#include "prospec/agent/episode_book.h"

namespace prospec::agent {

EpisodeBook::EpisodeBook(int streams, const EpisodeBookSettings& settings, int64_t env_steps_now)
    : settings_(settings),
      episodes_(streams),
      evaluations_(settings.eval_every_env_steps, settings.eval_episodes, settings.protocol_plans,
                   settings.planner_enabled, env_steps_now),
      autosaves_(settings.autosave_every_env_steps, env_steps_now) {}

void EpisodeBook::restart(int64_t env_steps_now) {
  for (auto& e : episodes_) e = Episode{};
  evaluations_ =
      EvaluationSchedule(settings_.eval_every_env_steps, settings_.eval_episodes,
                         settings_.protocol_plans, settings_.planner_enabled, env_steps_now);
  autosaves_ = Milestone(settings_.autosave_every_env_steps, env_steps_now);
}

const EpisodeMode& EpisodeBook::begin(int stream) {
  auto& e = episodes_[stream];
  if (e.running) evaluations_.retry(e.mode);
  e.mode = evaluations_.next_episode();
  e.episode_return = 0;
  e.running = true;
  return e.mode;
}

bool EpisodeBook::training_step(int64_t env_steps) {
  evaluations_.on_training_step(env_steps);
  return autosaves_.reached(env_steps);
}

bool EpisodeBook::evaluation_running(int except) const {
  for (int i = 0; i < streams(); ++i) {
    if (i != except && episodes_[i].running && episodes_[i].mode.evaluation) return true;
  }
  return false;
}

EpisodeBook::Finished EpisodeBook::finish(int stream) {
  auto& e = episodes_[stream];
  e.running = false;
  Finished f;
  f.mode = e.mode;
  f.episode_return = e.episode_return;
  // Complete once no episode of the evaluation is still to start or under way elsewhere.
  f.evaluation_complete =
      e.mode.evaluation && !evaluations_.evaluation_pending() && !evaluation_running(stream);
  return f;
}

void EpisodeBook::leave(int stream) {
  auto& e = episodes_[stream];
  if (e.running) evaluations_.retry(e.mode);
  e = Episode{};
}

void EpisodeBook::set_evaluation_every(int64_t every, int64_t env_steps_now) {
  settings_.eval_every_env_steps = every;  // what a later restart() uses
  evaluations_.set_every(every, env_steps_now);
}

}  // namespace prospec::agent
