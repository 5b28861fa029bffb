// Fuzzes a running lock-step simulator + agent pair (agent_fuzz.test) from a foreign node: for
// `~fuzz_seconds` it publishes, seeded by `~seed`, stray observations on the simulator's
// observation topic (seq 0, 1, 2^63, random 64-bit and the seqs the pair is at; good and bad
// shapes, NaN states of several lengths, random flags and rewards) and stray actions on its
// action topic (the seqs the pair is at, others; good and bad values). Then it checks:
//  - training steps on: agent steps keep increasing during and after the fuzz;
//  - no real step is lost or doubled, and only the agent's actions step the simulator: a replica
//    sim::Environment stepped with the agent's answers reproduces every observation the
//    simulator published, seq after seq;
//  - only the simulator's transitions reach the replay: every answer of the agent names a real
//    observation; its step count matches the real transitions up to each statistics message's
//    stamp, and its episode returns are the real episodes' returns;
//  - both nodes said whom they refused.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <random>

#include "prospec/Action.h"
#include "prospec/Observation.h"
#include "prospec/TrainingStats.h"
#include "prospec/sim/environment.h"
#include "ros_test_helpers.h"

namespace {

using prospec::test::wait_for;

constexpr const char* kSim = "/mujoco_sim";
constexpr const char* kAgent = "/prospec";

struct Recorder {
  std::mutex mutex;
  std::map<uint64_t, prospec::Observation::ConstPtr> real;  // by seq, first copy
  uint64_t real_copies = 0, latest_real_seq = 0;
  std::map<uint64_t, std::vector<float>> answers;  // the agent's first answer per seq
  uint64_t answer_mismatches = 0;
  std::vector<prospec::TrainingStats::ConstPtr> stats;
  std::vector<std::string> sim_log, agent_log;

  void on_observation(const ros::MessageEvent<prospec::Observation const>& event) {
    if (event.getPublisherName() != kSim) return;  // ours, looped back
    const auto msg = event.getConstMessage();
    std::lock_guard<std::mutex> lock(mutex);
    ++real_copies;
    auto [it, fresh] = real.emplace(msg->seq, msg);
    if (!fresh) {
      // A republished observation: the very same one.
      EXPECT_EQ(it->second->state, msg->state) << "seq " << msg->seq << " came back different";
    }
    latest_real_seq = std::max(latest_real_seq, msg->seq);
  }

  void on_action(const ros::MessageEvent<prospec::Action const>& event) {
    if (event.getPublisherName() != kAgent) return;
    const auto msg = event.getConstMessage();
    std::lock_guard<std::mutex> lock(mutex);
    auto [it, fresh] = answers.emplace(msg->seq, msg->values);
    if (!fresh && it->second != msg->values) ++answer_mismatches;
  }

  void on_stats(const prospec::TrainingStats::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    stats.push_back(msg);
  }

  void on_log(const rosgraph_msgs::Log::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex);
    if (msg->name == kSim) sim_log.push_back(msg->msg);
    if (msg->name == kAgent) agent_log.push_back(msg->msg);
  }

  uint64_t agent_steps() {
    std::lock_guard<std::mutex> lock(mutex);
    return stats.empty() ? 0 : stats.back()->agent_steps;
  }
  uint64_t latest_seq() {
    std::lock_guard<std::mutex> lock(mutex);
    return latest_real_seq;
  }
  static bool any_has(const std::vector<std::string>& lines, const std::string& a,
                      const std::string& b) {
    for (const auto& l : lines)
      if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
    return false;
  }
};

Recorder* recorder = nullptr;

class Fuzzer {
 public:
  explicit Fuzzer(uint64_t seed) : rng_(seed) {
    ros::NodeHandle nh;
    obs_pub_ = nh.advertise<prospec::Observation>("/mujoco_sim/observation", 100);
    action_pub_ = nh.advertise<prospec::Action>("/mujoco_sim/action", 100);
  }

  bool connected() const {
    return obs_pub_.getNumSubscribers() > 0 && action_pub_.getNumSubscribers() > 0;
  }

  void one(uint64_t at) {
    if (coin(0.5)) {
      obs_pub_.publish(stray_observation(at));
      ++observations;
    } else {
      action_pub_.publish(stray_action(at));
      ++actions;
    }
  }

  int observations = 0, actions = 0;

 private:
  bool coin(double p) { return std::bernoulli_distribution(p)(rng_); }
  uint64_t pick(std::initializer_list<uint64_t> values) {
    return *(values.begin() + std::uniform_int_distribution<size_t>(0, values.size() - 1)(rng_));
  }
  uint64_t stray_seq(uint64_t at) {
    return pick({0, 1, uint64_t{1} << 63, rng_(), rng_(), at, at + 1, at + 2, at - 1});
  }
  float value(float scale) { return std::normal_distribution<float>(0, scale)(rng_); }

  prospec::Observation stray_observation(uint64_t at) {
    prospec::Observation o;
    o.seq = stray_seq(at);
    o.first = coin(0.2);
    o.last = coin(0.2);
    o.terminal = coin(0.1);
    o.reward = value(100);
    o.discount = coin(0.9) ? 1.f : value(1);
    o.episode = static_cast<uint32_t>(rng_() % 10);
    o.step = static_cast<uint32_t>(rng_() % 200);
    const size_t length = pick({24, 24, 24, 0, 5, 100});
    o.state.resize(length);
    for (auto& v : o.state) v = value(1);
    if (coin(0.3) && length > 0) o.state[rng_() % length] = std::nanf("");
    o.body_positions.resize(coin(0.8) ? 7 : rng_() % 20);
    for (auto& p : o.body_positions) {
      p.x = value(1);
      p.z = value(1);
    }
    return o;
  }

  prospec::Action stray_action(uint64_t at) {
    prospec::Action a;
    a.seq = stray_seq(at);
    a.values.resize(coin(0.8) ? 6 : rng_() % 10);
    for (auto& v : a.values) v = value(1);
    if (coin(0.1) && !a.values.empty()) a.values[0] = std::nanf("");
    return a;
  }

  std::mt19937_64 rng_;
  ros::Publisher obs_pub_, action_pub_;
};

prospec::sim::EnvironmentOptions replica_options() {
  ros::NodeHandle pnh("~");
  prospec::sim::EnvironmentOptions o;
  o.task = "walker_walk";
  o.render = false;
  pnh.param("action_repeat", o.action_repeat, 8);
  int seed = 3;
  pnh.param("sim_seed", seed, seed);
  o.seed = static_cast<uint64_t>(seed);
  o.model_dir = std::string(PROSPEC_SOURCE_DIR) + "/models";
  return o;
}

TEST(AgentFuzz, StrayPublishersNeitherStallNorSteerTheLockStepPair) {
  ros::NodeHandle pnh("~");
  int seed = 12;
  double fuzz_seconds = 15, rate = 300;
  pnh.param("seed", seed, seed);
  pnh.param("fuzz_seconds", fuzz_seconds, fuzz_seconds);
  pnh.param("rate", rate, rate);
  Fuzzer fuzzer(static_cast<uint64_t>(seed));
  ASSERT_TRUE(wait_for([&] { return fuzzer.connected(); }, 30)) << "nodes not up";
  ASSERT_TRUE(wait_for([] { return recorder->agent_steps() >= 30; }, 60))
      << "the pair does not step: " << recorder->agent_steps();

  // The fuzz, with a check every few seconds that steps go on.
  const uint64_t steps_at_start = recorder->agent_steps();
  const auto end = ros::WallTime::now() + ros::WallDuration(fuzz_seconds);
  auto next_check = ros::WallTime::now() + ros::WallDuration(4);
  uint64_t steps_at_check = steps_at_start;
  ros::WallRate loop(rate);
  while (ros::ok() && ros::WallTime::now() < end) {
    fuzzer.one(recorder->latest_seq());
    if (ros::WallTime::now() > next_check) {
      const auto steps = recorder->agent_steps();
      EXPECT_GT(steps, steps_at_check) << "no agent step for 4 s during the fuzz";
      steps_at_check = steps;
      next_check = ros::WallTime::now() + ros::WallDuration(4);
    }
    loop.sleep();
  }
  const uint64_t steps_at_end = recorder->agent_steps();
  EXPECT_GT(steps_at_end, steps_at_start + 50) << "training hardly stepped during the fuzz";
  EXPECT_TRUE(wait_for([&] { return recorder->agent_steps() >= steps_at_end + 30; }, 20))
      << "training stopped after the fuzz at " << recorder->agent_steps();
  ros::WallDuration(0.5).sleep();  // the last messages on their way

  std::lock_guard<std::mutex> lock(recorder->mutex);
  auto& r = *recorder;
  std::printf(
      "fuzz: %d stray observations, %d stray actions; agent steps %lu -> %lu -> %lu; "
      "%zu real observations (%lu copies), %zu answers\n",
      fuzzer.observations, fuzzer.actions, static_cast<unsigned long>(steps_at_start),
      static_cast<unsigned long>(steps_at_end),
      static_cast<unsigned long>(r.stats.back()->agent_steps), r.real.size(),
      static_cast<unsigned long>(r.real_copies), r.answers.size());

  // Every answer of the agent names an observation of the simulator, once (repeats: the same).
  EXPECT_EQ(r.answer_mismatches, 0u) << "the agent answered one seq with different actions";
  for (const auto& [seq, values] : r.answers) {
    EXPECT_TRUE(r.real.count(seq)) << "the agent answered seq " << seq << ", not the simulator's";
  }

  // The simulator's stream: consecutive seqs from 0, each observation what the agent's answer
  // to the previous one gives (a replica stepped with the agent's answers).
  ASSERT_FALSE(r.real.empty());
  ASSERT_EQ(r.real.begin()->first, 0u) << "the test missed the first observations";
  prospec::sim::Environment replica(replica_options());
  prospec::sim::TimeStep expected = replica.reset(std::nullopt);
  uint64_t checked = 0, real_transitions = 0;
  std::vector<std::pair<double, uint64_t>> transitions_at;  // stamp -> transitions up to it
  std::vector<double> real_returns;
  double episode_return = 0;
  for (auto it = r.real.begin(); it != r.real.end(); ++it) {
    const auto& [seq, obs] = *it;
    ASSERT_EQ(seq, checked) << "seq " << checked << " missing from the simulator's stream";
    ASSERT_EQ(obs->state, expected.state) << "observation " << seq << " is not what the agent's "
                                          << "actions give: a step was lost, doubled or foreign";
    ASSERT_EQ(obs->first, expected.first) << seq;
    ASSERT_EQ(obs->last, expected.last) << seq;
    if (!obs->first) {
      ++real_transitions;
      episode_return += obs->reward;
    }
    transitions_at.emplace_back(obs->header.stamp.toSec(), real_transitions);
    if (obs->last) {
      real_returns.push_back(episode_return);
      episode_return = 0;
    }
    ++checked;
    if (std::next(it) == r.real.end()) break;
    if (obs->last) {
      expected = replica.reset(std::nullopt);
    } else {
      auto answer = r.answers.find(seq);
      ASSERT_NE(answer, r.answers.end()) << "the simulator stepped " << seq << " without an "
                                         << "answer of the agent";
      expected = replica.step(std::vector<double>(answer->second.begin(), answer->second.end()));
    }
  }
  EXPECT_GE(real_returns.size(), 1u) << "no episode finished: the return check did not run";

  // The agent's counts and returns are the simulator's.
  size_t stats_checked = 0;
  for (const auto& s : r.stats) {
    if (s->header.stamp.isZero()) continue;
    const double stamp = s->header.stamp.toSec();
    uint64_t expected_steps = 0;
    for (const auto& [t, n] : transitions_at) {
      if (t <= stamp) expected_steps = n;
    }
    // The statistics timer reads the stamp just before the counters: at most one step later.
    EXPECT_GE(s->agent_steps, expected_steps) << "stats at " << stamp;
    EXPECT_LE(s->agent_steps, expected_steps + 1) << "stats at " << stamp << ": transitions that "
                                                  << "are not the simulator's";
    if (s->episode >= 1 && s->episode <= real_returns.size()) {
      const double real = real_returns[s->episode - 1];
      EXPECT_NEAR(s->episode_return, real, 1e-3 * std::max(1.0, std::abs(real)))
          << "episode " << s->episode;
    }
    ++stats_checked;
  }
  EXPECT_GT(stats_checked, 20u);

  // Both said whom they refused, by name.
  const std::string me = ros::this_node::getName();
  EXPECT_TRUE(Recorder::any_has(r.agent_log, "refused observation", "from " + me));
  EXPECT_TRUE(Recorder::any_has(r.sim_log, "refused action", "from " + me));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "agent_fuzz_test_node");
  ros::NodeHandle nh;
  Recorder r;
  recorder = &r;
  auto obs_sub = nh.subscribe("/mujoco_sim/observation", 10000, &Recorder::on_observation, &r);
  auto action_sub = nh.subscribe("/mujoco_sim/action", 10000, &Recorder::on_action, &r);
  auto stats_sub = nh.subscribe("/prospec/training_stats", 10000, &Recorder::on_stats, &r);
  auto log_sub = nh.subscribe("/rosout", 10000, &Recorder::on_log, &r);
  ros::AsyncSpinner spinner(1);  // one thread: the recorder sees each topic in order
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
