#pragma once
// The tasks prospec simulates (DMC-100k's six plus walker stand and run) and what each declares
// beside its model: the one table that the simulator's registry (sim/task.h), its default
// action repeat, and the checks of the shipped config/<task>.yaml read. (The config's env.task
// takes any name: a robot's task is none of these.) Header-only and dependency-free: the core
// does not link the simulator.

#include <array>
#include <string_view>

namespace prospec {

struct TaskEntry {
  std::string_view name;
  int action_repeat;  // Table 14: 2 for finger spin and walker walk, 8 for cartpole, 4 otherwise
};

inline constexpr std::array<TaskEntry, 8> kTasks = {{{"walker_stand", 4},
                                                     {"walker_walk", 2},
                                                     {"walker_run", 4},
                                                     {"cartpole_swingup", 8},
                                                     {"finger_spin", 2},
                                                     {"reacher_easy", 4},
                                                     {"cheetah_run", 4},
                                                     {"ball_in_cup_catch", 4}}};

// The table's entry for `name`, nullptr for a task it does not hold.
constexpr const TaskEntry* find_task(std::string_view name) {
  for (const auto& entry : kTasks) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

}  // namespace prospec
