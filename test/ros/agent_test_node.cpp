// Drives a running simulator + prospec_agent (agent_node.test) over ROS: the agent steps the
// simulator, answers every service with good and bad arguments correctly (and their effect
// shows), publishes k strips of t+1 points after set_planner_params, refuses bad observations
// with a log message and goes on running.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <std_srvs/SetBool.h>
#include <visualization_msgs/MarkerArray.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <regex>
#include <tuple>

#include "prospec/GetPlannerParams.h"
#include "prospec/LoadCheckpoint.h"
#include "prospec/Observation.h"
#include "prospec/SaveCheckpoint.h"
#include "prospec/SetPlannerParams.h"
#include "prospec/TrainingStats.h"

namespace {

// The agent's run directory: a new one per launch (agent_node.test), so nothing a previous run
// left there can pass a check.
std::string run_dir() {
  std::string dir;
  if (!ros::param::get("/prospec/run_dir", dir)) ADD_FAILURE() << "no /prospec/run_dir";
  return dir;
}

class AgentClient {
 public:
  AgentClient() : nh_("prospec") {
    stats_sub_ = nh_.subscribe("training_stats", 100, &AgentClient::on_stats, this);
    marker_sub_ = nh_.subscribe("imagined_trajectories", 10, &AgentClient::on_markers, this);
    log_sub_ = ros::NodeHandle().subscribe("/rosout", 1000, &AgentClient::on_log, this);
    bogus_pub_ = ros::NodeHandle().advertise<prospec::Observation>("/mujoco_sim/observation", 10);
  }

  prospec::TrainingStats latest_stats() {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }

  uint64_t agent_steps() { return latest_stats().agent_steps; }

  // Waits until the agent has taken `steps` agent steps (seen in training_stats).
  bool wait_for_steps(uint64_t steps, double seconds) {
    return wait([&] { return agent_steps() >= steps; }, seconds);
  }

  template <typename Predicate>
  bool wait(Predicate done, double seconds) {
    const auto end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      if (done()) return true;
      ros::WallDuration(0.02).sleep();
    }
    return done();
  }

  visualization_msgs::MarkerArray::ConstPtr next_markers(double seconds) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      markers_.reset();
    }
    wait(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          return markers_ != nullptr;
        },
        seconds);
    std::lock_guard<std::mutex> lock(mutex_);
    return markers_;
  }

  bool logged(const std::string& needle) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& line : log_) {
      if (line.find(needle) != std::string::npos) return true;
    }
    return false;
  }

  template <typename Service>
  Service call(const std::string& name, Service srv) {
    auto client = nh_.serviceClient<Service>(name);
    EXPECT_TRUE(client.waitForExistence(ros::Duration(30))) << name;
    EXPECT_TRUE(client.call(srv)) << name;
    return srv;
  }

  ros::Publisher bogus_pub_;

 private:
  void on_stats(const prospec::TrainingStats::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_ = *msg;
  }
  void on_markers(const visualization_msgs::MarkerArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    markers_ = msg;
  }
  void on_log(const rosgraph_msgs::Log::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (msg->name == "/prospec") log_.push_back(msg->msg);
  }

  ros::NodeHandle nh_;
  ros::Subscriber stats_sub_, marker_sub_, log_sub_;
  std::mutex mutex_;
  prospec::TrainingStats stats_;
  visualization_msgs::MarkerArray::ConstPtr markers_;
  std::vector<std::string> log_;
};

AgentClient* client = nullptr;

TEST(AgentNode, StepsTheSimulatorAndLearns) {
  ASSERT_TRUE(client->wait_for_steps(300, 90)) << "agent steps: " << client->agent_steps();
  const auto stats = client->latest_stats();
  EXPECT_GT(stats.updates, 0u);
  EXPECT_EQ(stats.env_steps, 2 * stats.agent_steps);
  EXPECT_TRUE(std::isfinite(stats.critic_loss));
  EXPECT_EQ(stats.candidate_cq.size(), 3u);  // k of the test config
  EXPECT_TRUE(std::filesystem::exists(run_dir() + "/training_stats.csv"));
  EXPECT_TRUE(std::filesystem::exists(run_dir() + "/autosave/state.pt"));
}

// /diagnostics (rqt_robot_monitor): the agent and the simulator each report a status; while the
// pair learns neither is an error. (Each level's cause: test_agent_health.cpp, sim_health_test.)
TEST(AgentNode, AgentAndSimulatorReportTheirHealthOnDiagnostics) {
  std::mutex mutex;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> seen;
  auto sub = ros::NodeHandle().subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 50, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& status : array->status) seen[status.name] = status;
      });
  ASSERT_TRUE(client->wait(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return seen.count("prospec: agent") && seen.count("mujoco_sim: simulator");
      },
      30));
  std::lock_guard<std::mutex> lock(mutex);
  const auto& agent = seen["prospec: agent"];
  EXPECT_NE(agent.level, diagnostic_msgs::DiagnosticStatus::ERROR) << agent.message;
  EXPECT_EQ(agent.hardware_id, "walker_walk");
  bool has_updates = false;
  for (const auto& kv : agent.values) has_updates |= kv.key == "updates per second";
  EXPECT_TRUE(has_updates);
  const auto& sim = seen["mujoco_sim: simulator"];
  EXPECT_NE(sim.level, diagnostic_msgs::DiagnosticStatus::ERROR) << sim.message;
  bool has_rate = false;
  for (const auto& kv : sim.values) has_rate |= kv.key == "real-time factor";
  EXPECT_TRUE(has_rate);
}

// pause_learning: no updates while paused, acting goes on, rqt_reconfigure and /diagnostics say
// so; resumed, the updates go on.
TEST(AgentNode, LearningPausesAndResumesWhileActingGoesOn) {
  std_srvs::SetBool pause;
  pause.request.data = true;
  pause = client->call("pause_learning", pause);
  ASSERT_TRUE(pause.response.success);
  ros::WallDuration(1.0).sleep();  // an update under way ends, a stats message goes out
  const auto paused = client->latest_stats();
  ASSERT_TRUE(client->wait_for_steps(paused.agent_steps + 20, 60)) << "acting stopped";
  EXPECT_LE(client->latest_stats().updates, paused.updates + 1) << "updates went on while paused";
  dynamic_reconfigure::Reconfigure reconf;
  reconf = client->call("set_parameters", reconf);
  bool shown = false;
  for (const auto& b : reconf.response.config.bools)
    if (b.name == "learning_paused") shown = b.value;
  EXPECT_TRUE(shown) << "rqt_reconfigure does not show the pause";
  // Resumed through dynamic_reconfigure: the other way round.
  dynamic_reconfigure::Reconfigure resume;
  dynamic_reconfigure::BoolParameter off;
  off.name = "learning_paused";
  off.value = false;
  resume.request.config.bools = {off};
  client->call("set_parameters", resume);
  const auto before = client->latest_stats().updates;
  EXPECT_TRUE(client->wait([&] { return client->latest_stats().updates > before + 5; }, 60))
      << "updates did not resume";
}

TEST(AgentNode, PlannerParametersRefuseBadValuesAndApply) {
  prospec::GetPlannerParams get;
  get = client->call("get_planner_params", get);
  EXPECT_TRUE(get.response.enabled);
  EXPECT_EQ(get.response.k, 3);
  EXPECT_EQ(get.response.t, 2);
  for (auto [k, t] : {std::pair{0, 2}, {-2, 2}, {3, -1}, {100000, 2}, {3, 100000}}) {
    prospec::SetPlannerParams set;
    set.request.k = k;
    set.request.t = t;
    set = client->call("set_planner_params", set);
    EXPECT_FALSE(set.response.success) << k << "," << t;
    EXPECT_FALSE(set.response.message.empty());
    EXPECT_EQ(set.response.k, 3);
    EXPECT_EQ(set.response.t, 2);
  }
  prospec::SetPlannerParams set;
  set.request.k = 5;
  set.request.t = 4;
  set = client->call("set_planner_params", set);
  ASSERT_TRUE(set.response.success) << set.response.message;
  get = client->call("get_planner_params", prospec::GetPlannerParams());
  EXPECT_EQ(get.response.k, 5);
  EXPECT_EQ(get.response.t, 4);

  // dynamic_reconfigure (rqt_reconfigure) sees what the service set, and what it sets the
  // service sees; a value past the service's ceiling is not taken.
  dynamic_reconfigure::Reconfigure reconf;  // an empty request answers the current config
  reconf = client->call("set_parameters", reconf);
  const auto value = [](const dynamic_reconfigure::Config& c, const std::string& name) {
    for (const auto& p : c.ints)
      if (p.name == name) return p.value;
    return -1;
  };
  EXPECT_EQ(value(reconf.response.config, "planner_k"), 5);
  EXPECT_EQ(value(reconf.response.config, "planner_t"), 4);
  for (const auto& [k, t, want_k, want_t] : {std::tuple{6, 4, 6, 4}, std::tuple{100000, 4, 6, 4}}) {
    dynamic_reconfigure::Reconfigure change;
    dynamic_reconfigure::IntParameter kp, tp;
    kp.name = "planner_k";
    kp.value = k;
    tp.name = "planner_t";
    tp.value = t;
    change.request.config.ints = {kp, tp};
    change = client->call("set_parameters", change);
    EXPECT_EQ(value(change.response.config, "planner_k"), want_k) << k;
    get = client->call("get_planner_params", prospec::GetPlannerParams());
    EXPECT_EQ(get.response.k, want_k) << k;  // past ~max_planner_candidates: refused, kept
    EXPECT_EQ(get.response.t, want_t);
  }
  set.request.k = 5;
  set.request.t = 4;
  ASSERT_TRUE(client->call("set_planner_params", set).response.success);
  // The evaluation period, live: taken, and shown back.
  dynamic_reconfigure::Reconfigure period;
  dynamic_reconfigure::IntParameter every;
  every.name = "eval_every_env_steps";
  every.value = 777;
  period.request.config.ints = {every};
  period = client->call("set_parameters", period);
  EXPECT_EQ(value(period.response.config, "eval_every_env_steps"), 777);
  // The planner switched off and on again (training steps act with the policy alone meanwhile).
  for (const bool on : {false, true}) {
    dynamic_reconfigure::Reconfigure acting;
    dynamic_reconfigure::BoolParameter flag;
    flag.name = "planner_acting";
    flag.value = on;
    acting.request.config.bools = {flag};
    acting = client->call("set_parameters", acting);
    bool shown = !on;
    for (const auto& b : acting.response.config.bools)
      if (b.name == "planner_acting") shown = b.value;
    EXPECT_EQ(shown, on);
  }

  client->next_markers(5);  // may still be planned with the old k, t
  auto markers = client->next_markers(10);
  ASSERT_TRUE(markers);
  ASSERT_EQ(markers->markers.size(), 6u);  // DELETEALL + k strips
  EXPECT_EQ(markers->markers[0].action, visualization_msgs::Marker::DELETEALL);
  int chosen = 0;
  double chosen_width = 0, other_width = 0;
  for (size_t i = 1; i < markers->markers.size(); ++i) {
    const auto& m = markers->markers[i];
    EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
    EXPECT_EQ(m.header.frame_id, "world");
    EXPECT_EQ(m.pose.orientation.w, 1.0);
    EXPECT_EQ(m.points.size(), 5u);  // t + 1
    if (m.ns == "chosen") {
      ++chosen;
      chosen_width = m.scale.x;
    } else {
      EXPECT_EQ(m.ns, "candidates");
      other_width = m.scale.x;
    }
  }
  EXPECT_EQ(chosen, 1);
  EXPECT_GT(chosen_width, other_width);
}

TEST(AgentNode, CheckpointsSaveLoadAndRefuseBadFiles) {
  prospec::SaveCheckpoint save;
  save.request.include_replay = true;
  save = client->call("save_checkpoint", save);
  ASSERT_TRUE(save.response.success) << save.response.message;
  EXPECT_EQ(save.response.path, run_dir() + "/checkpoint");
  EXPECT_TRUE(std::filesystem::exists(save.response.path + "/state.pt"));
  EXPECT_TRUE(std::filesystem::exists(save.response.path + "/replay.pt"));
  std::smatch match;
  ASSERT_TRUE(std::regex_search(save.response.message, match, std::regex("saved (\\d+) agent")))
      << save.response.message;
  const uint64_t saved_steps = std::stoull(match[1]);

  prospec::SaveCheckpoint bad_save;
  bad_save.request.path = "/proc/prospec_cannot_write_here";
  bad_save = client->call("save_checkpoint", bad_save);
  EXPECT_FALSE(bad_save.response.success);
  EXPECT_FALSE(bad_save.response.message.empty());

  ASSERT_TRUE(client->wait_for_steps(saved_steps + 50, 60));
  prospec::LoadCheckpoint bad;
  bad.request.path = run_dir() + "/no_such_checkpoint";
  bad = client->call("load_checkpoint", bad);
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("nothing changed"), std::string::npos)
      << bad.response.message;
  const auto before = client->agent_steps();
  ASSERT_TRUE(client->wait_for_steps(before + 20, 30)) << "the agent stopped after a bad load";

  prospec::LoadCheckpoint load;
  load.request.path = save.response.path;
  load = client->call("load_checkpoint", load);
  ASSERT_TRUE(load.response.success) << load.response.message;
  EXPECT_EQ(load.response.agent_steps, saved_steps);
  // Stats restart from the restored count and go on from there.
  ASSERT_TRUE(client->wait([&] { return client->agent_steps() < before; }, 10));
  ASSERT_TRUE(client->wait_for_steps(saved_steps + 20, 30));
}

TEST(AgentNode, ObservationsFromOtherNodesAreRefusedAndTheRunGoesOn) {
  // Well-formed or not, newer or older: from a node that is not the simulator, refused by name
  // (bad observations from the simulator itself: test_agent_runtime).
  prospec::Observation bad;
  bad.seq = 1000000000;
  bad.state = {1.f, 2.f};  // wrong length
  client->wait([] { return client->bogus_pub_.getNumSubscribers() > 0; }, 10);
  client->bogus_pub_.publish(bad);
  prospec::Observation good;  // an old seq, but a good shape and a first observation
  good.seq = 1;
  good.first = true;
  good.state.assign(24, 0.f);
  good.body_positions.resize(7);
  good.discount = 1;
  client->bogus_pub_.publish(good);
  EXPECT_TRUE(client->wait(
      [] { return client->logged("refused observation 1000000000 from /agent_test_node"); }, 10));
  EXPECT_TRUE(client->logged("only /mujoco_sim may publish it"));
  const auto steps = client->agent_steps();
  EXPECT_TRUE(client->wait_for_steps(steps + 30, 30)) << "the agent stopped after bad input";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "agent_test_node");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  AgentClient c;
  client = &c;
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
