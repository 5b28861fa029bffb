#include "prospec/sim/task.h"

#include <stdexcept>

#include "prospec/sim/cartpole_task.h"
#include "prospec/sim/walker_task.h"

namespace prospec::sim {

std::unique_ptr<Task> make_task(const std::string& name) {
  if (name == "walker_stand") return std::make_unique<WalkerTask>(name, 0.0);
  if (name == "walker_walk") return std::make_unique<WalkerTask>(name, WalkerTask::kWalkSpeed);
  if (name == "walker_run") return std::make_unique<WalkerTask>(name, WalkerTask::kRunSpeed);
  if (name == "cartpole_swingup") return std::make_unique<CartpoleTask>();
  throw std::invalid_argument("unknown task '" + name +
                              "' (known: walker_stand, walker_walk, walker_run, "
                              "cartpole_swingup)");
}

}  // namespace prospec::sim
