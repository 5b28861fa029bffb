// Two simulator + agent pairs with the same seeds run side by side (agent_reproducible.test,
// namespaces run_a and run_b) in reproducible mode: every action, and so every reward and
// episode return, must be the same in both, whatever the scheduling of their threads and
// processes. The runs are checked to have left the random phase and to have learned (updates)
// and planned, so identical actions are not identical neutral or random actions.
// With ~expect_same false (agent_async_differs.test: the same pairs in asynchronous mode) it is
// the negative control: the learners run free, so the runs must differ somewhere; if they did
// not, the equality above would prove nothing about the reproducible mode.
// With ~sims 2 each agent is fed by two simulators (sim0, sim1: seeds 3 and 4): every stream's
// actions and rewards are compared with the same stream of the other run.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "prospec/Action.h"
#include "prospec/Observation.h"
#include "prospec/TrainingStats.h"

namespace {

struct RunRecorder {
  std::mutex mutex;
  std::map<uint64_t, std::vector<float>> actions;  // by the seq they answer
  std::map<uint64_t, float> rewards;               // by observation seq (not first steps)
  std::vector<double> returns;  // episodes seen whole, from their first observation on
  double episode_return = 0;
  bool seen_first = false;  // a recorder that connects mid-episode sees only its end
  prospec::TrainingStats stats;
  ros::Subscriber action_sub, obs_sub, stats_sub;

  // `sim`: the simulator's name inside the run's namespace `ns`.
  RunRecorder(const std::string& ns, const std::string& sim) {
    ros::NodeHandle nh(ns);
    action_sub = nh.subscribe(sim + "/action", 1000, &RunRecorder::on_action, this);
    obs_sub = nh.subscribe(sim + "/observation", 1000, &RunRecorder::on_observation, this);
    stats_sub = nh.subscribe("prospec/training_stats", 100, &RunRecorder::on_stats, this);
  }
  void on_action(const prospec::Action::ConstPtr& a) {
    std::lock_guard<std::mutex> lock(mutex);
    actions.emplace(a->seq, a->values);  // a re-send of the same seq keeps the first
  }
  void on_observation(const prospec::Observation::ConstPtr& o) {
    std::lock_guard<std::mutex> lock(mutex);
    if (o->first) {
      episode_return = 0;
      seen_first = true;
      return;
    }
    if (!rewards.emplace(o->seq, o->reward).second) return;  // a re-send
    episode_return += o->reward;
    if (o->last && seen_first) returns.push_back(episode_return);
  }
  void on_stats(const prospec::TrainingStats::ConstPtr& s) {
    std::lock_guard<std::mutex> lock(mutex);
    stats = *s;
  }
  size_t episodes() {
    std::lock_guard<std::mutex> lock(mutex);
    return returns.size();
  }
  uint64_t updates() {
    std::lock_guard<std::mutex> lock(mutex);
    return stats.updates;
  }
};

// The actions of run a's stream against run b's same stream: how many were compared, how many
// differed, and whether they were all one action (a neutral or constant policy).
struct Comparison {
  size_t compared = 0, differing = 0;
  bool all_same_action = true;
};

Comparison compare(RunRecorder& a, RunRecorder& b) {
  Comparison c;
  std::vector<float> first_action;
  for (const auto& [seq, action] : a.actions) {
    auto it = b.actions.find(seq);
    if (it == b.actions.end()) continue;  // one run is a step ahead
    ++c.compared;
    if (it->second != action) ++c.differing;
    if (first_action.empty()) first_action = action;
    c.all_same_action = c.all_same_action && action == first_action;
  }
  return c;
}

TEST(AgentOverRos, SameSeedGivesTheSameRun) {
  int sims = 1;
  ros::NodeHandle("~").param("sims", sims, 1);
  std::vector<std::string> names;
  if (sims == 1) {
    names.push_back("mujoco_sim");
  } else {
    for (int i = 0; i < sims; ++i) names.push_back("sim" + std::to_string(i) + "/mujoco_sim");
  }
  std::vector<std::unique_ptr<RunRecorder>> a, b;  // per stream
  for (const auto& name : names) {
    a.push_back(std::make_unique<RunRecorder>("run_a", name));
    b.push_back(std::make_unique<RunRecorder>("run_b", name));
  }
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const auto end = ros::WallTime::now() + ros::WallDuration(240);
  // Until every stream finished an episode seen whole, 500 of its actions can be compared and
  // both learned: in reproducible mode the updates come with the steps; in async mode the
  // learners run at their own pace, which acting may outrun. A slow start (a loaded machine, a
  // first answer after the simulator's republish) only makes this take longer.
  auto done = [&] {
    for (size_t s = 0; s < names.size(); ++s) {
      if (a[s]->episodes() < 1 || b[s]->episodes() < 1) return false;
      std::scoped_lock lock(a[s]->mutex, b[s]->mutex);
      if (compare(*a[s], *b[s]).compared < 500u) return false;
    }
    return a[0]->updates() > 100u && b[0]->updates() > 100u;
  };
  while (ros::ok() && ros::WallTime::now() < end && !done()) ros::WallDuration(0.05).sleep();
  ros::WallDuration(1.0).sleep();  // a few more steps and one more statistics message
  spinner.stop();

  bool expect_same = true;
  ros::NodeHandle("~").param("expect_same", expect_same, true);
  size_t differing = 0, compared = 0;
  for (size_t s = 0; s < names.size(); ++s) {
    const std::string stream = names[s];
    ASSERT_GE(a[s]->episodes(), 1u) << "run_a/" << stream << " did not finish an episode in time";
    ASSERT_GE(b[s]->episodes(), 1u) << "run_b/" << stream << " did not finish an episode in time";
    if (expect_same) {
      EXPECT_EQ(a[s]->returns[0], b[s]->returns[0]) << stream;
    }
    const auto c = compare(*a[s], *b[s]);
    EXPECT_GE(c.compared, 500u) << stream;
    EXPECT_FALSE(c.all_same_action) << stream;
    differing += c.differing;
    compared += c.compared;
    if (!expect_same) continue;
    EXPECT_EQ(c.differing, 0u) << "of " << c.compared << " actions of " << stream;
    size_t rewards_compared = 0;
    for (const auto& [seq, reward] : a[s]->rewards) {
      auto it = b[s]->rewards.find(seq);
      if (it == b[s]->rewards.end()) continue;
      ++rewards_compared;
      EXPECT_EQ(it->second, reward) << stream << " seq " << seq;
    }
    EXPECT_GE(rewards_compared, 500u) << stream;
  }
  EXPECT_GT(a[0]->stats.updates, 100u);  // it learned: the actions came from trained weights
  EXPECT_FALSE(a[0]->stats.candidate_cq.empty());  // and the planner chose them
  if (names.size() > 1) {
    // Two simulators with their own seeds: two different streams, not one stream twice.
    const auto across = compare(*a[0], *a[1]);
    EXPECT_GT(across.differing, 0u);
  }
  if (!expect_same) {
    EXPECT_GT(differing, 0u) << "asynchronous runs took the same " << compared << " actions";
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "agent_reproducible_test_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
