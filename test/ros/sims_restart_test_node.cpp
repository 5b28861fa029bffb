// train.launch with two simulators (sims_restart.test): the second is killed with SIGKILL in
// the middle of a run and comes back only after the agent's ~stream_timeout, so the agent must
// take the path issue 13 asks for:
//  - while sim1 is gone, sim0's stream goes on: its steps are answered and the learner keeps
//    updating (the reproducible rounds leave the silent stream out);
//  - the agent says it left sim1 out, and that sim1 is back once it publishes again;
//  - sim1's new process (its seq from 0 again) is answered and steps on with the agent, which
//    is the same process throughout.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <csignal>
#include <functional>
#include <mutex>
#include <string>

#include "prospec/Action.h"
#include "prospec/TrainingStats.h"
#include "ros_test_helpers.h"

namespace {

using prospec::test::node_pid;
using prospec::test::wait_for;

struct Recorder {
  std::mutex mutex;
  uint64_t answered[2] = {0, 0};  // the latest seq answered on each simulator's action topic
  uint64_t answers[2] = {0, 0};   // answers seen per simulator
  uint64_t updates = 0;
  bool said_left = false, said_back = false;
  ros::Subscriber action0, action1, stats, log;

  Recorder() {
    ros::NodeHandle nh;
    action0 = nh.subscribe<prospec::Action>(
        "/sim0/mujoco_sim/action", 1000,
        [this](const prospec::Action::ConstPtr& a) { on_action(0, *a); });
    action1 = nh.subscribe<prospec::Action>(
        "/sim1/mujoco_sim/action", 1000,
        [this](const prospec::Action::ConstPtr& a) { on_action(1, *a); });
    stats = nh.subscribe<prospec::TrainingStats>("/prospec/training_stats", 100,
                                                 [this](const prospec::TrainingStats::ConstPtr& s) {
                                                   std::lock_guard<std::mutex> lock(mutex);
                                                   updates = s->updates;
                                                 });
    log = nh.subscribe<rosgraph_msgs::Log>(
        "/rosout", 10000, [this](const rosgraph_msgs::Log::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex);
          if (m->msg.find("go on without it") != std::string::npos) said_left = true;
          if (m->msg.find("is back") != std::string::npos) said_back = true;
        });
  }
  void on_action(int sim, const prospec::Action& a) {
    std::lock_guard<std::mutex> lock(mutex);
    answered[sim] = a.seq;
    ++answers[sim];
  }
  template <typename T>
  T read(const std::function<T()>& f) {
    std::lock_guard<std::mutex> lock(mutex);
    return f();
  }
};

TEST(SimsRestart, TheOtherSimulatorGoesOnAndTheKilledOneRejoins) {
  Recorder r;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  auto answered = [&](int sim) { return r.read<uint64_t>([&] { return r.answered[sim]; }); };
  auto answers = [&](int sim) { return r.read<uint64_t>([&] { return r.answers[sim]; }); };
  auto updates = [&] { return r.read<uint64_t>([&] { return r.updates; }); };
  // Both streams stepping and the learner updating.
  ASSERT_TRUE(wait_for([&] { return answered(0) > 60 && answered(1) > 60 && updates() > 20; }, 90))
      << "sim0 at " << answered(0) << ", sim1 at " << answered(1) << ", updates " << updates();
  const int agent_pid = node_pid("/prospec");
  const int sim1_pid = node_pid("/sim1/mujoco_sim");
  ASSERT_GT(agent_pid, 0);
  ASSERT_GT(sim1_pid, 0);
  ASSERT_EQ(::kill(sim1_pid, SIGKILL), 0);

  // sim1 stays dead for its respawn delay (longer than the agent's stream timeout): sim0's
  // stream must go on meanwhile, learning included.
  ASSERT_TRUE(wait_for([&] { return r.read<bool>([&] { return r.said_left; }); }, 30))
      << "the agent never said it left sim1 out";
  const uint64_t sim0_at = answered(0), updates_at = updates(), sim1_answers = answers(1);
  EXPECT_TRUE(wait_for([&] { return answered(0) > sim0_at + 50; }, 20))
      << "sim0 stalled at " << answered(0) << " while sim1 was gone";
  EXPECT_GT(updates(), updates_at) << "no learning while sim1 was gone";
  EXPECT_EQ(answers(1), sim1_answers) << "answers to a dead simulator";

  // sim1 comes back as a new process, seq from 0, and steps with the agent again.
  ASSERT_TRUE(wait_for([&] { return answers(1) > sim1_answers + 30; }, 60))
      << "sim1 did not rejoin";
  const int new_sim1_pid = node_pid("/sim1/mujoco_sim");
  EXPECT_GT(new_sim1_pid, 0);
  EXPECT_NE(new_sim1_pid, sim1_pid);
  EXPECT_LT(answered(1), 200u) << "the answers are not to the new simulator's seqs";
  EXPECT_TRUE(r.read<bool>([&] { return r.said_back; }));
  EXPECT_EQ(node_pid("/prospec"), agent_pid) << "the agent is not the same process";
  const uint64_t sim0_now = answered(0);
  EXPECT_TRUE(wait_for([&] { return answered(0) > sim0_now + 30; }, 20))
      << "sim0 stopped after sim1 rejoined";
  spinner.stop();
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sims_restart_test_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
