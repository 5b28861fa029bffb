// A learner that diverges while the pair runs over ROS (agent_learner_failure.test: learning
// rates of 1e30): its first non-finite update is refused (core::NonFiniteUpdate), /diagnostics
// turns ERROR with the reason in one line, learning stops, and acting, the autosaves and the
// services go on with the last finite weights; diagnostic_aggregator with prospec's analyzers
// (launch/diagnostics.launch) carries the ERROR up to /prospec/Agent and /prospec on
// /diagnostics_agg, what rqt_robot_monitor shows, and files the simulator under Simulators.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <string>

#include "prospec/SaveCheckpoint.h"
#include "prospec/TrainingStats.h"

namespace {

template <typename Predicate>
bool wait_for(Predicate done, double seconds) {
  const auto end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.05).sleep();
  }
  return done();
}

TEST(AgentLearnerFailure, DivergenceIsAnErrorOnDiagnosticsAndActingGoesOn) {
  std::mutex mutex;
  diagnostic_msgs::DiagnosticStatus agent;
  prospec::TrainingStats stats;
  ros::NodeHandle nh;
  auto diag_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 50, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& status : array->status) {
          if (status.name == "prospec: agent") agent = status;
        }
      });
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> aggregated;  // by path
  auto agg_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics_agg", 50, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& status : array->status) aggregated[status.name] = status;
      });
  auto stats_sub = nh.subscribe<prospec::TrainingStats>(
      "/prospec/training_stats", 50, [&](const prospec::TrainingStats::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        stats = *msg;
      });
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return agent.level == diagnostic_msgs::DiagnosticStatus::ERROR;
      },
      120))
      << "no ERROR on /diagnostics: " << agent.message;
  prospec::TrainingStats at_failure;
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_NE(agent.message.find("learner failed"), std::string::npos) << agent.message;
    EXPECT_NE(agent.message.find("not applied"), std::string::npos) << agent.message;
    EXPECT_EQ(agent.message.find('\n'), std::string::npos) << agent.message;
    at_failure = stats;
  }
  // The aggregator's view of the same failure (its analyzers' paths and groups).
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        // The simulator's first status may come after the agent's ERROR (its updater's own
        // period, in wall time, while the lock-step pair runs far faster than real time).
        const auto it = aggregated.find("/prospec/Agent/prospec: agent");
        return it != aggregated.end() &&
               it->second.level == diagnostic_msgs::DiagnosticStatus::ERROR &&
               aggregated.count("/prospec/Simulators/mujoco_sim: simulator");
      },
      30))
      << "no ERROR for the agent, or no simulator under /prospec/Simulators, on /diagnostics_agg ("
      << aggregated.size() << " statuses)";
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(aggregated["/prospec/Agent"].level, diagnostic_msgs::DiagnosticStatus::ERROR);
    EXPECT_EQ(aggregated["/prospec"].level, diagnostic_msgs::DiagnosticStatus::ERROR);
    EXPECT_FALSE(aggregated.count("/Other/prospec: agent")) << "the agent fell to Other";
  }
  // Acting goes on (the simulator keeps stepping), learning does not.
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return stats.agent_steps >= at_failure.agent_steps + 40;
      },
      60))
      << "acting stopped with the learner";
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_LE(stats.updates, at_failure.updates + 1) << "updates went on after the failure";
  }
  // The services answer; the checkpoint holds the last finite weights (its loads are checked by
  // the core tests: a non-finite update changes no weight).
  auto client = nh.serviceClient<prospec::SaveCheckpoint>("/prospec/save_checkpoint");
  ASSERT_TRUE(client.waitForExistence(ros::Duration(30)));
  prospec::SaveCheckpoint save;
  save.request.path = "";
  save.request.include_replay = false;
  ASSERT_TRUE(client.call(save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  EXPECT_TRUE(std::filesystem::exists(save.response.path + "/state.pt")) << save.response.path;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "agent_learner_failure_test_node");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
