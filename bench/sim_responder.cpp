// Benchmark partner of mujoco_sim: answers every observation at once with a fixed action, and
// after `~steps` answered observations prints the agent-steps/s it saw and exits.
#include <ros/ros.h>

#include <cstdio>

#include "prospec/Action.h"
#include "prospec/DescribeTask.h"
#include "prospec/Observation.h"

namespace {

class Responder {
 public:
  Responder(ros::NodeHandle& nh, int action_dim, int steps, int warmup)
      : steps_(steps), warmup_(warmup) {
    action_.values.assign(action_dim, 0.1f);
    pub_ = nh.advertise<prospec::Action>("action", 10);
    // In lock-step an action sent before mujoco_sim is connected is lost, and both sides
    // would wait for ever: connect the action link first, then take observations.
    while (pub_.getNumSubscribers() == 0 && ros::ok()) ros::WallDuration(0.01).sleep();
    sub_ = nh.subscribe("observation", 10, &Responder::on_observation, this,
                        ros::TransportHints().tcpNoDelay());
  }

  void on_observation(const prospec::Observation::ConstPtr& obs) {
    action_.seq = obs->seq;
    pub_.publish(action_);
    ++seen_;
    if (seen_ == warmup_) start_ = ros::WallTime::now();
    if (seen_ == warmup_ + steps_) {
      const double seconds = (ros::WallTime::now() - start_).toSec();
      std::printf("node lock-step: %d agent steps in %.3f s = %.1f agent-steps/s (image %ux%u)\n",
                  steps_, seconds, steps_ / seconds, obs->image.width, obs->image.height);
      std::fflush(stdout);
      ros::shutdown();
    }
  }

 private:
  int steps_, warmup_, seen_ = 0;
  prospec::Action action_;
  ros::WallTime start_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_responder");
  ros::NodeHandle nh("mujoco_sim"), pnh("~");
  int steps = 2000, warmup = 50;
  pnh.param("steps", steps, steps);
  pnh.param("warmup", warmup, warmup);
  ros::ServiceClient describe = nh.serviceClient<prospec::DescribeTask>("describe");
  if (!describe.waitForExistence(ros::Duration(30))) {
    ROS_FATAL("sim_responder: no mujoco_sim/describe service");
    return 1;
  }
  prospec::DescribeTask task;
  if (!describe.call(task)) return 1;
  Responder responder(nh, static_cast<int>(task.response.action_dim), steps, warmup);
  ros::spin();
  return 0;
}
