// The prospec_agent ROS node: thin plumbing around agent::AgentRuntime.
//
// Topics (relative names, remap them in the launch file):
//   observation  prospec/Observation (subscribed; queue 100 so lock-step never loses one)
//   action       prospec/Action, seq = the observation answered
// Several simulators (~sims > 1, or a ~simulators list): simulator S's /S/observation and
// /S/action instead, found through its /S/describe service, each its own stream with its own
// episodes. Reproducible mode takes one observation of every stream per round, in stream order,
// and acts on the round in one batched pass; a stream silent for ~stream_timeout s is left out
// of the rounds (the others go on) until it publishes again. Async mode acts on whatever has
// arrived, batched. rviz topics show stream 0.
//   ~imagined_trajectories  visualization_msgs/MarkerArray (DELETEALL, one LINE_STRIP per
//                candidate, t+1 points, coloured by CQ rank, the chosen one thicker in ns "chosen")
//   ~realised_trajectories  visualization_msgs/MarkerArray: once the t steps after a chosen
//                candidate started have been observed, the true probe-body track (ns "realised")
//                beside the imagined one it answers, from the same start (ns "answered")
//   ~training_stats  prospec/TrainingStats (also run_dir/training_stats.csv)
//   ~camera      sensor_msgs/Image through image_transport (raw; ~camera/compressed and the
//                others where their plugins are installed): the observation's image (only while
//                someone listens)
//   /diagnostics the agent's health (agent/agent_health.h: OK, WARN, ERROR and why), for
//                rqt_robot_monitor; ~health_warn_silence / ~health_error_silence set the limits
// Services (private, node name prospec: /prospec/...): save_checkpoint, load_checkpoint,
//   set_planner_params, get_planner_params, pause_learning (std_srvs/SetBool: no updates while
//   true, acting goes on); and dynamic_reconfigure's (rqt_reconfigure, cfg/Agent.cfg):
//   planner_k, planner_t and learning_paused, the same settings as those services, with the
//   same ceilings; a change through either shows in the other.
// Who may publish observations: the node that answered the stream's describe service (found
// from the master's system state), plus the nodes in ~allowed_observation_publishers (node
// names, resolved in the node's namespace; "*" = anyone, e.g. a real robot driver). Others are
// refused by the caller id of the message's connection header with a throttled line naming
// them, and change nothing (no answer, no state, no statistics).
// Threads: observations are handled on the main thread (the acting thread, ros::spin); services
// and timers on a second callback queue with its own spinner, so a service answers while an
// action is being computed; the learner has its own std::thread inside the runtime.
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "prospec/Action.h"
#include "prospec/AgentConfig.h"
#include "prospec/GetPlannerParams.h"
#include "prospec/LoadCheckpoint.h"
#include "prospec/Observation.h"
#include "prospec/SaveCheckpoint.h"
#include "prospec/SetPlannerParams.h"
#include "prospec/agent/agent_health.h"
#include "prospec/agent/agent_runtime.h"
#include "prospec/agent/observation_rounds.h"
#include "prospec/agent/progress_report.h"
#include "prospec/agent/run_dir_lock.h"
#include "prospec/core/config.h"
#include "prospec/ros/agent_conversions.h"
#include "prospec/ros/clocked_diagnostics.h"
#include "prospec/ros/publisher_filter.h"

namespace prospec::ros_bridge {

struct AgentNodeOptions {
  core::Config config;
  agent::RuntimeOptions runtime;
  std::string resume;  // checkpoint directory, "latest" (run_dir/autosave) or ""
  std::string describe_service = "describe_task";
  double describe_timeout = 60;  // s (wall) to wait for the simulator
  double stats_period = 1.0;     // s (wall) between training_stats messages
  // A terminal progress line every train.log_every_episodes training episodes, as prospec_train
  // prints it, and one when none came in this many s (wall).
  double progress_period = 10.0;
  int markers_every = 1;  // publish imagined trajectories every n planner actions
  MarkerStyle markers;
  // At train.total_env_steps: the final evaluation, then the final checkpoint, then shut down.
  bool exit_when_done = true;
  double resend_after = 5.0;  // s (wall) without a new observation: resend the last answer
  std::vector<std::string> allowed_observation_publishers;  // besides the simulator; resolved
  // Simulator node names (e.g. "sim0/mujoco_sim"), one stream each; empty: one stream on the
  // node's own (remapped) observation/action topics and describe_service.
  std::vector<std::string> simulators;
  double stream_timeout = 5.0;     // s (wall): reproducible rounds wait this long for a stream
  agent::HealthThresholds health;  // ~health_warn_silence, ~health_error_silence (s, wall)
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
  // The runtime's abandon flag (AgentRuntime::abandon_flag): a signal handler raises it so that
  // an update of many seconds in flight stops at once, before spin() sees the stop request.
  std::atomic<bool>& abandon_flag() { return runtime_->abandon_flag(); }

 private:
  // One simulator feeding the agent: its topics, who may publish on them and its last answer
  // (the lock-step safety net). Its observations wait for their round in rounds_.
  static constexpr size_t kMaxPending = 100;  // per stream (lock-step sends one or two)
  struct Stream {
    std::string name;  // the simulator ("" : the node's own topics)
    PublisherFilter filter;
    ros::Subscriber sub;
    ros::Publisher action_pub;
    std::optional<prospec::Action> last_answer;  // under answer_mutex_
    ros::WallTime last_answer_time;
    bool resent = false;
  };

  void connect_stream(Stream& stream, int index);
  void on_observation(const ros::MessageEvent<prospec::Observation const>& event, int stream);
  // Acts on the observations waiting when the round is complete (reproducible mode: every
  // present stream's, or the ones there after ~stream_timeout), else on whatever waits.
  void act_when_ready();
  bool act_on_round();  // one round if one is ready (false: none)
  void act_on(const std::vector<int>& streams);
  void answer(int stream, const prospec::Observation& msg, const std::vector<double>& action);
  void neutral_answer(int stream, const prospec::Observation& msg);
  void report_notes(const agent::Decision& d);  // each note under its kind's throttle
  bool on_save(prospec::SaveCheckpoint::Request& req, prospec::SaveCheckpoint::Response& res);
  bool on_load(prospec::LoadCheckpoint::Request& req, prospec::LoadCheckpoint::Response& res);
  bool on_set_planner(prospec::SetPlannerParams::Request& req,
                      prospec::SetPlannerParams::Response& res);
  bool on_get_planner(prospec::GetPlannerParams::Request& req,
                      prospec::GetPlannerParams::Response& res);
  bool on_pause_learning(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void on_reconfigure(prospec::AgentConfig& config, uint32_t level);
  void show_live_settings();  // the runtime's k, t and pause into the reconfigure server
  void on_stats_timer(const ros::WallTimerEvent&);
  void on_diagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);  // agent_health.h
  void on_progress_timer(const ros::WallTimerEvent&);
  void on_resend_timer(const ros::WallTimerEvent&);
  // While an observation is being handled (a reproducible round waits for its updates), ~busy_until
  // says until when (wall seconds, refreshed every 0.5 s): the simulator resends quietly then.
  void on_busy_timer(const ros::WallTimerEvent&);
  void finish_if_done(uint64_t env_steps);
  void progress_if_due();
  void print_progress();         // the progress line now (acting and timer threads)
  void print_progress_locked();  // the same, progress_mutex_ held

  AgentNodeOptions options_;
  ros::NodeHandle nh_, private_nh_, service_nh_;
  ros::CallbackQueue service_queue_;
  // /diagnostics: the agent's health (agent_health.h), updated on the stats timer.
  ClockedDiagnostics diagnostics_;
  std::mutex health_mutex_;
  agent::TrainingStatsRecord last_stats_;    // under health_mutex_
  std::atomic<double> last_observation_{0};  // wall s of the last accepted one; 0: none yet
  core::TaskDescription task_;
  // Declared before runtime_: held until the runtime's last write to the run dir is done.
  std::optional<agent::RunDirLock> run_dir_lock_;
  std::unique_ptr<agent::AgentRuntime> runtime_;
  std::vector<std::unique_ptr<Stream>> streams_;
  // Taken, not yet acted on (the acting thread): a simulator may publish more than one before
  // it is answered (an episode's last observation, then the next one's first), and each must
  // enter its round.
  std::unique_ptr<agent::ObservationRounds<prospec::Observation::ConstPtr>> rounds_;
  ros::Publisher marker_pub_, realised_pub_, stats_pub_;
  image_transport::Publisher camera_pub_;  // raw, and compressed where the plugin is installed
  ros::ServiceServer save_srv_, load_srv_, set_planner_srv_, get_planner_srv_, pause_srv_;
  boost::recursive_mutex reconfigure_mutex_;  // dynamic_reconfigure's, around its config
  std::unique_ptr<dynamic_reconfigure::Server<prospec::AgentConfig>> reconfigure_;
  ros::WallTimer stats_timer_, progress_timer_, resend_timer_, busy_timer_;
  std::atomic<double> busy_since_{0};  // wall time the acting thread entered the runtime; 0: idle
  bool said_busy_ = false;             // ~busy_until was last set to a time ahead
  std::mutex answer_mutex_;  // every stream's last_answer / resent (acting and timer threads)
  int planner_actions_ = 0;
  int realised_tracks_ = 0;
  bool final_evaluation_requested_ = false;  // said once: total_env_steps reached
  bool finished_ = false;
  // The progress line's rate is over the last interval, not since the start: the random-action
  // phase at the start runs far faster than learning and would make the ETA far too short.
  std::unique_ptr<agent::ProgressReporter> progress_;  // under progress_mutex_
  std::mutex progress_mutex_;
  double last_progress_wall_ = 0;      // wall s of the last progress line, under progress_mutex_
  size_t next_progress_episodes_ = 0;  // the next episode count with a line (acting thread)
};

}  // namespace prospec::ros_bridge
