// observation_assembler through its real interfaces, the test node playing the robot: a bgr8
// camera and joint states paired by stamp, a reward topic, a reset service, a command topic.
// Checks the describe answer, pairing and conversion (size, channel order, cos/sin of an angle
// joint), each step's reward, the time limit and reset, stale and undecodable samples (dropped,
// one line on /rosout, nothing else changes), a silent topic named on /rosout, and the action
// relay (clipped, only answers to the episode under way).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <cmath>
#include <deque>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "prospec/Action.h"
#include "prospec/DescribeTask.h"
#include "prospec/Observation.h"
#include "ros_test_helpers.h"

namespace {

using prospec::test::wait_for;

class AssemblerTest : public testing::Test {
 protected:
  void SetUp() override {
    image_pub_ = nh_.advertise<sensor_msgs::Image>("camera/image_raw", 10);
    joints_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    reward_pub_ = nh_.advertise<std_msgs::Float64>("reward", 10);
    action_pub_ = nh_.advertise<prospec::Action>("observation_assembler/action", 10);
    obs_sub_ = nh_.subscribe<prospec::Observation>("observation_assembler/observation", 100,
                                                   [this](const prospec::Observation::ConstPtr& o) {
                                                     std::lock_guard<std::mutex> lock(mutex_);
                                                     observations_.push_back(*o);
                                                   });
    command_sub_ = nh_.subscribe<std_msgs::Float64MultiArray>(
        "command", 10, [this](const std_msgs::Float64MultiArray::ConstPtr& c) {
          std::lock_guard<std::mutex> lock(mutex_);
          commands_.push_back(c->data);
        });
    rosout_sub_ = nh_.subscribe<rosgraph_msgs::Log>(
        "/rosout", 100, [this](const rosgraph_msgs::Log::ConstPtr& l) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (l->name == "/observation_assembler") log_.push_back({ros::WallTime::now(), l->msg});
        });
    reset_srv_ = nh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "reset_robot", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          ++resets_;
          res.success = true;
          return true;
        });
    spinner_.start();
    ASSERT_TRUE(ros::service::waitForService("observation_assembler/describe", 30000));
    ASSERT_TRUE(wait_for(
        [&] {
          return image_pub_.getNumSubscribers() > 0 && joints_pub_.getNumSubscribers() > 0 &&
                 reward_pub_.getNumSubscribers() > 0 && action_pub_.getNumSubscribers() > 0 &&
                 obs_sub_.getNumPublishers() > 0 && command_sub_.getNumPublishers() > 0 &&
                 rosout_sub_.getNumPublishers() > 0;
        },
        30));
    ros::WallDuration(0.5).sleep();  // rosout's own connection to the assembler
  }

  // One camera frame (160 x 120 bgr8: blue left half, red right half) and joint state, same stamp.
  void publish_sample(double cart, double angle, ros::Time stamp = ros::Time::now(),
                      const std::string& encoding = "bgr8") {
    sensor_msgs::Image image;
    image.header.stamp = stamp;
    image.width = 160;
    image.height = 120;
    image.encoding = encoding;
    image.step = 160 * 3;
    image.data.resize(image.step * image.height);
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 160; ++x) {
        uint8_t* p = &image.data[y * image.step + x * 3];
        p[0] = x < 80 ? 255 : 0;  // b
        p[1] = 0;
        p[2] = x < 80 ? 0 : 255;  // r
      }
    sensor_msgs::JointState joints;
    joints.header.stamp = stamp;
    joints.name = {"hinge", "cart"};  // another order than ~joint_names
    joints.position = {angle, cart};
    joints.velocity = {0.5, -0.25};
    image_pub_.publish(image);
    joints_pub_.publish(joints);
  }
  void publish_reward(double r) {
    std_msgs::Float64 m;
    m.data = r;
    reward_pub_.publish(m);
  }
  size_t observations() {
    std::lock_guard<std::mutex> lock(mutex_);
    return observations_.size();
  }
  prospec::Observation observation(size_t i) {
    std::lock_guard<std::mutex> lock(mutex_);
    return observations_.at(i);
  }
  // A line of the assembler's containing `part` reached /rosout after `since`.
  bool logged(const std::string& part, ros::WallTime since = ros::WallTime()) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [when, line] : log_)
      if (when >= since && line.find(part) != std::string::npos) return true;
    return false;
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{2};
  ros::Publisher image_pub_, joints_pub_, reward_pub_, action_pub_;
  ros::Subscriber obs_sub_, command_sub_, rosout_sub_;
  ros::ServiceServer reset_srv_;
  std::mutex mutex_;
  std::deque<prospec::Observation> observations_;
  std::vector<std::vector<double>> commands_;
  std::vector<std::pair<ros::WallTime, std::string>> log_;
  std::atomic<int> resets_{0};
};

TEST_F(AssemblerTest, ARobotsTopicsBecomeTheAgentsObservationsAndItsActionsTheRobotsCommands) {
  prospec::DescribeTask describe;
  ASSERT_TRUE(ros::service::call("observation_assembler/describe", describe));
  EXPECT_EQ(describe.response.task, "cartpole_swingup");
  EXPECT_EQ(describe.response.image_width, 84u);
  EXPECT_EQ(describe.response.image_height, 84u);
  EXPECT_EQ(describe.response.state_dim, 5u);  // cart, cos, sin, two velocities
  EXPECT_EQ(describe.response.action_dim, 1u);
  EXPECT_FALSE(describe.response.lock_step);
  EXPECT_EQ(describe.response.episode_length, 2u);

  // A stale pair (stamped 5 s ago; a later stale one would be older than the pair before it,
  // which the approximate-time policy drops itself): refused with a line, nothing sent.
  publish_sample(0.7, 0.0, ros::Time::now() - ros::Duration(5.0));
  ASSERT_TRUE(wait_for([&] { return logged("stale sample"); }, 10));
  EXPECT_EQ(observations(), 0u);

  // First observation: paired, converted, resized.
  publish_sample(0.5, M_PI / 2);
  ASSERT_TRUE(wait_for([&] { return observations() == 1; }, 10));
  auto o = observation(0);
  EXPECT_TRUE(o.first);
  EXPECT_EQ(o.seq, 0u);
  ASSERT_EQ(o.state.size(), 5u);
  EXPECT_FLOAT_EQ(o.state[0], 0.5f);
  EXPECT_NEAR(o.state[1], 0.0f, 1e-6);  // cos(pi/2)
  EXPECT_NEAR(o.state[2], 1.0f, 1e-6);  // sin(pi/2)
  EXPECT_FLOAT_EQ(o.state[3], -0.25f);  // cart velocity
  EXPECT_FLOAT_EQ(o.state[4], 0.5f);
  ASSERT_EQ(o.image.encoding, "rgb8");
  ASSERT_EQ(o.image.width, 84u);
  ASSERT_EQ(o.image.data.size(), 84u * 84u * 3u);
  const uint8_t* left = &o.image.data[(42 * 84 + 10) * 3];
  const uint8_t* right = &o.image.data[(42 * 84 + 74) * 3];
  EXPECT_EQ(left[2], 255) << "blue stays blue (bgr8 -> rgb8)";
  EXPECT_EQ(left[0], 0);
  EXPECT_EQ(right[0], 255) << "red stays red";

  // The agent's answer goes to the robot, clipped; a stranger's seq (future) does not.
  prospec::Action a;
  a.seq = 7;
  a.values = {0.3f};
  action_pub_.publish(a);
  a.seq = 0;
  a.values = {3.0f};
  action_pub_.publish(a);
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> l(mutex_);
        return !commands_.empty();
      },
      10));
  ros::WallDuration(0.3).sleep();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSERT_EQ(commands_.size(), 1u) << "the action for an unsent seq went out";
    EXPECT_DOUBLE_EQ(commands_[0].at(0), 1.0) << "clipped to ~action_high";
  }

  // A step waits for its reward, whichever comes first.
  publish_sample(0.6, 0.0);
  ros::WallDuration(0.2).sleep();
  EXPECT_EQ(observations(), 1u) << "went out without its reward";
  publish_reward(0.75);
  ASSERT_TRUE(wait_for([&] { return observations() == 2; }, 10));
  EXPECT_FLOAT_EQ(observation(1).reward, 0.75f);
  EXPECT_EQ(observation(1).step, 1u);

  // An undecodable camera frame: dropped with a line, nothing else.
  publish_reward(0.5);
  ros::WallDuration(0.1).sleep();
  publish_sample(0.7, 0.0, ros::Time::now(), "16UC1");
  ASSERT_TRUE(wait_for([&] { return logged("16UC1"); }, 10));
  EXPECT_EQ(observations(), 2u);

  // The second action ends the episode (~episode_steps 2): the robot is reset, and the next
  // sample starts episode 1; the reward waiting from before goes with the last step.
  publish_sample(0.8, 0.0);
  ASSERT_TRUE(wait_for([&] { return observations() == 3; }, 10));
  o = observation(2);
  EXPECT_TRUE(o.last);
  EXPECT_FALSE(o.terminal);
  EXPECT_FLOAT_EQ(o.reward, 0.5f);
  ASSERT_TRUE(wait_for([&] { return resets_ == 1; }, 10));
  a.seq = 2;  // answers the last observation: not sent
  action_pub_.publish(a);
  ros::WallDuration(0.4).sleep();  // past ~reset_settle
  publish_sample(0.0, 0.0);
  ASSERT_TRUE(wait_for([&] { return observations() == 4; }, 10));
  o = observation(3);
  EXPECT_TRUE(o.first);
  EXPECT_EQ(o.episode, 1u);
  EXPECT_EQ(o.seq, 3u);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(commands_.size(), 1u) << "an answer to the last observation went out";
  }

  // A reward topic that falls silent is named once ~input_timeout (1 s) passes, and said
  // again when it delivers.
  const auto silent_from = ros::WallTime::now();
  ASSERT_TRUE(wait_for([&] { return logged("no message on /reward", silent_from); }, 10));
  publish_reward(0.0);
  ASSERT_TRUE(wait_for([&] { return logged("/reward delivers again", silent_from); }, 10));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "assembler_test");
  return RUN_ALL_TESTS();
}
