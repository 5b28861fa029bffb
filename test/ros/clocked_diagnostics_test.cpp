// ClockedDiagnostics under /use_sim_time (clocked_diagnostics.test): nothing reaches
// /diagnostics while the clock reads 0, not even diagnostic_updater's "Node starting up", and
// every array after the first /clock carries a stamp, so diagnostic_aggregator has nothing to
// warn about. This node is its own clock.
#include "prospec/ros/clocked_diagnostics.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <rosgraph_msgs/Clock.h>

#include <vector>

namespace prospec::ros_bridge {
namespace {

using diagnostic_msgs::DiagnosticArray;

TEST(ClockedDiagnostics, PublishesNothingBeforeTheClockAndOnlyStampedArraysAfter) {
  ASSERT_TRUE(ros::Time::isSimTime()) << "the test needs /use_sim_time";
  ros::NodeHandle nh, private_nh("~");
  std::vector<DiagnosticArray> seen;
  auto sub = nh.subscribe<DiagnosticArray>(
      "/diagnostics", 100, [&](const DiagnosticArray::ConstPtr& array) { seen.push_back(*array); });
  auto clock = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  int calls = 0;
  ClockedDiagnostics diagnostics(nh, private_nh);
  diagnostics.set_task("test_hardware", "check", [&](auto& status) {
    ++calls;
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "fine");
  });
  // The updater advertises /diagnostics when constructed; wait until this node hears it.
  const auto connect_end = ros::WallTime::now() + ros::WallDuration(10);
  while (sub.getNumPublishers() == 0 && ros::WallTime::now() < connect_end) {
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(sub.getNumPublishers(), 0u) << "never connected to /diagnostics";

  // Two seconds of timer ticks with no clock: nothing.
  for (int i = 0; i < 40; ++i) {
    diagnostics.update();
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_TRUE(ros::Time::now().isZero());
  EXPECT_TRUE(seen.empty()) << seen.size() << " arrays before the clock, the first '"
                            << seen.front().status.at(0).message << "'";
  EXPECT_EQ(calls, 0);

  // The clock runs: statuses follow, each array stamped.
  rosgraph_msgs::Clock tick;
  const auto end = ros::WallTime::now() + ros::WallDuration(10);
  for (double t = 5.0; seen.empty() && ros::WallTime::now() < end; t += 0.5) {
    tick.clock = ros::Time(t);
    clock.publish(tick);
    ros::spinOnce();
    diagnostics.update();
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
  }
  ASSERT_FALSE(seen.empty()) << "nothing on /diagnostics once the clock ran";
  EXPECT_GE(calls, 1);
  for (const auto& array : seen) EXPECT_FALSE(array.header.stamp.isZero());
  const auto& status = seen.back().status.at(0);
  EXPECT_EQ(status.hardware_id, "test_hardware");
  EXPECT_EQ(status.message, "fine");
  EXPECT_NE(status.name.find(": check"), std::string::npos) << status.name;
}

}  // namespace
}  // namespace prospec::ros_bridge

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "clocked_diagnostics_test");
  return RUN_ALL_TESTS();
}
