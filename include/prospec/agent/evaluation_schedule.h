// When the runtime evaluates and autosaves, in env steps, and which mode each evaluation episode
// acts in. No torch, no threads: the acting thread owns it.
#pragma once

#include <cstdint>
#include <deque>

#include "prospec/core/next_multiple.h"

namespace prospec::agent {

// An event due at every multiple of `every` env steps (never for every <= 0).
class Milestone {
 public:
  explicit Milestone(int64_t every = 0, int64_t now = 0) : every_(every) { restart(now); }
  // The next event is the first multiple after `now` (a resumed run does not repeat one).
  void restart(int64_t now) { next_ = core::next_multiple(now, every_); }
  // True once `now` reaches the next event; the one after it is then due.
  bool reached(int64_t now) {
    if (now < next_) return false;
    restart(now);
    return true;
  }

 private:
  int64_t every_ = 0;
  int64_t next_ = 0;
};

struct EpisodeMode {
  bool evaluation = false;    // no learning, no replay; returns count as evaluation
  bool with_planner = false;  // evaluation acting with the planner (else the policy mean)
};

class EvaluationSchedule {
 public:
  // One evaluation is `episodes` episodes in the protocol's mode (`protocol_plans`:
  // train.eval_with_planner), then as many in the other mode when the planner is enabled, so
  // both figures exist for every evaluation.
  EvaluationSchedule(int64_t every_env_steps, int episodes, bool protocol_plans,
                     bool planner_enabled, int64_t env_steps_now);
  // A training step brought the env-step count to `now`: an evaluation due runs from the next
  // episode on.
  void on_training_step(int64_t now);
  // The mode of the episode that starts now.
  EpisodeMode next_episode();
  // Episodes of the current evaluation are still to start.
  bool evaluation_pending() const { return !queue_.empty(); }
  // An evaluation episode that started but will not finish (its simulator left or restarted)
  // runs again: the next episode to start takes its mode.
  void retry(const EpisodeMode& abandoned);
  // After a checkpoint load: no evaluation in progress, the next one after `now`.
  void restart(int64_t now);
  // Evaluations every `every_env_steps` from now on: the next at its first multiple after `now`
  // (one in progress runs to its end).
  void set_every(int64_t every_env_steps, int64_t now) {
    milestone_ = Milestone(every_env_steps, now);
  }

 private:
  Milestone milestone_;
  int episodes_;
  bool protocol_plans_, planner_enabled_;
  std::deque<bool> queue_;  // modes of the evaluation episodes to run (true: with the planner)
};

}  // namespace prospec::agent
