// Two simulator + agent pairs with the same seeds run side by side (agent_reproducible.test,
// namespaces run_a and run_b) in reproducible mode: every action, and so every reward and
// episode return, must be the same in both, whatever the scheduling of their threads and
// processes. The runs are checked to have left the random phase and to have learned (updates)
// and planned, so identical actions are not identical neutral or random actions.
// With ~expect_same false (agent_async_differs.test: the same pairs in asynchronous mode) it is
// the negative control: the learners run free, so the runs must differ somewhere; if they did
// not, the equality above would prove nothing about the reproducible mode.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <map>
#include <mutex>
#include <vector>

#include "prospec/Action.h"
#include "prospec/Observation.h"
#include "prospec/TrainingStats.h"

namespace {

struct RunRecorder {
  std::mutex mutex;
  std::map<uint64_t, std::vector<float>> actions;  // by the seq they answer
  std::map<uint64_t, float> rewards;               // by observation seq (not first steps)
  std::vector<double> returns;                     // finished episodes
  double episode_return = 0;
  prospec::TrainingStats stats;
  ros::Subscriber action_sub, obs_sub, stats_sub;

  explicit RunRecorder(const std::string& ns) {
    ros::NodeHandle nh(ns);
    action_sub = nh.subscribe("mujoco_sim/action", 1000, &RunRecorder::on_action, this);
    obs_sub = nh.subscribe("mujoco_sim/observation", 1000, &RunRecorder::on_observation, this);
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
      return;
    }
    if (!rewards.emplace(o->seq, o->reward).second) return;  // a re-send
    episode_return += o->reward;
    if (o->last) returns.push_back(episode_return);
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

TEST(AgentOverRos, SameSeedGivesTheSameRun) {
  RunRecorder a("run_a"), b("run_b");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const auto end = ros::WallTime::now() + ros::WallDuration(240);
  // Until both finished an episode and learned: in reproducible mode the updates come with the
  // steps; in async mode the learners run at their own pace, which acting may outrun.
  auto done = [&] {
    return a.episodes() >= 1 && b.episodes() >= 1 && a.updates() > 100u && b.updates() > 100u;
  };
  while (ros::ok() && ros::WallTime::now() < end && !done()) ros::WallDuration(0.05).sleep();
  ros::WallDuration(1.0).sleep();  // a few more steps and one more statistics message
  spinner.stop();

  bool expect_same = true;
  ros::NodeHandle("~").param("expect_same", expect_same, true);
  ASSERT_GE(a.episodes(), 1u) << "run_a did not finish an episode in time";
  ASSERT_GE(b.episodes(), 1u) << "run_b did not finish an episode in time";
  if (expect_same) {
    EXPECT_EQ(a.returns[0], b.returns[0]);
  }
  EXPECT_GT(a.stats.updates, 100u);  // it learned: the actions below came from trained weights
  EXPECT_FALSE(a.stats.candidate_cq.empty());  // and the planner chose them

  size_t compared = 0, differing = 0;
  std::vector<float> first_action;
  bool all_same_action = true;
  for (const auto& [seq, action] : a.actions) {
    auto it = b.actions.find(seq);
    if (it == b.actions.end()) continue;  // one run is a step ahead
    ++compared;
    if (it->second != action) ++differing;
    if (first_action.empty()) first_action = action;
    all_same_action = all_same_action && action == first_action;
  }
  EXPECT_GE(compared, 500u);
  EXPECT_FALSE(all_same_action);
  if (!expect_same) {
    EXPECT_GT(differing, 0u) << "asynchronous runs took the same " << compared << " actions";
    return;
  }
  EXPECT_EQ(differing, 0u) << "of " << compared << " actions";
  size_t rewards_compared = 0;
  for (const auto& [seq, reward] : a.rewards) {
    auto it = b.rewards.find(seq);
    if (it == b.rewards.end()) continue;
    ++rewards_compared;
    EXPECT_EQ(it->second, reward) << "seq " << seq;
  }
  EXPECT_GE(rewards_compared, 500u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "agent_reproducible_test_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
