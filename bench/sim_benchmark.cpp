// Raw in-process throughput of the simulator on one task (default walker_walk, action repeat
// 2) or on every task ("all"): agent steps/s without and with rendering (84x84, or
// --image-size), and render+readback frames/s alone, each task at its benchmark action repeat.
//   prospec_sim_benchmark [state_only_steps] [render_steps] [task | all] [--image-size N]
// scripts/bench_sim.sh compares the node's lock-step rate over ROS against these numbers.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "prospec/sim/environment.h"
#include "prospec/sim/task.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Agent steps per second over `steps` steps with random actions (resets included, as in use).
double agent_steps_per_second(const std::string& task, bool render, int steps, int size) {
  prospec::sim::EnvironmentOptions o;
  o.task = task;
  o.render = render;
  o.image_width = o.image_height = size;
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

double render_frames_per_second(const std::string& task, int frames, int size) {
  prospec::sim::EnvironmentOptions o;
  o.task = task;
  o.image_width = o.image_height = size;
  prospec::sim::Environment env(o);
  env.reset();
  size_t checksum = 0;  // keeps the frames observably used
  const auto start = Clock::now();
  for (int i = 0; i < frames; ++i) checksum += env.render()[i % (size * size * 3)];
  const double fps = frames / seconds_since(start);
  if (checksum == static_cast<size_t>(-1)) std::puts("");
  return fps;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"prospec_sim_benchmark: raw MuJoCo loop, Environment and rendering rates"};
  int steps = 20000, render_steps = 1000;
  std::string which = "walker_walk";
  app.add_option("state_only_steps", steps, "steps without rendering")
      ->check(CLI::Range(1, 1 << 30));
  app.add_option("render_steps", render_steps, "steps with rendering")
      ->check(CLI::Range(1, 1 << 30));
  app.add_option("task", which, "a task, or all");
  int size = 84;
  app.add_option("--image-size", size, "rendered width and height (pixels)")
      ->check(CLI::Range(8, 1024));
  CLI11_PARSE(app, argc, argv);
  const std::vector<std::string> tasks =
      which == "all" ? prospec::sim::task_names() : std::vector<std::string>{which};
  for (const auto& task : tasks) {
    prospec::sim::EnvironmentOptions o;
    o.task = task;
    o.render = false;
    const auto spec = prospec::sim::Environment(o).spec();  // throws on an unknown task
    const int physics_steps =
        prospec::sim::make_task(task)->physics_steps_per_env_step() * spec.action_repeat;
    const double state = agent_steps_per_second(task, false, steps, size);
    const double rendered = agent_steps_per_second(task, true, render_steps, size);
    const double fps = render_frames_per_second(task, render_steps, size);
    // The first task's lines keep the keys scripts/bench_sim.sh reads.
    if (task == tasks.front()) {
      std::printf("raw %s (action repeat %d, %d physics steps per agent step)\n", task.c_str(),
                  spec.action_repeat, physics_steps);
      std::printf("raw_state_only_agent_steps_per_s %.1f\n", state);
      std::printf("raw_render%d_agent_steps_per_s %.1f\n", size, rendered);
      std::printf("raw_render%d_frames_per_s %.1f\n", size, fps);
    }
    if (tasks.size() > 1)
      std::printf(
          "raw_task %s repeat %d physics_steps %d state_only %.1f render%d %.1f "
          "frames %.1f\n",
          task.c_str(), spec.action_repeat, physics_steps, state, size, rendered, fps);
  }
  return 0;
}
