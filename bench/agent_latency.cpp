// prospec_agent_latency: watches a running simulator + agent pair and measures, for every
// observation, the wall time from its arrival here to the arrival of the action answering it
// (both over TCP to this process, so the two transport legs are alike), and the agent-step rate.
// After `~warmup` s it measures for `~duration` s, prints one line of results and exits
// (required="true" in the benchmark launch ends the run):
//   agent_latency: steps N in S s: R agent steps/s | obs->action latency median M ms, p99 P ms
//   (A answered) | control period T ms: L late, U unanswered = F % missed
// The control period is the median gap between observations: with a free-running simulator an
// observation is missed when its answer comes later than one period or never (the simulator
// then holds the previous action for a step); in lock-step every observation waits for its answer.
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
    gaps_ms_.clear();
    arrived_.clear();
    steps_ = 0;
  }

  void report() {
    std::lock_guard<std::mutex> lock(mutex_);
    const double seconds = (ros::WallTime::now() - start_).toSec();
    const auto& v = latencies_ms_;
    const double period = percentile(gaps_ms_, 0.5);
    const size_t late = static_cast<size_t>(
        std::count_if(v.begin(), v.end(), [period](double ms) { return ms > period; }));
    // Still waiting now: unanswered unless it arrived within the last period.
    const auto now = ros::WallTime::now();
    size_t unanswered = 0;
    for (const auto& [seq, when] : arrived_) unanswered += (now - when).toSec() * 1e3 > period;
    const size_t observed = v.size() + unanswered;
    std::printf(
        "agent_latency: steps %zu in %.1f s: %.1f agent steps/s | obs->action latency "
        "median %.2f ms, p99 %.2f ms (%zu answered) | control period %.1f ms: %zu late, %zu "
        "unanswered = %.2f %% missed\n",
        steps_, seconds, steps_ / seconds, percentile(v, 0.5), percentile(v, 0.99), v.size(),
        period, late, unanswered, observed ? 100.0 * (late + unanswered) / observed : 0.0);
    std::fflush(stdout);
  }

 private:
  static double percentile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
  }

  void on_obs(const prospec::Observation::ConstPtr& msg) {
    const auto now = ros::WallTime::now();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!measuring_) return;
    if (!last_obs_.isZero()) gaps_ms_.push_back((now - last_obs_).toSec() * 1e3);
    last_obs_ = now;
    arrived_[msg->seq] = now;
    ++steps_;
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
  std::vector<double> latencies_ms_, gaps_ms_;
  ros::WallTime last_obs_;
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
