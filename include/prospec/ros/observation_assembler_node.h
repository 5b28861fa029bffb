// The observation_assembler ROS node: the agent on a robot's (or any simulator's) standard
// topics. Thin plumbing around agent::ObservationAssembler (the rules: seq, episodes, rewards,
// resets) and agent::convert_image (encodings, resizing).
//
// Subscribed (names are parameters, "" = not used; remap or set them in launch/robot.launch):
//   ~image_topic        sensor_msgs/Image (rgb8, bgr8, rgba8, bgra8, mono8), resized to
//                       ~image_width x ~image_height
//   ~state_topic        sensor_msgs/JointState (~state_type joint_state: the positions of
//                       ~joint_names, cos and sin for those in ~angle_joints, then their
//                       velocities) or std_msgs/Float64MultiArray (float64_multi_array:
//                       ~state_dim values)
//   ~reward_topic       std_msgs/Float64, one per step (see observation_assembler.h)
//   ~episode_end_topic  std_msgs/Bool: the episode ends at the next observation (data: terminal)
// A camera and a JointState are paired by message_filters' approximate-time policy (stamps
// within ~sync_tolerance s; ~sync_min_interval, the shortest interval between two messages of
// one topic, lets a pair go out without waiting for the next message); a Float64MultiArray has no
// stamp, so with a camera the latest one, if it arrived within ~sync_tolerance s (wall) of the
// image, goes with it. Without a camera, each state message is a sample. Published: ~observation
// (prospec/Observation, seq numbers the agent follows in async mode),
//   ~command_topic (std_msgs/Float64MultiArray) and ~trajectory_topic
//   (trajectory_msgs/JointTrajectory: one point, ~command_joint_names, positions = the action,
//   time_from_start ~trajectory_time_from_start): each action of the agent, clipped to
//   ~action_low / ~action_high. Subscribed ~action (prospec/Action) from
//   ~allowed_action_publishers only (default: the agent "prospec" in the node's namespace).
// Service ~describe (prospec/DescribeTask) from the parameters, lock_step false.
// Rate: one sample per ~sample_period s (default ~control_timestep; 0: every sample), so a
// 500 Hz joint-state topic still gives one observation per control step.
// Episodes: ~episode_steps actions (0: no time limit) and/or ~episode_end_topic; after each
// last observation the node calls ~reset_service (std_srvs/Trigger; "" = none) and drops the
// samples until ~reset_settle s after it returned.
// Errors are one throttled line each and change nothing: a sample that cannot be converted, is
// stale (~max_sample_age s behind ROS time) or has the wrong size; an input silent for
// ~input_timeout s (named); a reward that never came (~reward_timeout s: reward 0); an action of
// the wrong size or from a stranger.
#pragma once

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Float64MultiArray.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "prospec/Action.h"
#include "prospec/DescribeTask.h"
#include "prospec/agent/observation_assembler.h"
#include "prospec/core/task_description.h"
#include "prospec/ros/publisher_filter.h"

namespace prospec::ros_bridge {

struct AssemblerNodeOptions {
  core::TaskDescription task;  // what ~describe answers
  agent::AssemblerOptions assembler;
  std::string image_topic, state_topic, reward_topic, episode_end_topic;
  bool joint_state = true;  // ~state_type: joint_state, else float64_multi_array
  std::vector<std::string> joint_names, angle_joints;
  bool joint_velocities = true;
  std::string reset_service, command_topic, trajectory_topic;
  std::vector<std::string> command_joint_names;
  double trajectory_time_from_start = 0.1;  // s
  double sync_tolerance = 0.02;             // s
  double sync_min_interval = 0;             // s between two messages of one topic, at least
  double input_timeout = 2.0;               // s (wall)
  double reset_timeout = 10.0;              // s (wall) for the reset service to answer
  std::vector<std::string> allowed_action_publishers;  // resolved; "*" = anyone
};

// Reads the private parameters (documented in launch/robot.launch). Throws
// std::invalid_argument naming the bad parameter.
AssemblerNodeOptions read_assembler_node_options(const ros::NodeHandle& private_nh);

// The state vector of a JointState: positions of `names` (cos, sin for `angles`), then their
// velocities if `velocities`. Returns the one-line reason when a joint or a velocity is missing.
std::optional<std::string> joint_state_vector(const sensor_msgs::JointState& msg,
                                              const std::vector<std::string>& names,
                                              const std::vector<std::string>& angles,
                                              bool velocities, std::vector<float>* out);
int joint_state_dim(const std::vector<std::string>& names, const std::vector<std::string>& angles,
                    bool velocities);

class ObservationAssemblerNode {
 public:
  ObservationAssemblerNode(ros::NodeHandle nh, ros::NodeHandle private_nh,
                           AssemblerNodeOptions options);
  ~ObservationAssemblerNode();

 private:
  using SyncPolicy =
      message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::JointState>;

  // One input topic: when it last delivered (wall), for the silence check.
  struct Input {
    std::string topic;
    ros::WallTime last;
    bool said_silent = false;
  };

  void on_image_and_joints(const sensor_msgs::ImageConstPtr& image,
                           const sensor_msgs::JointStateConstPtr& joints);
  void on_image(const sensor_msgs::ImageConstPtr& image);
  void on_joints(const sensor_msgs::JointStateConstPtr& joints);
  void on_array(const std_msgs::Float64MultiArrayConstPtr& array);
  void on_reward(const std_msgs::Float64ConstPtr& reward);
  void on_episode_end(const std_msgs::BoolConstPtr& end);
  void on_action(const ros::MessageEvent<prospec::Action const>& event);
  bool on_describe(prospec::DescribeTask::Request&, prospec::DescribeTask::Response& res);
  void on_timer(const ros::WallTimerEvent&);

  // Converts the image into `sample` ("" or why not).
  std::string add_image(const sensor_msgs::Image& image, agent::AssemblerSample* sample);
  void offer(agent::AssemblerSample sample, const ros::Time& stamp);  // under mutex_
  void publish_ready();                                               // under mutex_
  void reset_robot();                                                 // its own thread
  void heard(Input& input);

  AssemblerNodeOptions options_;
  ros::NodeHandle nh_, private_nh_;
  std::mutex mutex_;  // the assembler and the inputs (callbacks and the reset thread)
  agent::ObservationAssembler assembler_;
  PublisherFilter action_filter_;
  std::vector<Input> inputs_;
  Input *image_input_ = nullptr, *state_input_ = nullptr, *reward_input_ = nullptr;
  std::optional<std::pair<std::vector<float>, ros::WallTime>> latest_array_;  // with a camera

  std::unique_ptr<message_filters::Subscriber<sensor_msgs::Image>> image_filter_;
  std::unique_ptr<message_filters::Subscriber<sensor_msgs::JointState>> joints_filter_;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync_;
  ros::Subscriber image_sub_, state_sub_, reward_sub_, end_sub_, action_sub_;
  ros::Publisher observation_pub_, command_pub_, trajectory_pub_;
  ros::ServiceServer describe_srv_;
  ros::WallTimer timer_;
  std::thread reset_thread_;
};

}  // namespace prospec::ros_bridge
