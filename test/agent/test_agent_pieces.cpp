// Unit tests of the agent runtime's ROS-free pieces: input checks, candidate ranking and track
// integration, the background learner's pause / limit / wait protocol, the statistics CSV, the
// progress lines.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "prospec/agent/agent_input.h"
#include "prospec/agent/background_learner.h"
#include "prospec/agent/candidate_trajectories.h"
#include "prospec/agent/progress_report.h"
#include "prospec/agent/training_stats.h"
#include "prospec/core/update_abandon.h"

namespace prospec::agent {
namespace {

core::TaskDescription walker_like() {
  core::TaskDescription t;
  t.task = "walker_walk";
  t.image_width = 4;
  t.image_height = 2;
  t.state_dim = 3;
  t.action_dim = 2;
  t.action_low = {-1, -1};
  t.action_high = {1, 1};
  t.body_names = {"torso"};
  return t;
}

AgentInput good_input() {
  AgentInput in;
  in.image_width = 4;
  in.image_height = 2;
  in.image.assign(4 * 2 * 3, 7);
  in.state = {0.f, 1.f, 2.f};
  in.body_positions = {{0, 0, 1}};
  return in;
}

TEST(CheckInput, AcceptsAGoodObservation) {
  EXPECT_FALSE(check_input(good_input(), walker_like(), true));
}

TEST(CheckInput, NamesEachProblem) {
  auto task = walker_like();
  auto in = good_input();
  in.image_width = 5;
  EXPECT_NE(check_input(in, task, true)->find("image is 5x2"), std::string::npos);
  EXPECT_FALSE(check_input(in, task, false));  // state mode ignores the image
  in = good_input();
  in.image.pop_back();
  EXPECT_NE(check_input(in, task, true)->find("image data"), std::string::npos);
  in = good_input();
  in.state.push_back(1);
  EXPECT_NE(check_input(in, task, true)->find("state has 4 values, expected 3"), std::string::npos);
  in = good_input();
  in.state[1] = NAN;
  EXPECT_NE(check_input(in, task, true)->find("non-finite"), std::string::npos);
  in = good_input();
  in.body_positions.clear();
  EXPECT_NE(check_input(in, task, true)->find("body_positions"), std::string::npos);
  in = good_input();
  in.discount = 2;
  EXPECT_NE(check_input(in, task, true)->find("discount"), std::string::npos);
}

TEST(CheckInput, RewardProblemIgnoresTheFirstReward) {
  auto in = good_input();
  in.reward = NAN;
  EXPECT_TRUE(reward_problem(in));
  in.first = true;
  EXPECT_FALSE(reward_problem(in));
}

TEST(StreamsProblem, NamesAStreamOutsideTheAgentsAndOneGivenTwice) {
  auto at = [](int stream, uint64_t seq) {
    AgentInput in;
    in.stream = stream;
    in.seq = seq;
    return in;
  };
  EXPECT_FALSE(streams_problem({at(0, 1), at(1, 1)}, 2));
  EXPECT_FALSE(streams_problem({}, 1));
  EXPECT_EQ(streams_problem({at(0, 1), at(2, 7)}, 2),
            "observation 7 names stream 2, but the agent has 2");
  EXPECT_EQ(streams_problem({at(-1, 3)}, 2), "observation 3 names stream -1, but the agent has 2");
  EXPECT_EQ(streams_problem({at(1, 1), at(0, 1), at(1, 2)}, 2), "stream 1 given twice");
}

TEST(RankCandidates, RanksByCqAndMarksTheChosen) {
  std::vector<std::vector<Point3>> pts = {
      {{0, 0, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}}, {{0, 0, 2}, {1, 0, 2}}};
  auto out = rank_candidates(pts, {1.0, 3.0, 2.0}, 1);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].rank, 2);
  EXPECT_EQ(out[1].rank, 0);
  EXPECT_EQ(out[2].rank, 1);
  EXPECT_TRUE(out[1].chosen);
  EXPECT_FALSE(out[0].chosen);
  EXPECT_EQ(out[2].points[1][2], 2.0);
  EXPECT_THROW(rank_candidates(pts, {1.0}, 0), std::invalid_argument);
  EXPECT_THROW(rank_candidates(pts, {1.0, 2.0, 3.0}, 3), std::invalid_argument);
}

TEST(RankColour, BestIsGreenWorstIsRed) {
  auto best = rank_colour(0, 3), worst = rank_colour(2, 3);
  EXPECT_GT(best.g, best.r);
  EXPECT_GT(worst.r, worst.g);
  EXPECT_FLOAT_EQ(rank_colour(0, 1).g, 1.f);
}

TEST(IntegrateProbeTracks, StartsAtTheTorsoAndIntegratesVelocity) {
  // Two steps after the start at vx 2 and 4 m/s, dt 0.5 s: x = 10, 11, 13.
  auto tracks =
      integrate_probe_tracks({{{9, 0, 1.2}, {2, 0, 1.1}, {4, 0, 1.0}}}, {10, 0, 1.3}, 0.5);
  ASSERT_EQ(tracks.size(), 1u);
  ASSERT_EQ(tracks[0].size(), 3u);
  EXPECT_DOUBLE_EQ(tracks[0][0][0], 10);
  EXPECT_DOUBLE_EQ(tracks[0][1][0], 11);
  EXPECT_DOUBLE_EQ(tracks[0][2][0], 13);
  EXPECT_DOUBLE_EQ(tracks[0][2][2], 1.0);
}

TEST(ProbeTarget, BackwardDifferenceAlongXAndTheHeightAsItIs) {
  const Point3 before{1.0, 0.2, 1.1}, now{1.5, 0.3, 1.0};
  const auto t = probe_target(now, &before, 0.25);  // 0.5 m in 0.25 s
  EXPECT_DOUBLE_EQ(t[0], 2.0);
  EXPECT_DOUBLE_EQ(t[1], 0.3);
  EXPECT_DOUBLE_EQ(t[2], 1.0);
  EXPECT_DOUBLE_EQ(probe_target(now, nullptr, 0.25)[0], 0.0);  // a segment's start
  // Integrating the targets back gives the positions (the rviz track of a perfect probe).
  const auto track =
      integrate_probe_tracks({{probe_target(before, nullptr, 0.25), t}}, before, 0.25)[0];
  EXPECT_DOUBLE_EQ(track[1][0], now[0]);
}

TEST(BackgroundLearner, RunsExactlyToTheLimit) {
  std::atomic<int> calls{0};
  BackgroundLearner learner([&] { ++calls; }, 1, 0);
  learner.set_limit(5);
  EXPECT_TRUE(learner.wait_for(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(calls.load(), 5);
  EXPECT_EQ(learner.count(), 5);
  learner.set_limit(8);
  EXPECT_TRUE(learner.wait_for(8));
  EXPECT_EQ(calls.load(), 8);
}

TEST(BackgroundLearner, PauseWaitsForTheRunningUpdate) {
  std::atomic<bool> inside{false};
  std::atomic<bool> overlap{false};
  BackgroundLearner learner(
      [&] {
        inside = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        inside = false;
      },
      1, 0);
  learner.set_limit(1000000);
  for (int i = 0; i < 20; ++i) {
    learner.pause();
    const auto before = learner.count();
    if (inside) overlap = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_EQ(learner.count(), before);  // nothing ran while paused
    learner.resume();
  }
  EXPECT_FALSE(overlap.load());
  learner.stop();
}

// An evaluation pauses; a checkpoint saved during it pauses and resumes; learning stays off
// until the evaluation's own resume (async mode: the learner runs free up to an open limit).
TEST(BackgroundLearner, PausesNestASaveInsideAnEvaluationDoesNotRestartLearning) {
  std::atomic<int> calls{0};
  BackgroundLearner learner([&] { ++calls; }, 1, 0);
  learner.set_limit(3);
  ASSERT_TRUE(learner.wait_for(3));
  learner.pause();  // the evaluation
  learner.set_limit(1000);
  learner.pause();  // the save
  learner.resume();
  EXPECT_FALSE(learner.wait_for(1000)) << "a wait on a paused learner ends at once";
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_EQ(calls.load(), 3) << "updates ran after the save, inside the evaluation";
  learner.resume();  // the evaluation ends
  EXPECT_TRUE(learner.wait_for(1000));
  learner.stop();
}

// The user's pause: while held no update starts and a wait ends at once (acting goes on); a
// pause() / resume() pair (an evaluation, a save) in between does not release it; released,
// the learner runs what is owed.
TEST(BackgroundLearner, AHoldStopsUpdatesUntilReleasedWhateverPausesComeBetween) {
  std::atomic<int> calls{0};
  BackgroundLearner learner([&] { ++calls; }, 1, 0);
  learner.set_limit(3);
  ASSERT_TRUE(learner.wait_for(3));
  learner.hold(true);
  EXPECT_TRUE(learner.held());
  learner.set_limit(10);
  EXPECT_FALSE(learner.wait_for(10)) << "a wait on a held learner ends at once";
  learner.pause();
  learner.resume();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_EQ(learner.count(), 3) << "updates ran while held";
  learner.hold(false);
  EXPECT_TRUE(learner.wait_for(10));
  EXPECT_EQ(calls.load(), 10);
  learner.stop();
}

TEST(BackgroundLearner, AFailingUpdateIsReportedAndStops) {
  int calls = 0;
  BackgroundLearner learner(
      [&] {
        if (++calls == 3) throw std::runtime_error("boom");
      },
      1, 10);
  learner.set_limit(20);
  EXPECT_FALSE(learner.wait_for(20));
  ASSERT_TRUE(learner.error());
  EXPECT_NE(learner.error()->find("boom"), std::string::npos);
  EXPECT_EQ(learner.count(), 12);
  learner.reset_count(4);
  EXPECT_FALSE(learner.error());
  EXPECT_EQ(learner.count(), 4);
}

// An update abandoned mid-way (core::UpdateAbandoned: a stop that must not wait for it) is not
// counted and is no error; no other update starts, and a wait for updates ends at once.
TEST(BackgroundLearner, AnAbandonedUpdateEndsTheUpdatesWithoutAnErrorOrACount) {
  std::atomic<bool> abandon{false};
  std::atomic<int> calls{0};
  BackgroundLearner learner(
      [&] {
        ++calls;
        core::AbandonScope scope(&abandon);
        for (int i = 0; i < 2000; ++i) {  // a long update that checks between its parts
          core::throw_if_abandoned();
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
      },
      1, 0);
  learner.set_limit(1000);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto start = std::chrono::steady_clock::now();
  abandon = true;
  EXPECT_FALSE(learner.wait_for(1000));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1))
      << "the wait did not end with the abandoned update (one update takes > 2 s)";
  EXPECT_TRUE(learner.abandoned());
  EXPECT_FALSE(learner.error());
  EXPECT_EQ(learner.count(), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(calls.load(), 1) << "another update started after the abandoned one";
  learner.stop();
}

TEST(TrainingStatsCsv, WritesAHeaderOnceAndOneRowPerRecord) {
  const auto path = std::filesystem::temp_directory_path() / "prospec_agent_stats_test.csv";
  std::filesystem::remove(path);
  {
    TrainingStatsCsv csv(path.string());
    TrainingStatsRecord r;
    r.agent_steps = 12;
    r.candidate_cq = {1.5f, 2.5f};
    csv.write(r);
  }
  {
    TrainingStatsCsv csv(path.string());
    csv.write(TrainingStatsRecord{});
  }
  std::ifstream in(path);
  std::string header, row1, row2, extra;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(header.rfind("sim_time,env_steps,agent_steps", 0), 0u);
  EXPECT_NE(row1.find(",12,"), std::string::npos);
  EXPECT_NE(row1.find("1.5;2.5"), std::string::npos);
  EXPECT_THROW(TrainingStatsCsv("/nonexistent_dir/x.csv"), std::runtime_error);
}

TEST(ProgressReport, AnIntervalWithoutStepsSaysSoInsteadOfAZeroEta) {
  ProgressContext c;
  c.total_env_steps = 500000;
  c.last_return = NAN;
  c.last_eval = NAN;
  const auto line = format_progress({0, 1000, 50}, {10, 1000, 50}, c);
  EXPECT_NE(line.find("no env step in the last 10 s"), std::string::npos) << line;
  EXPECT_EQ(line.find("ETA"), std::string::npos) << line;
  EXPECT_EQ(line.find("0.0 env steps/s"), std::string::npos) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos);
}

// When the runtime says what it is doing, the line says that instead of the guess.
TEST(ProgressReport, AnIntervalWithoutStepsSaysWhatTheRunIsDoingWhenKnown) {
  ProgressContext c;
  c.total_env_steps = 100000;
  c.activity = "evaluating, episode 3 of 10";
  const auto line = format_progress({0, 0, 0}, {10, 0, 0}, c);
  EXPECT_NE(line.find("no env step in the last 10 s: evaluating, episode 3 of 10"),
            std::string::npos)
      << line;
  EXPECT_EQ(line.find("waiting for the simulator"), std::string::npos) << line;
}

TEST(ProgressReport, CountersSetBackByALoadSayWhatHappened) {
  ProgressContext c;
  c.total_env_steps = 500000;
  const auto line = format_progress({0, 9000, 4000}, {10, 4200, 2100}, c);
  EXPECT_NE(line.find("counters set back from 9000 env steps"), std::string::npos) << line;
  EXPECT_EQ(line.find("no env step"), std::string::npos) << line;
  EXPECT_EQ(line.find("ETA"), std::string::npos) << line;
  // The pace spans no load: measured from the first learning interval after it.
  ProgressReporter r(c, {0, 1000, 10});
  r.line({10, 2000, 20});   // learning: 100 env steps/s
  r.line({20, 500, 5});     // loaded: back to 500
  r.line({30, 1500, 505});  // 1000 env steps in the 10 s since the load
  const auto estimate = r.estimate();
  ASSERT_TRUE(estimate.has_value());
  EXPECT_NE(estimate->find("(100.0 env steps/s"), std::string::npos) << *estimate;
  const auto after = r.line({40, 2500, 1005});
  EXPECT_NE(after.find("at the recent pace (100.0 env steps/s over 20 s)"), std::string::npos)
      << after;
}

TEST(ProgressReport, RateOverTheIntervalAndTheEtaAtTheGivenPace) {
  ProgressContext c;
  c.total_env_steps = 500000;
  const auto waiting = format_progress({0, 1000, 50}, {10, 1200, 150}, c);
  EXPECT_NE(waiting.find("env steps 1200/500000"), std::string::npos) << waiting;
  EXPECT_NE(waiting.find("150 updates"), std::string::npos) << waiting;
  EXPECT_NE(waiting.find("20.0 env steps/s | ETA once learning has run a while"), std::string::npos)
      << waiting;
  const auto line = format_progress({0, 1000, 50}, {10, 1200, 150}, c, RecentPace{10.0, 60});
  EXPECT_NE(line.find("20.0 env steps/s | ETA 13h51m at the recent pace (10.0 env steps/s over "
                      "60 s)"),
            std::string::npos)
      << line;
  EXPECT_EQ(format_duration(45), "45 s");
  EXPECT_EQ(format_duration(600), "10 min");
  EXPECT_EQ(format_duration(3 * 86400), "3.0 days");
  EXPECT_EQ(format_duration(NAN), "?");
}

TEST(ProgressReport, OneEtaInTheLineAndTheEstimateFromTheRecentLearningPace) {
  ProgressContext c;
  c.total_env_steps = 500000;
  c.pixels = true;
  c.device = "cpu";
  ProgressReporter r(c, {0, 0, 0});
  const auto random = r.line({10, 1000, 0});  // random steps: fast, no learning: no ETA
  EXPECT_NE(random.find("ETA once learning has run a while"), std::string::npos) << random;
  EXPECT_FALSE(r.estimate());
  r.line({20, 1500, 100});  // learning started inside this interval: not a pace yet
  EXPECT_FALSE(r.estimate());
  const auto first = r.line({30, 1700, 300});  // all learning: 20 env steps/s
  const auto estimate = r.estimate();
  ASSERT_TRUE(estimate);
  EXPECT_NE(estimate->find("20.0 env steps/s, pixels on cpu"), std::string::npos) << *estimate;
  EXPECT_NE(estimate->find("498300 env steps of this run take about 6h55m"), std::string::npos)
      << *estimate;
  EXPECT_NE(first.find("ETA 6h55m at the recent pace (20.0 env steps/s"), std::string::npos)
      << first;
  EXPECT_NE(estimate->find("obs:=state"), std::string::npos) << *estimate;
  EXPECT_NE(estimate->find("device:=cuda"), std::string::npos) << *estimate;
  r.line({40, 1900, 500});
  EXPECT_FALSE(r.estimate()) << "said twice";
  // The pace is the recent one: slower intervals move the ETA once the old ones leave the span.
  double t = 40;
  uint64_t steps = 1900, updates = 500;
  std::string line;
  for (size_t i = 0; i < ProgressReporter::kPaceSamples; ++i) {
    t += 10;
    steps += 50;  // 5 env steps/s
    updates += 25;
    line = r.line({t, steps, updates});
  }
  EXPECT_NE(line.find("at the recent pace (5.0 env steps/s"), std::string::npos) << line;

  c.pixels = false;
  ProgressReporter state(c, {0, 0, 10});
  state.line({10, 400, 200});
  const auto plain = state.estimate();
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->find("obs:=state"), std::string::npos) << *plain;
}

}  // namespace
}  // namespace prospec::agent
