// When a run evaluates (prospec_train and the agent runtime alike), in env steps, and which mode
// each evaluation episode acts in; Milestone, the period both count their other events by. No
// torch, no threads: one thread (the trainer's, the runtime's acting thread) owns each.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <optional>

#include "prospec/core/config.h"
#include "prospec/core/next_multiple.h"

namespace prospec::agent {

// An event due at every multiple of `every` env steps (never for every <= 0).
class Milestone {
 public:
  explicit Milestone(int64_t every = 0, int64_t now = 0) : every_(every) { restart(now); }
  // The next event is the first multiple after `now` (a resumed run does not repeat one).
  void restart(int64_t now) { next_ = core::next_multiple(now, every_); }
  // The next event at `next` (one owed since before a resume: reached at once), or never
  // without a period.
  void due_at(int64_t next) { next_ = every_ > 0 ? next : std::numeric_limits<int64_t>::max(); }
  // True once `now` reaches the next event; the one after it is then due.
  bool reached(int64_t now) {
    if (now < next_) return false;
    restart(now);
    return true;
  }
  // The next event's env steps (what an event reached is named by: the first multiple passed).
  int64_t next() const { return next_; }

 private:
  int64_t every_ = 0;
  int64_t next_ = 0;
};

struct EpisodeMode {
  bool evaluation = false;    // no learning, no replay; returns count as evaluation
  bool with_planner = false;  // evaluation acting with the planner (else the policy mean)
};

// Where a run's evaluations stand when it starts, resumes or loads a checkpoint: its env steps
// now and those of its last evaluation kept (eval.csv's last row; none: a fresh run).
struct EvaluationsSoFar {
  int64_t env_steps_now = 0;
  std::optional<int64_t> last_evaluated;
};

struct EvaluationSettings {
  int64_t every_env_steps = 0;   // train.eval_every_env_steps
  int episodes = 1;              // train.eval_episodes, per mode
  bool protocol_plans = false;   // train.eval_with_planner
  bool planner_enabled = false;  // each evaluation also runs in the other mode
  bool at_start = true;          // train.evaluate_at_start
};

// The train.* keys above, and whether the planner is enabled, from a run's config.
EvaluationSettings evaluation_settings(const core::Config& config);

// The one evaluation rule of prospec_train and the agent runtime: an evaluation is due at each
// multiple of train.eval_every_env_steps and runs from the next episode on; a fresh run evaluates
// first at 0 env steps with train.evaluate_at_start (its untrained policy: every curve starts
// there); a resumed run owes the evaluation after its last one kept, at once when its
// checkpoint's step has reached it (the checkpoint was saved before that evaluation ran, or a
// stop cut the evaluation short).
class EvaluationSchedule {
 public:
  // One evaluation is `episodes` episodes in the protocol's mode, then as many in the other mode
  // when the planner is enabled, so both figures exist for every evaluation.
  EvaluationSchedule(const EvaluationSettings& settings, const EvaluationsSoFar& so_far);
  // A training step brought the env-step count to `now`: an evaluation due runs from the next
  // episode on.
  void on_training_step(int64_t now);
  // One evaluation due now, beside the period's (prospec_train's last, so that its curve ends at
  // its final step); none when one is pending already.
  void evaluate_now();
  // The mode of the episode that starts now.
  EpisodeMode next_episode();
  // Episodes of the current evaluation are still to start.
  bool evaluation_pending() const { return !queue_.empty(); }
  // How many: the current evaluation's episodes not yet started.
  int episodes_to_start() const { return static_cast<int>(queue_.size()); }
  // The episodes of one evaluation (both modes).
  int episodes_per_evaluation() const {
    return settings_.episodes * (settings_.planner_enabled ? 2 : 1);
  }
  // An evaluation episode that started but will not finish (its simulator left or restarted)
  // runs again: the next episode to start takes its mode.
  void retry(const EpisodeMode& abandoned);
  // After a checkpoint load: no evaluation in progress, the next one as the class comment says.
  void restart(const EvaluationsSoFar& so_far);
  // Evaluations every `every_env_steps` from now on: the next at its first multiple after `now`
  // (one in progress runs to its end).
  void set_every(int64_t every_env_steps, int64_t now) {
    settings_.every_env_steps = every_env_steps;
    milestone_ = Milestone(every_env_steps, now);
  }
  const EvaluationSettings& settings() const { return settings_; }

 private:
  void queue_evaluation();
  EvaluationSettings settings_;
  Milestone milestone_;
  std::deque<bool> queue_;  // modes of the evaluation episodes to run (true: with the planner)
};

}  // namespace prospec::agent
