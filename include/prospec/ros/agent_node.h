// The prospec_agent ROS node: thin plumbing around agent::AgentRuntime.
//
// Topics (relative names, remap them in the launch file):
//   observation  prospec/Observation (subscribed; queue 100 so lock-step never loses one)
//   action       prospec/Action, seq = the observation answered
//   ~imagined_trajectories  visualization_msgs/MarkerArray (DELETEALL, one LINE_STRIP per
//                candidate, t+1 points, coloured by CQ rank, the chosen one thicker in ns "chosen")
//   ~realised_trajectories  visualization_msgs/MarkerArray: once the t steps after a chosen
//                candidate started have been observed, the true probe-body track (ns "realised")
//                beside the imagined one it answers, from the same start (ns "answered")
//   ~training_stats  prospec/TrainingStats (also run_dir/training_stats.csv)
//   ~camera      sensor_msgs/Image: the observation's image (only while someone listens)
// Services (private, node name prospec: /prospec/...): save_checkpoint, load_checkpoint,
//   set_planner_params, get_planner_params.
// Who may publish observations: the node that answered the simulator's describe service (found
// from the master's system state), plus the nodes in ~allowed_observation_publishers (node
// names, resolved in the node's namespace; "*" = anyone, e.g. a real robot driver). Others are
// refused by the caller id of the message's connection header with a throttled line naming
// them, and change nothing (no answer, no state, no statistics).
// Threads: observations are handled on the main thread (the acting thread, ros::spin); services
// and timers on a second callback queue with its own spinner, so a service answers while an
// action is being computed; the learner has its own std::thread inside the runtime.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "prospec/Action.h"
#include "prospec/GetPlannerParams.h"
#include "prospec/LoadCheckpoint.h"
#include "prospec/Observation.h"
#include "prospec/SaveCheckpoint.h"
#include "prospec/SetPlannerParams.h"
#include "prospec/agent/agent_runtime.h"
#include "prospec/agent/progress_report.h"
#include "prospec/core/config.h"
#include "prospec/ros/agent_conversions.h"
#include "prospec/ros/publisher_filter.h"

namespace prospec::ros_bridge {

struct AgentNodeOptions {
  core::Config config;
  agent::RuntimeOptions runtime;
  std::string resume;  // checkpoint directory, "latest" (run_dir/autosave) or ""
  std::string describe_service = "describe_task";
  double describe_timeout = 60;   // s (wall) to wait for the simulator
  double stats_period = 1.0;      // s (wall) between training_stats messages
  double progress_period = 10.0;  // s (wall) between terminal progress lines
  int markers_every = 1;          // publish imagined trajectories every n planner actions
  MarkerStyle markers;
  bool exit_when_done = true;  // shut down after train.total_env_steps (final checkpoint)
  double resend_after = 5.0;   // s (wall) without a new observation: resend the last answer
  std::vector<std::string> allowed_observation_publishers;  // besides the simulator; resolved
};

// Reads the private parameters (documented in config/agent.yaml and launch/agent.launch):
// the core config file and overrides, then node settings. Throws std::invalid_argument or
// core::ConfigError naming the bad parameter.
AgentNodeOptions read_agent_node_options(const ros::NodeHandle& private_nh);

class AgentNode {
 public:
  // Waits for the simulator's describe service, then builds (or resumes) the runtime. Throws on
  // a config that does not fit the task or a resume checkpoint that cannot be loaded.
  AgentNode(ros::NodeHandle nh, ros::NodeHandle private_nh, AgentNodeOptions options);
  ~AgentNode();

  // Spins until roscpp shuts down, training is done (~exit_when_done) or stop_requested()
  // (checked between callbacks, so after the step under way): observations on this thread,
  // services on the second queue. Then stops the runtime (its autosave) while roscpp is still
  // up, so that the last lines reach stdout and /rosout.
  void spin(const std::function<bool()>& stop_requested = {});

 private:
  void on_observation(const ros::MessageEvent<prospec::Observation const>& event);
  void answer(const prospec::Observation& msg, const std::vector<double>& action);
  void neutral_answer(const prospec::Observation& msg);
  void report_note(const std::string& note);
  bool on_save(prospec::SaveCheckpoint::Request& req, prospec::SaveCheckpoint::Response& res);
  bool on_load(prospec::LoadCheckpoint::Request& req, prospec::LoadCheckpoint::Response& res);
  bool on_set_planner(prospec::SetPlannerParams::Request& req,
                      prospec::SetPlannerParams::Response& res);
  bool on_get_planner(prospec::GetPlannerParams::Request& req,
                      prospec::GetPlannerParams::Response& res);
  void on_stats_timer(const ros::WallTimerEvent&);
  void on_progress_timer(const ros::WallTimerEvent&);
  void on_resend_timer(const ros::WallTimerEvent&);
  void finish_if_done(uint64_t env_steps);

  AgentNodeOptions options_;
  ros::NodeHandle nh_, private_nh_, service_nh_;
  ros::CallbackQueue service_queue_;
  agent::TaskDescription task_;
  std::unique_ptr<agent::AgentRuntime> runtime_;
  PublisherFilter observation_filter_;
  ros::Subscriber observation_sub_;
  ros::Publisher action_pub_, marker_pub_, realised_pub_, stats_pub_, camera_pub_;
  ros::ServiceServer save_srv_, load_srv_, set_planner_srv_, get_planner_srv_;
  ros::WallTimer stats_timer_, progress_timer_, resend_timer_;
  std::mutex last_answer_mutex_;
  std::optional<prospec::Action> last_answer_;
  ros::WallTime last_answer_time_;
  bool resent_ = false;
  int planner_actions_ = 0;
  int realised_tracks_ = 0;
  bool finished_ = false;
  // The progress line's rate is over the last interval, not since the start: the random-action
  // phase at the start runs far faster than learning and would make the ETA far too short.
  std::unique_ptr<agent::ProgressReporter> progress_;
};

}  // namespace prospec::ros_bridge
