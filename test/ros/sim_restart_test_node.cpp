// Kills the simulator of a running train.launch (sim_restart.test) with SIGKILL in the middle of
// an episode and checks what issue 12 asks of a simulator restart:
//  - roslaunch starts the simulator again (a new process under the same name), and steps go on;
//  - the agent is the same process and keeps its state: its agent step and update counts go on
//    from where they were, never back;
//  - the cut episode leaves no bogus transition: after the restart the agent's step count is the
//    count before the kill plus the new simulator's transitions, exactly (a transition from the
//    dead simulator's last observation to the new one's first would add one to every message),
//    and the cut episode is not counted as a finished one (the episode numbers and returns of
//    the agent's statistics are the real finished episodes', before and after the cut);
//  - the agent said that the simulator restarted.
// Each incarnation of the simulator is told from the other by its seq starting again at 0, and
// each statistics message by its stamp (the observation's sim time) going back.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "prospec/Observation.h"
#include "prospec/TrainingStats.h"
#include "ros_test_helpers.h"

namespace {

constexpr const char* kSim = "/mujoco_sim";
constexpr const char* kAgent = "/prospec";

// What one simulator process published, as far as this node saw it.
struct Incarnation {
  uint64_t first_seen_seq = 0, latest_seq = 0;
  bool seen_any = false;
  uint64_t firsts = 1;  // first observations up to latest_seq (seq 0 is one, seen or not)
  // stamp -> transitions up to that observation (seq + 1 - first observations up to it; exact
  // even if this node connected to a new simulator after its first few observations).
  std::vector<std::pair<double, uint64_t>> transitions_at;
  std::vector<std::pair<double, uint64_t>> finished_at;  // stamp -> finished episodes up to it
  std::vector<std::optional<double>> returns;  // finished episodes; nullopt: not seen from start
  double episode_return = 0;
  bool episode_seen_from_start = false;
  prospec::Observation::ConstPtr latest;

  template <typename T>
  static T count_at(const std::vector<std::pair<double, T>>& at, double stamp) {
    T n = 0;
    for (const auto& [t, c] : at)
      if (t <= stamp) n = c;
    return n;
  }
};

struct Recorder {
  std::mutex mutex;
  std::vector<Incarnation> sims{1};
  std::vector<prospec::TrainingStats::ConstPtr> stats;
  std::vector<size_t> stats_incarnation;  // per stats message, by its stamp going back
  double max_stats_stamp = 0;
  std::vector<std::string> agent_log;

  void on_observation(const ros::MessageEvent<prospec::Observation const>& event) {
    if (event.getPublisherName() != kSim) return;
    const auto msg = event.getConstMessage();
    std::lock_guard<std::mutex> lock(mutex);
    if (sims.back().seen_any && msg->seq == sims.back().latest_seq) return;  // republished
    if (sims.back().seen_any && msg->seq < sims.back().latest_seq) sims.emplace_back();
    Incarnation& s = sims.back();
    const bool consecutive = s.seen_any ? msg->seq == s.latest_seq + 1 : msg->seq == 0;
    if (!s.seen_any) s.first_seen_seq = msg->seq;
    s.seen_any = true;
    s.latest_seq = msg->seq;
    s.latest = msg;
    if (msg->first) {
      if (msg->seq > 0) ++s.firsts;
      s.episode_return = 0;
      s.episode_seen_from_start = true;
    } else {
      s.episode_return += msg->reward;
      if (!consecutive) s.episode_seen_from_start = false;
    }
    const double stamp = msg->header.stamp.toSec();
    s.transitions_at.emplace_back(stamp, msg->seq + 1 - s.firsts);
    if (msg->last) {
      s.returns.push_back(s.episode_seen_from_start ? std::optional<double>(s.episode_return)
                                                    : std::nullopt);
      s.finished_at.emplace_back(stamp, s.returns.size());
    }
  }

  void on_stats(const prospec::TrainingStats::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    const double stamp = msg->header.stamp.toSec();
    size_t incarnation = stats_incarnation.empty() ? 0 : stats_incarnation.back();
    if (!msg->header.stamp.isZero() && stamp < max_stats_stamp) {
      ++incarnation;
      max_stats_stamp = 0;
    }
    max_stats_stamp = std::max(max_stats_stamp, stamp);
    stats.push_back(msg);
    stats_incarnation.push_back(incarnation);
  }

  void on_log(const rosgraph_msgs::Log::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (msg->name == kAgent) agent_log.push_back(msg->msg);
  }

  prospec::TrainingStats::ConstPtr last_stats() {
    std::lock_guard<std::mutex> lock(mutex);
    return stats.empty() ? nullptr : stats.back();
  }
  size_t incarnations() {
    std::lock_guard<std::mutex> lock(mutex);
    return sims.size();
  }
  prospec::Observation::ConstPtr latest_observation() {
    std::lock_guard<std::mutex> lock(mutex);
    return sims.back().latest;
  }
};

Recorder* recorder = nullptr;

uint64_t agent_steps() {
  auto s = recorder->last_stats();
  return s ? s->agent_steps : 0;
}

using prospec::test::node_pid;
using prospec::test::wait_for;

TEST(SimRestart, AgentGoesOnWithoutABogusTransitionWhenTheSimulatorIsKilled) {
  ros::NodeHandle pnh("~");
  int steps_after = 300;
  pnh.param("steps_after_restart", steps_after, steps_after);

  // Learning under way, and the simulator in the middle of an episode (125 steps).
  ASSERT_TRUE(wait_for(
      [] {
        auto s = recorder->last_stats();
        return s && s->agent_steps >= 150 && s->updates > 0;
      },
      90))
      << "the pair does not learn: " << agent_steps() << " agent steps";
  ASSERT_TRUE(wait_for(
      [] {
        auto o = recorder->latest_observation();
        return o && o->step >= 30 && o->step <= 90;
      },
      30))
      << "never mid-episode";
  const int agent_pid = node_pid(kAgent);
  const int sim_pid = node_pid(kSim);
  ASSERT_GT(agent_pid, 0);
  ASSERT_GT(sim_pid, 0);
  const auto cut = recorder->latest_observation();
  ASSERT_EQ(::kill(sim_pid, SIGKILL), 0);
  const auto killed_at = ros::WallTime::now();
  std::printf("killed mujoco_sim (pid %d) at seq %lu, episode step %u\n", sim_pid,
              static_cast<unsigned long>(cut->seq), cut->step);

  ASSERT_TRUE(wait_for([] { return recorder->incarnations() == 2; }, 30))
      << "the simulator did not come back (sim_respawn)";
  uint64_t before = 0;
  {
    std::lock_guard<std::mutex> lock(recorder->mutex);
    for (size_t i = 0; i < recorder->stats.size(); ++i)
      if (recorder->stats_incarnation[i] == 0) before = recorder->stats[i]->agent_steps;
  }
  ASSERT_TRUE(wait_for([&] { return agent_steps() > before; }, 30))
      << "no agent step after the restart";
  const double stalled = (ros::WallTime::now() - killed_at).toSec();
  ASSERT_TRUE(wait_for([&] { return agent_steps() >= before + steps_after; }, 60))
      << "training stopped after the restart at " << agent_steps();
  ros::WallDuration(0.5).sleep();  // the last messages on their way

  EXPECT_EQ(node_pid(kAgent), agent_pid) << "the agent is not the same process";
  const int new_sim_pid = node_pid(kSim);
  EXPECT_GT(new_sim_pid, 0);
  EXPECT_NE(new_sim_pid, sim_pid);

  std::lock_guard<std::mutex> lock(recorder->mutex);
  auto& r = *recorder;
  ASSERT_EQ(r.sims.size(), 2u) << "the simulator restarted more than once";
  const Incarnation &old_sim = r.sims[0], &new_sim = r.sims[1];
  std::printf(
      "agent steps %lu at the cut, first step again after %.1f s, %lu at the end; "
      "finished episodes %zu before, %zu after\n",
      static_cast<unsigned long>(before), stalled,
      static_cast<unsigned long>(r.stats.back()->agent_steps), old_sim.returns.size(),
      new_sim.returns.size());
  ASSERT_FALSE(old_sim.transitions_at.empty());
  // Transitions are counted from seqs, exact as long as no first observation but seq 0's was
  // missed: this node must have seen each simulator from its first episode on.
  EXPECT_LT(old_sim.first_seen_seq, 100u);
  EXPECT_LT(new_sim.first_seen_seq, 100u);
  // The agent took every transition of the first simulator (give or take the last observation,
  // which SIGKILL may have cut between the two subscribers).
  const uint64_t old_transitions = old_sim.transitions_at.back().second;
  EXPECT_NEAR(static_cast<double>(before), static_cast<double>(old_transitions), 1.0);

  std::vector<std::optional<double>> returns = old_sim.returns;
  returns.insert(returns.end(), new_sim.returns.begin(), new_sim.returns.end());
  uint64_t last_steps = 0, last_updates = 0;
  size_t after = 0, exact_after = 0, returns_checked_after = 0;
  for (size_t i = 0; i < r.stats.size(); ++i) {
    const auto& s = *r.stats[i];
    EXPECT_GE(s.agent_steps, last_steps) << "agent steps went back: the agent lost its state";
    EXPECT_GE(s.updates, last_updates) << "updates went back: the agent lost its state";
    last_steps = s.agent_steps;
    last_updates = s.updates;
    if (s.header.stamp.isZero()) continue;
    const double stamp = s.header.stamp.toSec();
    const size_t inc = r.stats_incarnation[i];
    ASSERT_LT(inc, 2u);
    const Incarnation& sim = r.sims[inc];
    const uint64_t steps =
        (inc == 0 ? 0 : before) + Incarnation::count_at(sim.transitions_at, stamp);
    const uint64_t episodes =
        (inc == 0 ? 0 : old_sim.returns.size()) + Incarnation::count_at(sim.finished_at, stamp);
    // The stamp comes with the counters (RunStatistics::set_steps); one step of slack for the
    // test's own record, which may miss the observation SIGKILL cut between subscribers.
    EXPECT_GE(s.agent_steps, steps) << "stats " << i << " at " << stamp;
    EXPECT_LE(s.agent_steps, steps + 1)
        << "stats " << i << " at " << stamp << ": transitions that are not the simulator's";
    EXPECT_GE(s.episode, episodes) << "stats " << i;
    EXPECT_LE(s.episode, episodes + 1) << "stats " << i << ": an episode too many";
    if (s.episode >= 1 && s.episode <= returns.size() && returns[s.episode - 1]) {
      const double real = *returns[s.episode - 1];
      EXPECT_NEAR(s.episode_return, real, 1e-3 * std::max(1.0, std::abs(real)))
          << "episode " << s.episode;
      if (inc == 1 && s.episode > old_sim.returns.size()) ++returns_checked_after;
    }
    if (inc == 1) {
      ++after;
      if (s.agent_steps == steps && s.episode == episodes) ++exact_after;
    }
  }
  // The one-step race is rare; a transition across the cut (or the cut episode counted as
  // finished) would be off by one in every message after the restart.
  EXPECT_GT(after, 10u);
  EXPECT_GE(exact_after * 2, after)
      << exact_after << " of " << after << " statistics after the restart match the simulator";
  EXPECT_GE(new_sim.returns.size(), 2u);
  EXPECT_GT(returns_checked_after, 0u) << "no episode after the restart was checked";

  bool said = false;
  for (const auto& line : r.agent_log)
    said = said || line.find("simulator restarted") != std::string::npos;
  EXPECT_TRUE(said) << "the agent did not say that the simulator restarted";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_restart_test_node");
  ros::NodeHandle nh;
  Recorder r;
  recorder = &r;
  auto obs_sub = nh.subscribe("/mujoco_sim/observation", 10000, &Recorder::on_observation, &r);
  auto stats_sub = nh.subscribe("/prospec/training_stats", 10000, &Recorder::on_stats, &r);
  auto log_sub = nh.subscribe("/rosout", 10000, &Recorder::on_log, &r);
  ros::AsyncSpinner spinner(1);  // one thread: the recorder sees each topic in order
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
