// The mujoco_sim ROS node: ROS plumbing around prospec::sim::Environment.
//
// Topics (private names unless noted):
//   ~observation  prospec/Observation, one per agent step, latched (a late subscriber in
//                 lock-step still gets the observation it must answer)
//   ~action       prospec/Action (subscribed, TCP_NODELAY)
//   /clock        rosgraph_msgs/Clock from sim time (param publish_clock)
//   joint_states  sensor_msgs/JointState; /tf world -> every body (MuJoCo xpos/xquat),
//                 world -> the URDF's dummy links (its own forward kinematics) and, when
//                 rendering, world -> the camera (MJCF name, MuJoCo convention: x right, y up,
//                 looking along -z). Observation header frame: world (body_positions);
//                 image header frame: the camera.
//   ~instabilities std_msgs/UInt64, latched: episodes ended because MuJoCo went unstable
//   /diagnostics  the simulator's health (sim_health.h: real-time factor, instabilities,
//                 republished observations), for rqt_robot_monitor
// Services: ~reset (prospec/ResetEpisode), ~describe (prospec/DescribeTask).
// Standard topics (~standard_topics, for the observation assembler and any other client that
// does not speak prospec/Observation): ~reward (std_msgs/Float64, each step's reward, published
// before the step's joint_states), ~image (sensor_msgs/Image, rgb8, when rendering; through
// image_transport, so ~image/compressed where that plugin is installed), and when
// free-running ~command (std_msgs/Float64MultiArray, the action applied from the next tick on,
// from ~allowed_action_publishers) and ~reset_trigger (std_srvs/Trigger). ~episode_env_steps
// lengthens the simulator's own time limit (0: the task's) when the client ends the episodes.
// Parameter robot_description: the URDF beside the task's MJCF when there is one
// (models/walker.urdf for the walker tasks; ~urdf overrides), checked with urdfdom first.
// Body frames: with publish_body_tf (the default) the node publishes world -> every body from
// MuJoCo itself, and no robot_state_publisher must run (it would publish the same frames a
// second time). With publish_body_tf false it publishes joint_states (and the camera) only, and
// robot_state_publisher computes the bodies from robot_description (train_walker.launch does
// this); the planar base joints rootx/rootz/rooty are in joint_states, so the URDF tree is whole.
//
// Episode ends: after an observation with last = true the node resets at once and publishes
// the first observation of the next episode; an action answering the last one is ignored.
//
// Who may step it: actions are taken only from the nodes in ~allowed_action_publishers (a list
// or one string of node names, resolved in the node's namespace; "*" = anyone; default
// "prospec", the agent of agent.launch in the same namespace), by the caller id of the message's
// connection header. Others are refused with a throttled line naming them, and change nothing.
// Lock-step recovery: when the latest observation has had no valid answer for ~republish_after
// seconds (wall; 0 = never), it is published again, same seq, until answered: an answer or an
// observation lost on the way, or an agent that restarted, can never stall the pair. The resend
// is a warning only when the agent is not busy with it: while the agent's ~busy_until param (the
// first allowed action publisher's; set by prospec_agent while a round waits for its updates)
// lies ahead, the resend is quiet (a debug line), since a slow update is not a fault.
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <memory>
#include <optional>
#include <string>

#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/Trigger.h>

#include "prospec/Action.h"
#include "prospec/DescribeTask.h"
#include "prospec/Observation.h"
#include "prospec/ResetEpisode.h"
#include "prospec/ros/clocked_diagnostics.h"
#include "prospec/ros/publisher_filter.h"
#include "prospec/ros/sim_health.h"
#include "prospec/ros/sim_lock_step.h"
#include "prospec/sim/environment.h"
#include "prospec/sim/urdf_kinematics.h"

namespace prospec::ros_bridge {

struct SimNodeOptions {
  sim::EnvironmentOptions environment;
  std::string urdf_path;  // empty: no robot_description, tf of the MuJoCo bodies only
  bool lock_step = true;
  double real_time_factor = 1.0;  // free-running only
  bool publish_clock = true;
  bool publish_tf = true;       // tf and joint_states
  bool publish_body_tf = true;  // false: joint_states and the camera only (see above)
  std::string world_frame = "world";
  std::vector<std::string> allowed_action_publishers;  // resolved; "*" = anyone
  double republish_after = 2.0;                        // s (wall), lock-step; 0 = never
  bool standard_topics = false;                        // ~reward, ~image, ~command, ~reset_trigger
};

// Reads the node's private parameters (documented in launch/sim.launch). Throws
// std::invalid_argument naming the bad parameter.
SimNodeOptions read_sim_node_options(const ros::NodeHandle& private_nh);

class MujocoSimNode {
 public:
  // Throws std::invalid_argument / std::runtime_error (bad task, model or URDF, no GL).
  MujocoSimNode(ros::NodeHandle nh, ros::NodeHandle private_nh, SimNodeOptions options);

  // Resets and publishes the first observation; in free-running mode starts the step timer.
  void start();

 private:
  void on_action(const ros::MessageEvent<prospec::Action const>& event);
  void on_command(const ros::MessageEvent<std_msgs::Float64MultiArray const>& event);
  // Whether `values` from `publisher` may be applied; else says why in one throttled line (a
  // stranger, a wrong size, not finite). Out of bounds is applied clipped, with a warning.
  bool take_action(const std::vector<float>& values, const std::string& what,
                   const std::string& publisher);
  bool on_reset_trigger(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  void on_timer(const ros::WallTimerEvent&);
  void on_republish_timer(const ros::WallTimerEvent&);
  bool agent_busy() const;  // the agent's ~busy_until lies ahead
  bool on_reset(prospec::ResetEpisode::Request& req, prospec::ResetEpisode::Response& res);
  bool on_describe(prospec::DescribeTask::Request& req, prospec::DescribeTask::Response& res);

  void step_and_publish(const std::vector<float>& values);
  void reset_and_publish(std::optional<uint64_t> seed);
  std::string reset_for_service(std::optional<uint64_t> seed);  // both reset services' answer
  void publish(sim::TimeStep&& ts);
  void publish_transforms(const ros::Time& stamp);
  void publish_instability_count();
  void on_diagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);  // sim_health.h

  SimNodeOptions options_;
  ros::NodeHandle nh_, private_nh_;
  sim::Environment env_;
  std::optional<sim::UrdfKinematics> urdf_;
  LockStepGate gate_;
  PublisherFilter action_filter_;
  prospec::Observation::ConstPtr latest_observation_;  // lock-step: republished when unanswered
  ros::WallTime latest_published_;
  uint64_t next_seq_ = 0;
  std::vector<float> latest_action_;  // free-running: the action applied at each tick
  std::string camera_frame_;          // MJCF name of the rendering camera (its tf frame)

  ros::Publisher observation_pub_, clock_pub_, joint_state_pub_, instability_pub_;
  ros::Publisher reward_pub_;             // standard topics
  image_transport::Publisher image_pub_;  // raw, and compressed where the plugin is installed
  ros::Subscriber action_sub_, command_sub_;
  ros::ServiceServer reset_srv_, describe_srv_, reset_trigger_srv_;
  ros::WallTimer timer_, republish_timer_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  // /diagnostics over the interval since the last report (the node's one thread).
  ClockedDiagnostics diagnostics_;
  ros::WallTimer diagnostics_timer_;
  ros::WallTime interval_start_;
  double interval_sim_start_ = 0, latest_sim_time_ = 0;
  uint64_t interval_steps_ = 0, interval_republished_ = 0, republished_ = 0;
  uint64_t interval_instabilities_start_ = 0;
};

}  // namespace prospec::ros_bridge
