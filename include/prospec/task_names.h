#pragma once
// The tasks prospec has (DMC-100k's six plus walker stand and run): the one list that the
// config's env.task check (core) and the simulator's task registry (sim/task.h) both read.
// Header-only and dependency-free: the core does not link the simulator.

#include <array>
#include <string_view>

namespace prospec {

inline constexpr std::array<std::string_view, 8> kTaskNames = {
    "walker_stand", "walker_walk",  "walker_run",  "cartpole_swingup",
    "finger_spin",  "reacher_easy", "cheetah_run", "ball_in_cup_catch"};

}  // namespace prospec
