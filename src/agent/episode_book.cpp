#include "prospec/agent/episode_book.h"

namespace prospec::agent {

EpisodeBook::EpisodeBook(int streams, const EpisodeBookSettings& settings,
                         const EvaluationsSoFar& so_far)
    : settings_(settings),
      episodes_(streams),
      evaluations_(settings.evaluation, so_far),
      autosaves_(settings.autosave_every_env_steps, so_far.env_steps_now),
      kept_(settings.keep_every_env_steps, so_far.env_steps_now) {}

void EpisodeBook::restart(const EvaluationsSoFar& so_far) {
  for (auto& e : episodes_) e = Episode{};
  evaluations_ = EvaluationSchedule(evaluations_.settings(), so_far);  // a period set live stays
  autosaves_ = Milestone(settings_.autosave_every_env_steps, so_far.env_steps_now);
  kept_ = Milestone(settings_.keep_every_env_steps, so_far.env_steps_now);
}

const EpisodeMode& EpisodeBook::begin(int stream) {
  auto& e = episodes_[stream];
  if (e.running) evaluations_.retry(e.mode);
  e.mode = evaluations_.next_episode();
  e.episode_return = 0;
  e.running = true;
  return e.mode;
}

EpisodeBook::Due EpisodeBook::training_step(int64_t env_steps) {
  evaluations_.on_training_step(env_steps);
  Due due;
  due.autosave = autosaves_.reached(env_steps);
  const int64_t keep_at = kept_.next();
  if (kept_.reached(env_steps)) due.keep = keep_at;
  return due;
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

void EpisodeBook::evaluate_now() {
  if (!evaluation_under_way()) evaluations_.evaluate_now();
}

void EpisodeBook::set_evaluation_every(int64_t every, int64_t env_steps_now) {
  evaluations_.set_every(every, env_steps_now);  // what a later restart() keeps
}

}  // namespace prospec::agent
