// observation_assembler's other inputs and outputs, the test node playing the robot: a
// std_msgs/Float64MultiArray state (no camera: each message is a sample), a std_msgs/Bool
// episode end, no reward topic (every reward 0), no reset service, and the action going out as a
// one-point trajectory_msgs/JointTrajectory. Wrong-size and non-finite states are dropped with a
// line and change nothing.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64MultiArray.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <cmath>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "prospec/Action.h"
#include "prospec/Observation.h"
#include "ros_test_helpers.h"

namespace {

using prospec::test::wait_for;

TEST(AssemblerArrayTest, StateArraysEpisodeEndsAndTrajectoryCommands) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::deque<prospec::Observation> observations;
  std::vector<trajectory_msgs::JointTrajectory> trajectories;
  std::vector<std::string> log;
  auto state_pub = nh.advertise<std_msgs::Float64MultiArray>("state", 10);
  auto end_pub = nh.advertise<std_msgs::Bool>("episode_end", 10);
  auto action_pub = nh.advertise<prospec::Action>("observation_assembler/action", 10);
  auto obs_sub = nh.subscribe<prospec::Observation>("observation_assembler/observation", 100,
                                                    [&](const prospec::Observation::ConstPtr& o) {
                                                      std::lock_guard<std::mutex> lock(mutex);
                                                      observations.push_back(*o);
                                                    });
  auto traj_sub = nh.subscribe<trajectory_msgs::JointTrajectory>(
      "arm_controller/command", 10, [&](const trajectory_msgs::JointTrajectory::ConstPtr& t) {
        std::lock_guard<std::mutex> lock(mutex);
        trajectories.push_back(*t);
      });
  auto log_sub =
      nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::Log::ConstPtr& l) {
        std::lock_guard<std::mutex> lock(mutex);
        if (l->name == "/observation_assembler") log.push_back(l->msg);
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ASSERT_TRUE(wait_for(
      [&] {
        return state_pub.getNumSubscribers() > 0 && end_pub.getNumSubscribers() > 0 &&
               action_pub.getNumSubscribers() > 0 && obs_sub.getNumPublishers() > 0 &&
               traj_sub.getNumPublishers() > 0 && log_sub.getNumPublishers() > 0;
      },
      30));
  ros::WallDuration(0.5).sleep();
  const auto count = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return observations.size();
  };
  const auto at = [&](size_t i) {
    std::lock_guard<std::mutex> lock(mutex);
    return observations.at(i);
  };
  const auto logged = [&](const std::string& part) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& line : log)
      if (line.find(part) != std::string::npos) return true;
    return false;
  };
  const auto publish_state = [&](std::vector<double> v) {
    std_msgs::Float64MultiArray m;
    m.data = std::move(v);
    state_pub.publish(m);
  };

  publish_state({1, 2, 3});
  ASSERT_TRUE(wait_for([&] { return count() == 1; }, 10));
  EXPECT_TRUE(at(0).first);
  EXPECT_EQ(at(0).state, (std::vector<float>{1, 2, 3}));
  EXPECT_TRUE(at(0).image.data.empty());

  // Bad states: a line each (one kind of line at most every 2 s), nothing sent.
  publish_state({1, 2});
  ASSERT_TRUE(wait_for([&] { return logged("state has 2 values"); }, 10));
  ros::WallDuration(2.1).sleep();  // past the throttle
  publish_state({1, NAN, 3});
  ASSERT_TRUE(wait_for([&] { return logged("non-finite"); }, 10));
  EXPECT_EQ(count(), 1u);

  // No reward topic: a step goes out at once, reward 0.
  publish_state({4, 5, 6});
  ASSERT_TRUE(wait_for([&] { return count() == 2; }, 10));
  EXPECT_FLOAT_EQ(at(1).reward, 0.0f);
  EXPECT_EQ(at(1).step, 1u);

  // The answer to seq 1 goes out as a trajectory for the named joints, clipped.
  prospec::Action a;
  a.seq = 1;
  a.values = {0.5f, -7.0f};
  action_pub.publish(a);
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> l(mutex);
        return !trajectories.empty();
      },
      10));
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto& t = trajectories.at(0);
    EXPECT_EQ(t.joint_names, (std::vector<std::string>{"shoulder", "elbow"}));
    ASSERT_EQ(t.points.size(), 1u);
    EXPECT_EQ(t.points[0].positions, (std::vector<double>{0.5, -2.0}));
    EXPECT_NEAR(t.points[0].time_from_start.toSec(), 0.2, 1e-9);
  }

  // The robot's episode end: the next observation is last and terminal, the one after first.
  std_msgs::Bool end;
  end.data = true;
  end_pub.publish(end);
  ros::WallDuration(0.3).sleep();
  publish_state({7, 8, 9});
  ASSERT_TRUE(wait_for([&] { return count() == 3; }, 10));
  EXPECT_TRUE(at(2).last);
  EXPECT_TRUE(at(2).terminal);
  EXPECT_FLOAT_EQ(at(2).discount, 0.0f);
  ros::WallDuration(0.1).sleep();  // one sample per ~control_timestep (0.05 s) at most
  publish_state({0, 0, 0});
  ASSERT_TRUE(wait_for([&] { return count() == 4; }, 10));
  EXPECT_TRUE(at(3).first);
  EXPECT_EQ(at(3).episode, 1u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "assembler_array_test");
  return RUN_ALL_TESTS();
}
