// Every stream's episode and the run's milestones: which mode each stream's episode runs in
// (training, or an evaluation episode of the schedule), whether it is under way and its return;
// when evaluations, autosaves and kept weights are due (env steps). The acting thread's: no torch,
// no threads.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "prospec/agent/evaluation_schedule.h"

namespace prospec::agent {

struct EpisodeBookSettings {
  EvaluationSettings evaluation;
  int64_t autosave_every_env_steps = 0;  // <= 0: never
  int64_t keep_every_env_steps = 0;      // train.keep_checkpoint_every_env_steps; <= 0: never
};

class EpisodeBook {
 public:
  EpisodeBook(int streams, const EpisodeBookSettings& settings, const EvaluationsSoFar& so_far);

  // No episode under way (a load); evaluations as EvaluationSchedule says, the other milestones
  // the first multiples after the loaded step.
  void restart(const EvaluationsSoFar& so_far);
  // `stream`'s episode starts: its mode. An episode of it still under way (cut short by a
  // simulator restart) counts as abandoned: an evaluation episode runs again.
  const EpisodeMode& begin(int stream);
  // A step of `stream`'s episode earned `reward`.
  void add_reward(int stream, double reward) { episodes_[stream].episode_return += reward; }
  // What a training step that brought the run to `env_steps` makes due now.
  struct Due {
    bool autosave = false;
    std::optional<int64_t> keep;  // weights to keep, named by the first multiple passed
  };
  // A training step brought the run to `env_steps`: an evaluation due starts with the next
  // episode; the autosave and kept weights due now.
  Due training_step(int64_t env_steps);

  struct Finished {
    EpisodeMode mode;
    double episode_return = 0;
    bool evaluation_complete = false;  // an evaluation episode, and the evaluation's last
  };
  // `stream`'s episode reached its last observation.
  Finished finish(int stream);
  // `stream` left the run: an evaluation episode it ran runs again.
  void leave(int stream);

  // One evaluation due now, unless one is pending or under way (a run's last, as in
  // prospec_train).
  void evaluate_now();
  // An evaluation has episodes still to start or under way.
  bool evaluation_under_way() const {
    return evaluations_.evaluation_pending() || evaluation_running(-1);
  }
  // The evaluation under way: its episodes started so far (the one running counted) and in all;
  // {0, 0} when none is.
  std::pair<int, int> evaluation_progress() const {
    if (!evaluation_under_way()) return {0, 0};
    const int all = evaluations_.episodes_per_evaluation();
    return {all - evaluations_.episodes_to_start(), all};
  }
  const EpisodeMode& mode(int stream) const { return episodes_[stream].mode; }
  // Evaluations every `every` env steps from `env_steps_now` on (one under way runs to its end).
  void set_evaluation_every(int64_t every, int64_t env_steps_now);
  int64_t evaluation_every() const { return evaluations_.settings().every_env_steps; }
  int streams() const { return static_cast<int>(episodes_.size()); }

 private:
  struct Episode {
    EpisodeMode mode;
    bool running = false;
    double episode_return = 0;
  };
  // An evaluation episode of a stream other than `except` is under way.
  bool evaluation_running(int except) const;

  EpisodeBookSettings settings_;  // its evaluation part as started: evaluations_ has the live one
  std::vector<Episode> episodes_;
  EvaluationSchedule evaluations_;
  Milestone autosaves_, kept_;
};

}  // namespace prospec::agent
