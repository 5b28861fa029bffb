// A node's /diagnostics: one diagnostic_updater task whose first status waits for the clock.
// diagnostic_updater publishes "Node starting up" as soon as a task is added and stamps every
// array with ros::Time::now(), which reads 0 under /use_sim_time until the node's first /clock
// (in lock-step, the simulator's first step); diagnostic_aggregator warns "No timestamp set for
// diagnostic message" for each such array. So the task is added, and statuses published, from
// the first update() that finds the clock running.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <functional>
#include <string>
#include <utility>

namespace prospec::ros_bridge {

class ClockedDiagnostics {
 public:
  using Task = std::function<void(diagnostic_updater::DiagnosticStatusWrapper&)>;

  ClockedDiagnostics(ros::NodeHandle nh, ros::NodeHandle private_nh) : updater_(nh, private_nh) {}

  // The hardware id and the one task (its status name is "<node>: <name>"), added later.
  void set_task(const std::string& hardware_id, std::string name, Task task) {
    updater_.setHardwareID(hardware_id);
    name_ = std::move(name);
    task_ = std::move(task);
  }

  // From a timer: publishes at most every ~diagnostic_period s (the updater's own), from the
  // first call with the clock running.
  void update() {
    if (!task_ || ros::Time::now().isZero()) return;
    if (!added_) {
      updater_.add(name_, task_);
      added_ = true;
    }
    updater_.update();
  }

 private:
  diagnostic_updater::Updater updater_;
  std::string name_;
  Task task_;
  bool added_ = false;
};

}  // namespace prospec::ros_bridge
