#pragma once
// The tasks prospec simulates (DMC-100k's six plus walker stand and run): the one list the
// simulator's task registry (sim/task.h) and the tests of the shipped config/<task>.yaml read.
// (The config's env.task takes any name: a robot's task is none of these.) Header-only and
// dependency-free: the core does not link the simulator.

#include <array>
#include <string_view>

namespace prospec {

inline constexpr std::array<std::string_view, 8> kTaskNames = {
    "walker_stand", "walker_walk",  "walker_run",  "cartpole_swingup",
    "finger_spin",  "reacher_easy", "cheetah_run", "ball_in_cup_catch"};

}  // namespace prospec
