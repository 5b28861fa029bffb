// Raw in-process throughput of the simulator on one model (walker_walk, action repeat 2):
// agent steps/s without and with 84x84 rendering, and render+readback frames/s alone.
// scripts/bench_sim.sh compares the node's lock-step rate over ROS against these numbers.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "prospec/sim/environment.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Agent steps per second over `steps` steps with random actions (resets included, as in use).
double agent_steps_per_second(bool render, int steps) {
  prospec::sim::EnvironmentOptions o;
  o.task = "walker_walk";
  o.render = render;
  prospec::sim::Environment env(o);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> action(env.spec().action_dim);
  env.reset();
  const auto start = Clock::now();
  for (int i = 0; i < steps; ++i) {
    for (auto& a : action) a = u(rng);
    if (env.step(action).last) env.reset();
  }
  return steps / seconds_since(start);
}

double render_frames_per_second(int frames) {
  prospec::sim::EnvironmentOptions o;
  o.task = "walker_walk";
  prospec::sim::Environment env(o);
  env.reset();
  size_t checksum = 0;  // keeps the frames observably used
  const auto start = Clock::now();
  for (int i = 0; i < frames; ++i) checksum += env.render()[i % (84 * 84 * 3)];
  const double fps = frames / seconds_since(start);
  if (checksum == static_cast<size_t>(-1)) std::puts("");
  return fps;
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int render_steps = argc > 2 ? std::atoi(argv[2]) : 1000;
  if (steps <= 0 || render_steps <= 0) {
    std::fprintf(stderr, "usage: %s [state_only_steps > 0] [render_steps > 0]\n", argv[0]);
    return 2;
  }
  std::printf("raw walker_walk (action repeat 2, 20 physics steps per agent step)\n");
  std::printf("raw_state_only_agent_steps_per_s %.1f\n", agent_steps_per_second(false, steps));
  std::printf("raw_render84_agent_steps_per_s %.1f\n", agent_steps_per_second(true, render_steps));
  std::printf("raw_render84_frames_per_s %.1f\n", render_frames_per_second(render_steps));
  return 0;
}
