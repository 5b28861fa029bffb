// LearnerSchedule with a real BackgroundLearner whose "update" counts: when updates run, how many,
// and when the acting copy syncs, in each mode.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "prospec/agent/learner_schedule.h"

namespace prospec::agent {
namespace {

struct Counting {
  std::atomic<int64_t> updates{0}, syncs{0};
  std::atomic<int64_t> synced_at{-1};  // the update count at the latest sync
};

std::unique_ptr<LearnerSchedule> schedule(Counting& c, LearnerScheduleOptions o) {
  return std::make_unique<LearnerSchedule>(
      o, [&c] { return ++c.updates; },
      [&c] {
        ++c.syncs;
        c.synced_at = c.updates.load();
      },
      0);
}

// Waits for `pred`, bounded at 30 s: it returns as soon as `pred` holds, and a loaded 2-core
// machine (ctest -j2 beside builds) has been seen to need more than the 1 s this waited before.
template <class Pred>
bool eventually(Pred pred) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

TEST(LearnerSchedule, UpdatesDueStartAtTheFirstUpdateStep) {
  Counting c;
  LearnerScheduleOptions o;
  o.first_update_agent_steps = 5;
  o.updates_per_step = 2;
  auto s = schedule(c, o);
  EXPECT_EQ(s->updates_due(0), 0);
  EXPECT_EQ(s->updates_due(4), 0);
  EXPECT_EQ(s->updates_due(5), 2);
  EXPECT_EQ(s->updates_due(7), 6);
}

TEST(LearnerSchedule, ZeroUpdatesPerStepActsWithoutLearningInEitherMode) {
  for (const auto mode : {LearnerMode::kReproducible, LearnerMode::kAsynchronous}) {
    Counting c;
    LearnerScheduleOptions o;
    o.mode = mode;
    o.first_update_agent_steps = 1;
    o.updates_per_step = 0;
    auto s = schedule(c, o);
    for (int64_t steps = 1; steps < 50; ++steps) {
      EXPECT_EQ(s->updates_due(steps), 0);
      s->before_storing(steps);
      s->before_acting(steps);
      s->after_answer(steps);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(c.updates, 0);
  }
}

TEST(LearnerSchedule, WithoutOverlapAnObservationWaitsForItsUpdatesBeforeActing) {
  Counting c;
  LearnerScheduleOptions o;
  o.first_update_agent_steps = 3;
  o.overlap_updates = false;
  auto s = schedule(c, o);
  s->before_storing(3);
  s->after_answer(3);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(c.updates, 0);  // neither starts updates without overlap
  for (int64_t steps = 3; steps < 8; ++steps) {
    s->before_acting(steps);
    EXPECT_EQ(c.updates, steps - 2) << steps;  // all due, at once, and no more
    EXPECT_EQ(c.synced_at, steps - 2);         // the acting copy has them
  }
}

TEST(LearnerSchedule, WithOverlapTheUpdatesRunAfterTheAnswerAndTheNextObservationWaits) {
  Counting c;
  LearnerScheduleOptions o;
  o.first_update_agent_steps = 1;
  o.updates_per_step = 3;
  auto s = schedule(c, o);
  s->before_acting(1);  // overlapped: acting does not wait
  EXPECT_EQ(c.updates, 0);
  s->after_answer(1);  // 3 due: they start while the simulator steps
  EXPECT_TRUE(eventually([&] { return c.updates == 3; }));
  EXPECT_EQ(c.syncs, 0);  // not yet taken by the acting copy
  s->before_storing(1);   // the next observation: waits, then syncs
  EXPECT_EQ(c.updates, 3);
  EXPECT_EQ(c.syncs, 1);
  EXPECT_EQ(c.synced_at, 3);
  s->after_answer(2);
  s->settle(2);
  EXPECT_EQ(c.updates, 6);
}

TEST(LearnerSchedule, TheActingCopySyncsOnlyWhenASyncPointIsPassed) {
  Counting c;
  LearnerScheduleOptions o;
  o.overlap_updates = false;
  o.sync_every_updates = 3;
  auto s = schedule(c, o);
  std::vector<int64_t> synced;
  for (int64_t steps = 1; steps <= 7; ++steps) {
    s->before_acting(steps);
    synced.push_back(c.synced_at);
  }
  // Updates 1..7, one per step: syncs when the count passes 3 and 6.
  EXPECT_EQ(synced, (std::vector<int64_t>{-1, -1, 3, 3, 3, 6, 6}));
}

TEST(LearnerSchedule, AsynchronousModeIsCappedByTheUpdateRatio) {
  Counting c;
  LearnerScheduleOptions o;
  o.mode = LearnerMode::kAsynchronous;
  o.first_update_agent_steps = 2;
  o.async_max_update_ratio = 0.5;
  o.sync_every_updates = 2;
  auto s = schedule(c, o);
  s->before_acting(1);  // nothing due yet: no update
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(c.updates, 0);
  s->before_acting(10);  // cap 0.5 * 10
  EXPECT_TRUE(eventually([&] { return c.updates == 5; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(c.updates, 5);  // and no further
  EXPECT_EQ(c.syncs, 2);    // the learner pushed its weights itself at 2 and 4
  s->before_acting(14);
  EXPECT_TRUE(eventually([&] { return c.updates == 7; }));
}

TEST(LearnerSchedule, AsynchronousModeWithoutCapRunsFree) {
  Counting c;
  LearnerScheduleOptions o;
  o.mode = LearnerMode::kAsynchronous;
  auto s = schedule(c, o);
  s->before_acting(1);
  EXPECT_TRUE(eventually([&] { return c.updates > 100; }));  // far past the 1 due
  s->pause();
  const int64_t paused_at = c.updates;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(c.updates, paused_at);
}

TEST(LearnerSchedule, RestartTakesALoadedCount) {
  Counting c;
  LearnerScheduleOptions o;
  o.overlap_updates = false;
  auto s = schedule(c, o);
  s->pause();
  s->restart_at(10);  // a checkpoint with 10 updates: step 12 owes 12, so 2 more run
  s->resume();
  s->before_acting(12);
  EXPECT_EQ(s->updates(), 12);
  EXPECT_EQ(c.updates, 2);
}

}  // namespace
}  // namespace prospec::agent
