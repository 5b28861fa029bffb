#include "prospec/agent/learner_schedule.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "prospec/core/updates_due.h"

namespace prospec::agent {

LearnerMode parse_learner_mode(const std::string& name) {
  if (name == "reproducible") return LearnerMode::kReproducible;
  if (name == "async") return LearnerMode::kAsynchronous;
  throw std::invalid_argument("learner mode must be 'reproducible' or 'async', got '" + name + "'");
}

LearnerSchedule::LearnerSchedule(const LearnerScheduleOptions& options,
                                 std::function<int64_t()> update, std::function<void()> sync,
                                 int64_t updates_done)
    : options_(options),
      update_(std::move(update)),
      sync_(std::move(sync)),
      synced_at_(updates_done) {
  options_.sync_every_updates = std::max(1, options_.sync_every_updates);
  learner_ = std::make_unique<BackgroundLearner>([this] { one_update(); }, options_.torch_threads,
                                                 updates_done);
}

LearnerSchedule::~LearnerSchedule() { learner_->stop(); }

int64_t LearnerSchedule::updates_due(int64_t agent_steps) const {
  return core::updates_due(agent_steps, options_.first_update_agent_steps,
                           options_.updates_per_step);
}

bool LearnerSchedule::overlapping() const {
  return options_.mode == LearnerMode::kReproducible && options_.overlap_updates;
}

void LearnerSchedule::one_update() {
  const int64_t count = update_();
  if (options_.mode == LearnerMode::kAsynchronous && count % options_.sync_every_updates == 0)
    sync_();
}

// Runs the updates due after the transitions stored so far and waits for them, then gives the
// acting copy the learner's weights if a sync point was passed.
void LearnerSchedule::catch_up(int64_t agent_steps) {
  const int64_t due = updates_due(agent_steps);
  learner_->set_limit(due);
  learner_->wait_for(due);
  const int64_t count = learner_->count();
  const int64_t every = options_.sync_every_updates;
  if (count / every != synced_at_ / every) {
    sync_();
    synced_at_ = count;
  }
}

void LearnerSchedule::before_storing(int64_t agent_steps) {
  if (overlapping()) catch_up(agent_steps);
}

void LearnerSchedule::before_acting(int64_t agent_steps) {
  if (options_.mode == LearnerMode::kReproducible) {
    if (!overlapping()) catch_up(agent_steps);
    return;
  }
  const int64_t due = updates_due(agent_steps);
  const double ratio = options_.async_max_update_ratio;
  const int64_t limit = due == 0    ? 0
                        : ratio > 0 ? static_cast<int64_t>(ratio * agent_steps)
                                    : std::numeric_limits<int64_t>::max();
  learner_->set_limit(limit);
}

void LearnerSchedule::after_answer(int64_t agent_steps) {
  if (overlapping()) learner_->set_limit(updates_due(agent_steps));
}

void LearnerSchedule::settle(int64_t agent_steps) {
  if (!overlapping()) return;
  // Between two observations the updates due have been started (after_answer) or, right after
  // a checkpoint load, are owed to the next one: either way they run before the next step is
  // stored, so running them now keeps the order of updates and replay additions.
  const int64_t due = updates_due(agent_steps);
  learner_->set_limit(due);
  learner_->wait_for(due);
}

void LearnerSchedule::restart_at(int64_t updates_done) {
  learner_->reset_count(updates_done);
  synced_at_ = updates_done;
}

}  // namespace prospec::agent
