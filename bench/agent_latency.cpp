// prospec_agent_latency: watches a running simulator + agent pair and measures, for every
// observation, the wall time from its arrival here to the arrival of the action answering it
// (both over TCP to this process, so the two transport legs are alike), and the agent-step rate.
// After `~warmup` s it measures for `~duration` s, prints one line of results and exits
// (required="true" in the benchmark launch ends the run):
//   agent_latency: steps N in S s: R agent steps/s | obs->action latency median M ms, p99 P ms
#include <ros/ros.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "prospec/Action.h"
#include "prospec/Observation.h"

namespace {

class LatencyMeter {
 public:
  LatencyMeter(ros::NodeHandle& nh, const std::string& sim) {
    obs_sub_ = nh.subscribe("/" + sim + "/observation", 1000, &LatencyMeter::on_obs, this,
                            ros::TransportHints().tcpNoDelay());
    action_sub_ = nh.subscribe("/" + sim + "/action", 1000, &LatencyMeter::on_action, this,
                               ros::TransportHints().tcpNoDelay());
  }

  void start_measuring() {
    std::lock_guard<std::mutex> lock(mutex_);
    measuring_ = true;
    start_ = ros::WallTime::now();
    latencies_ms_.clear();
    steps_ = 0;
  }

  void report() {
    std::lock_guard<std::mutex> lock(mutex_);
    const double seconds = (ros::WallTime::now() - start_).toSec();
    auto v = latencies_ms_;
    std::sort(v.begin(), v.end());
    auto pct = [&v](double q) {
      return v.empty() ? NAN : v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
    };
    std::printf(
        "agent_latency: steps %zu in %.1f s: %.1f agent steps/s | obs->action latency "
        "median %.2f ms, p99 %.2f ms (%zu answered)\n",
        steps_, seconds, steps_ / seconds, pct(0.5), pct(0.99), v.size());
    std::fflush(stdout);
  }

 private:
  void on_obs(const prospec::Observation::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    arrived_[msg->seq] = ros::WallTime::now();
    if (measuring_) ++steps_;
  }
  void on_action(const prospec::Action::ConstPtr& msg) {
    const auto now = ros::WallTime::now();
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = arrived_.find(msg->seq);
    if (it == arrived_.end()) return;
    if (measuring_) latencies_ms_.push_back((now - it->second).toSec() * 1e3);
    arrived_.erase(it);
  }

  std::mutex mutex_;
  ros::Subscriber obs_sub_, action_sub_;
  std::unordered_map<uint64_t, ros::WallTime> arrived_;
  std::vector<double> latencies_ms_;
  size_t steps_ = 0;
  bool measuring_ = false;
  ros::WallTime start_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "agent_latency");
  ros::NodeHandle nh, pnh("~");
  double warmup = 10, duration = 30;
  std::string sim = "mujoco_sim";
  pnh.param("warmup", warmup, warmup);
  pnh.param("duration", duration, duration);
  pnh.param<std::string>("sim", sim, sim);
  LatencyMeter meter(nh, sim);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ros::WallDuration(warmup).sleep();
  meter.start_measuring();
  ros::WallDuration(duration).sleep();
  meter.report();
  return 0;
}
