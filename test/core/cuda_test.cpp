// The whole pixel ProSpec update on a CUDA device: camera frames from the simulator, the SAC and
// ProSpec losses, the planner acting. Skipped where libtorch sees no GPU; on the GPU machine
// scripts/device/gpu_run.sh runs it (the other core tests use CPU tensors only).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <string>

#include "prospec/core/agent.h"
#include "prospec/sim/environment.h"

namespace prospec::core {
namespace {

AgentObservation observation(const sim::TimeStep& ts) { return {ts.image, ts.state, {}}; }

TEST(CudaTest, PixelProSpecUpdatesAndActsOnTheGpu) {
  if (!torch::cuda::is_available()) GTEST_SKIP() << "libtorch sees no CUDA device";
  Config config = parse_config("");
  apply_overrides(
      config, {"system.device=cuda", "sac.batch_size=32", "sac.encoder_micro_batch=0",
               "sac.initial_random_env_steps=40", "replay.capacity=1000", "network.hidden_dim=64",
               "prospec.cycle_batch=8", "prospec.virtual_trajectories=2", "system.seed=5"});
  sim::EnvironmentOptions options;
  options.task = config.env.task;
  options.image_width = options.image_height = config.env.render_size;
  // EGL where it works (the GPU machine has no OSMesa), else OSMesa.
  options.render_backend = sim::RenderBackend::kAuto;
  sim::Environment env(options);
  Agent agent(config, agent_spec(env.spec()));
  ASSERT_TRUE(agent.learner().encoder()->parameters().front().is_cuda());
  auto ts = env.reset(1);
  agent.begin_episode(observation(ts));
  int updates = 0;
  for (int step = 0; step < 40; ++step) {
    const auto action = agent.act(false).action;
    ts = env.step(action);
    agent.observe(action, ts.reward, ts.discount, observation(ts), ts.last);
    if (!agent.ready_to_update()) continue;
    for (const auto& [key, value] : agent.update())
      EXPECT_TRUE(std::isfinite(value)) << key << " after update " << updates;
    ++updates;
  }
  EXPECT_GT(updates, 5);
}

}  // namespace
}  // namespace prospec::core
