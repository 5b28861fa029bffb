// Every stream's episode and the run's milestones: which mode each stream's episode runs in
// (training, or an evaluation episode of the schedule), whether it is under way and its return;
// when evaluations and autosaves are due (env steps). The acting thread's: no torch, no threads.
#pragma once

#include <cstdint>
#include <vector>

#include "prospec/agent/evaluation_schedule.h"

namespace prospec::agent {

struct EpisodeBookSettings {
  int64_t eval_every_env_steps = 0;
  int eval_episodes = 1;
  bool protocol_plans = false;           // train.eval_with_planner
  bool planner_enabled = false;          // each evaluation also runs in the other mode
  int64_t autosave_every_env_steps = 0;  // <= 0: never
};

class EpisodeBook {
 public:
  EpisodeBook(int streams, const EpisodeBookSettings& settings, int64_t env_steps_now);

  // No episode under way, the milestones the first multiples after `env_steps_now` (a load).
  void restart(int64_t env_steps_now);
  // `stream`'s episode starts: its mode. An episode of it still under way (cut short by a
  // simulator restart) counts as abandoned: an evaluation episode runs again.
  const EpisodeMode& begin(int stream);
  // A step of `stream`'s episode earned `reward`.
  void add_reward(int stream, double reward) { episodes_[stream].episode_return += reward; }
  // A training step brought the run to `env_steps`: an evaluation due starts with the next
  // episode; true when an autosave is due now.
  bool training_step(int64_t env_steps);

  struct Finished {
    EpisodeMode mode;
    double episode_return = 0;
    bool evaluation_complete = false;  // an evaluation episode, and the evaluation's last
  };
  // `stream`'s episode reached its last observation.
  Finished finish(int stream);
  // `stream` left the run: an evaluation episode it ran runs again.
  void leave(int stream);

  const EpisodeMode& mode(int stream) const { return episodes_[stream].mode; }
  // Evaluations every `every` env steps from `env_steps_now` on (one under way runs to its end).
  void set_evaluation_every(int64_t every, int64_t env_steps_now);
  int64_t evaluation_every() const { return settings_.eval_every_env_steps; }
  int streams() const { return static_cast<int>(episodes_.size()); }

 private:
  struct Episode {
    EpisodeMode mode;
    bool running = false;
    double episode_return = 0;
  };
  // An evaluation episode of a stream other than `except` is under way.
  bool evaluation_running(int except) const;

  EpisodeBookSettings settings_;
  std::vector<Episode> episodes_;
  EvaluationSchedule evaluations_;
  Milestone autosaves_;
};

}  // namespace prospec::agent
