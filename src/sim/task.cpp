#include "prospec/sim/task.h"

#include <stdexcept>

#include "prospec/sim/ball_in_cup_task.h"
#include "prospec/sim/cartpole_task.h"
#include "prospec/sim/cheetah_run_task.h"
#include "prospec/sim/finger_spin_task.h"
#include "prospec/sim/reacher_task.h"
#include "prospec/sim/walker_task.h"
#include "prospec/task_table.h"

namespace prospec::sim {

const std::vector<std::string>& task_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& entry : kTasks) out.emplace_back(entry.name);
    return out;
  }();
  return names;
}

int Task::default_action_repeat() const {
  const auto* entry = find_task(name());
  if (!entry) throw std::logic_error("task '" + name() + "' is not in the task table");
  return entry->action_repeat;
}

std::unique_ptr<Task> make_task(const std::string& name) {
  if (name == "walker_stand") return std::make_unique<WalkerTask>(name, 0.0);
  if (name == "walker_walk") return std::make_unique<WalkerTask>(name, WalkerTask::kWalkSpeed);
  if (name == "walker_run") return std::make_unique<WalkerTask>(name, WalkerTask::kRunSpeed);
  if (name == "cartpole_swingup") return std::make_unique<CartpoleTask>();
  if (name == "finger_spin") return std::make_unique<FingerSpinTask>();
  if (name == "reacher_easy") return std::make_unique<ReacherTask>(name, ReacherTask::kEasyTarget);
  if (name == "cheetah_run") return std::make_unique<CheetahRunTask>();
  if (name == "ball_in_cup_catch") return std::make_unique<BallInCupTask>();
  std::string known;
  for (const auto& n : task_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task '" + name + "' (known: " + known + ")");
}

int require_model_id(const mjModel* m, mjtObj type, const char* name,
                     const std::string& model_name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::invalid_argument(model_name + " model lacks '" + name + "'");
  return id;
}

}  // namespace prospec::sim
