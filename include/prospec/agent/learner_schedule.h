// When the background learner may update, and when the acting copy takes its weights. The
// learner owes updates_per_step updates for every agent step from the one that makes the agent
// ready on (core::Agent::ready_to_update).
//   Reproducible: the updates due run at fixed points between replay additions, so a seed fixes
//     the run. With overlap, the updates due after an answer run while the simulator steps and
//     the next observation waits for them before it is stored; without, an observation waits for
//     its updates before it is answered (acting then uses one update more).
//   Asynchronous: the learner runs free (at most async_max_update_ratio updates per agent step
//     when that is > 0) and pushes weights to the acting copy itself.
// No torch here: the update and the weight copy are functions the runtime passes in.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "prospec/agent/background_learner.h"

namespace prospec::agent {

enum class LearnerMode {
  kReproducible,  // observation n is answered after the updates due by then; fixed sync points
  kAsynchronous,  // the learner runs free; it pushes weights to the acting copy itself
};
// "reproducible" | "async"; throws std::invalid_argument otherwise.
LearnerMode parse_learner_mode(const std::string& name);

struct LearnerScheduleOptions {
  LearnerMode mode = LearnerMode::kReproducible;
  int64_t first_update_agent_steps = 1;  // Config::first_update_agent_steps()
  int updates_per_step = 1;
  int sync_every_updates = 1;  // the acting copy takes the learner's weights this often
  bool overlap_updates = true;
  double async_max_update_ratio = 0;  // 0 = no cap
  int torch_threads = 1;              // intra-op threads of the learner thread
};

class LearnerSchedule {
 public:
  // `update` runs one learner update and returns the learner's update count after it (it runs
  // on the learner thread and may throw: the learner then pauses and reports the error);
  // `sync` copies the learner's weights into the acting copy. `updates_done`: the learner's
  // count now (a resumed checkpoint's).
  LearnerSchedule(const LearnerScheduleOptions& options, std::function<int64_t()> update,
                  std::function<void()> sync, int64_t updates_done);
  ~LearnerSchedule();

  int64_t updates_due(int64_t agent_steps) const;
  // An observation arrived, `agent_steps` transitions stored so far: in overlapped reproducible
  // mode, the updates started after the previous answer finish before the new step is stored.
  void before_storing(int64_t agent_steps);
  // A training step is about to be acted on with `agent_steps` transitions stored: the updates
  // due run first (reproducible, no overlap), or the async cap moves up.
  void before_acting(int64_t agent_steps);
  // The answer went out: overlapped reproducible mode starts the updates now due.
  void after_answer(int64_t agent_steps);
  // Between two observations: runs the updates due and waits for them (overlapped mode: they
  // may still run, or not have started yet, after the last answer). No-op otherwise, and while
  // paused.
  void settle(int64_t agent_steps);

  void pause() { learner_->pause(); }  // returns once no update runs (evaluation, save, load)
  void resume() { learner_->resume(); }
  void hold(bool held) { learner_->hold(held); }  // BackgroundLearner::hold
  bool held() const { return learner_->held(); }
  // After a checkpoint load (paused): the learner's count and the acting copy's sync point.
  void restart_at(int64_t updates_done);
  int64_t updates() const { return learner_->count(); }
  std::optional<std::string> error() const { return learner_->error(); }
  void stop() { learner_->stop(); }

 private:
  bool overlapping() const;
  void catch_up(int64_t agent_steps);
  void one_update();  // the learner thread

  LearnerScheduleOptions options_;
  std::function<int64_t()> update_;
  std::function<void()> sync_;
  int64_t synced_at_ = -1;  // the learner's count the acting copy has (reproducible mode)
  std::unique_ptr<BackgroundLearner> learner_;
};

}  // namespace prospec::agent
