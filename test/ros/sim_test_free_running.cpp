// mujoco_sim free-running (launched by sim_free_running.test): steps on its own at the real
// time factor with the latest action, without waiting for answers.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <deque>

#include "prospec/Action.h"
#include "prospec/Observation.h"

namespace {

std::deque<prospec::Observation::ConstPtr> received;

void on_observation(const prospec::Observation::ConstPtr& obs) { received.push_back(obs); }

void spin_for(double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::WallTime::now() < end && ros::ok()) {
    ros::spinOnce();
    ros::WallDuration(0.001).sleep();
  }
}

TEST(MujocoSimFreeRunning, StepsAtTheRealTimeFactorWithTheLatestAction) {
  ros::NodeHandle nh("mujoco_sim");
  auto sub = nh.subscribe("observation", 1000, &on_observation);
  auto pub = nh.advertise<prospec::Action>("action", 10);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(20);
  while ((received.empty() || pub.getNumSubscribers() == 0) && ros::WallTime::now() < end)
    spin_for(0.05);
  ASSERT_FALSE(received.empty());
  received.clear();

  // No actions sent: it keeps stepping (0.08 s of sim time per agent step, 4x real time).
  const ros::WallTime start = ros::WallTime::now();
  spin_for(2.0);
  const double wall = (ros::WallTime::now() - start).toSec();
  ASSERT_GT(received.size(), 10u);
  const double sim = (received.back()->header.stamp - received.front()->header.stamp).toSec();
  EXPECT_NEAR(sim / wall, 4.0, 1.0);  // the real-time factor (timer jitter on a busy machine)
  for (size_t i = 1; i < received.size(); ++i) {
    EXPECT_EQ(received[i]->seq, received[i - 1]->seq + 1);
    EXPECT_GT(received[i]->header.stamp, received[i - 1]->header.stamp);
  }

  // The latest action drives the cart: full force right, then full force left.
  prospec::Action action;
  action.values = {1.0f};
  action.seq = received.back()->seq;  // any seq is fine in free-running mode
  pub.publish(action);
  spin_for(1.0);
  const float x_right = received.back()->state[0];
  action.values = {-1.0f};
  pub.publish(action);
  spin_for(1.5);
  const float x_left = received.back()->state[0];
  EXPECT_GT(x_right, 0.2f);
  EXPECT_LT(x_left, x_right - 0.2f);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_test_free_running");
  return RUN_ALL_TESTS();
}
