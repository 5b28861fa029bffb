// prospec_benchmark: what the ProSpec components cost on this CPU (docs/BENCHMARKS.md,
// "ProSpec components").
//   1. One action at batch 1 through ActingModel::act (encoder + policy, or encoder + planner):
//      plain policy vs planner (k=3, t=6) and (k=9, t=3), pixels and state; also plan() alone.
//   2. One Learner::update() at batch 512 without the ProSpec losses, with the prediction loss,
//      with prediction + cycle loss (pixels and state), and where the extra time goes: the
//      target encoder on the U future observations, the rest of the prediction loss, the cycle
//      loss (each forward + backward, measured alone on the same sizes).
//   prospec_benchmark [--threads N (1)] [--quick] [--no-pixel-updates]
#include <torch/torch.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "prospec/core/acting_model.h"
#include "prospec/core/config.h"
#include "prospec/core/malloc_tuning.h"
#include "prospec/core/networks.h"
#include "prospec/core/prospec_factory.h"
#include "prospec/core/prospec_objective.h"
#include "prospec/core/replay_buffer.h"
#include "prospec/core/sac_learner.h"

namespace {

using namespace prospec::core;
using Clock = std::chrono::steady_clock;

struct Timing {
  double median_ms, mean_ms;
};

// Warm-up runs, then `reps` timed runs; median and mean in milliseconds.
template <typename F>
Timing time_ms(F&& f, int warmup, int reps) {
  for (int i = 0; i < warmup; ++i) f();
  std::vector<double> ms;
  for (int i = 0; i < reps; ++i) {
    const auto start = Clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  double sum = 0;
  for (double m : ms) sum += m;
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return {ms[ms.size() / 2], sum / static_cast<double>(reps)};
}

AgentSpec walker_spec() {  // walker: 24-d state, 6-d action
  AgentSpec spec;
  spec.task = "walker_walk";
  spec.state_dim = 24;
  spec.action_dim = 6;
  spec.action_low.assign(6, -1);
  spec.action_high.assign(6, 1);
  return spec;
}

Config make_config(bool pixels, std::vector<std::string> overrides) {
  Config config = parse_config("");
  overrides.push_back("replay.capacity=4000");
  if (!pixels) overrides.push_back("env.observation=state");
  apply_overrides(config, overrides);
  return config;
}

// ----- 1. acting -----

torch::Tensor observation(const Config& config, const AgentSpec& spec) {
  if (config.pixels()) {
    const int64_t r = config.env.render_size;
    return torch::randint(0, 256, {3 * config.env.frame_stack, r, r}, torch::kUInt8);
  }
  return torch::randn({spec.state_dim});
}

// Median of per-round times; the variants run interleaved (one call each per round), so a
// change of machine load (2 shared cores) hits all of them alike.
std::vector<double> interleaved_medians(const std::vector<std::function<void()>>& calls, int warmup,
                                        int reps) {
  std::vector<std::vector<double>> ms(calls.size());
  for (int round = 0; round < warmup + reps; ++round) {
    for (size_t i = 0; i < calls.size(); ++i) {
      const auto start = Clock::now();
      calls[i]();
      const double took = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      if (round >= warmup) ms[i].push_back(took);
    }
  }
  std::vector<double> medians;
  for (auto& m : ms) {
    std::nth_element(m.begin(), m.begin() + m.size() / 2, m.end());
    medians.push_back(m[m.size() / 2]);
  }
  return medians;
}

void acting_benchmark(bool pixels, int reps) {
  const auto spec = walker_spec();
  const std::vector<std::pair<const char*, std::vector<std::string>>> variants = {
      {"plain policy", {"prospec.planner_enabled=false"}},
      {"planner k=3 t=6", {"prospec.planner_candidates=3", "prospec.planner_horizon=6"}},
      {"planner k=9 t=3", {"prospec.planner_candidates=9", "prospec.planner_horizon=3"}},
  };
  std::vector<std::unique_ptr<ActingModel>> models;
  std::vector<std::function<void()>> calls;
  const auto obs = observation(make_config(pixels, {}), spec);
  for (const auto& variant : variants) {
    models.push_back(std::make_unique<ActingModel>(make_config(pixels, variant.second), spec));
    auto* model = models.back().get();
    calls.emplace_back([model, &obs] { (void)model->act(obs, false); });
  }
  const auto medians = interleaved_medians(calls, 5, reps);
  for (size_t i = 0; i < variants.size(); ++i) {
    std::printf("act %-6s %-16s median %7.3f ms", pixels ? "pixels" : "state", variants[i].first,
                medians[i]);
    if (i > 0) std::printf("  (+%.3f ms over plain)", medians[i] - medians[0]);
    std::printf("\n");
  }
}

void planner_only_benchmark(int reps) {
  NetworkConfig networks;
  Actor actor(50, 6, networks);
  Critic critic(50, 6, networks);
  ProSpecConfig prospec;
  auto dynamics = make_latent_dynamics(prospec, 50, 6);
  auto gen = at::make_generator<at::CPUGeneratorImpl>(1);
  const auto z = torch::tanh(torch::randn({1, 50}));
  torch::NoGradGuard no_grad;
  // The planner's parts at the k = 3, t = 6 sizes: t+1 actor calls on [k, D], t dynamics steps
  // on [k, D], one critic call on [k (t+1), D + A]; and plan() itself, all interleaved.
  const auto zk = z.expand({3, 50});
  const auto ak = torch::rand({3, 6}) * 2 - 1;
  const auto z21 = torch::tanh(torch::randn({21, 50}));
  const auto a21 = torch::rand({21, 6}) * 2 - 1;
  ProspectivePlanner p36(3, 6, 0.99), p93(9, 3, 0.99), p16(1, 6, 0.99);
  const auto m = interleaved_medians(
      {[&] { (void)actor->sample(z, gen); }, [&] { (void)actor->sample(zk, gen); },
       [&] { (void)dynamics->forward(zk, ak); }, [&] { (void)critic->min_q(z21, a21); },
       [&] { (void)p36.plan(z, *actor, *critic, *dynamics, false, gen); },
       [&] { (void)p93.plan(z, *actor, *critic, *dynamics, false, gen); },
       [&] { (void)p16.plan(z, *actor, *critic, *dynamics, false, gen); }},
      5, reps);
  std::printf("policy sample [1, D] (latent -> action):  median %7.3f ms\n", m[0]);
  std::printf(
      "  parts: actor.sample [3, D] %.3f ms, dynamics.forward [3, D] %.3f ms, "
      "critic.min_q [21, D+A] %.3f ms -> 7 actor + 6 dynamics + 1 critic = %.3f ms\n",
      m[1], m[2], m[3], 7 * m[1] + 6 * m[2] + m[3]);
  std::printf("plan() k=3 t=6 (latent -> action):        median %7.3f ms\n", m[4]);
  std::printf("plan() k=9 t=3 (latent -> action):        median %7.3f ms\n", m[5]);
  std::printf("plan() k=1 t=6 (latent -> action):        median %7.3f ms\n", m[6]);
}

// ----- 2. updates -----

void fill_replay(ReplayBuffer& replay, int64_t steps, int64_t episode_length) {
  const auto& layout = replay.layout();
  auto gen = at::make_generator<at::CPUGeneratorImpl>(3);
  auto next = [&] {
    ReplayObservation obs;
    if (layout.pixels) {
      const auto img = torch::randint(0, 256, {layout.frame_height * layout.frame_width * 3}, gen,
                                      torch::kUInt8);
      obs.image.assign(img.data_ptr<uint8_t>(), img.data_ptr<uint8_t>() + img.numel());
    } else {
      const auto s = torch::randn({layout.state_dim}, gen);
      obs.state.assign(s.data_ptr<float>(), s.data_ptr<float>() + s.numel());
    }
    return obs;
  };
  std::vector<float> action(layout.action_dim, 0.1f);
  for (int64_t i = 0; i < steps; ++i) {
    if (i % (episode_length + 1) == 0) {
      replay.add_first(next());
    } else {
      replay.add(action, 0.5, 1.0, next(), i % (episode_length + 1) == episode_length);
    }
  }
}

double update_ms(bool pixels, const std::vector<std::string>& losses, int reps) {
  auto overrides = losses;
  overrides.push_back("sac.batch_size=512");
  const auto config = make_config(pixels, overrides);
  Learner learner(config, walker_spec());
  fill_replay(learner.replay(), 1500, 500);
  // Two warm-ups: the actor updates every 2nd call, so an even count of timed calls follows.
  return time_ms([&] { (void)learner.update(0); }, 2, reps).mean_ms;
}

// Forward + backward of each ProSpec part alone, batch 512, the default sizes.
void breakdown(bool pixels, int reps) {
  const auto config = make_config(pixels, {});
  const auto spec = walker_spec();
  const auto shape = observation_shape(config, spec);
  Encoder encoder(config.network, shape), target_encoder(config.network, shape);
  auto dynamics = make_latent_dynamics(config.prospec, 50, 6);
  ProSpecObjective objective(config.prospec, dynamics, 50, 6, config.system.seed);
  const int64_t b = 512, u = config.prospec.prediction_steps;
  SequenceBatch batch;
  batch.first_obs = pixels ? torch::randint(0, 256, {b, 9, 84, 84}, torch::kUInt8)
                           : torch::randn({b, spec.state_dim});
  batch.future_obs = pixels ? torch::randint(0, 256, {b, u, 9, 84, 84}, torch::kUInt8)
                            : torch::randn({b, u, spec.state_dim});
  batch.actions = torch::rand({b, u, 6}) * 2 - 1;
  batch.rewards = torch::zeros({b, u});
  batch.valid = torch::ones({b, u});
  const auto z = torch::tanh(torch::randn({b, 50})).requires_grad_(true);
  std::map<std::string, double> stats;
  const auto targets = time_ms(
      [&] {
        torch::NoGradGuard no_grad;  // as ProSpecObjective::prediction_loss does it
        for (int64_t s = 0; s < u; ++s)
          (void)encode_in_chunks(*target_encoder, batch.future_obs.select(1, s),
                                 kTargetEncoderChunk);
      },
      1, reps);
  const auto prediction = time_ms(
      [&] { objective.prediction_loss(z, batch, *target_encoder, stats).backward(); }, 1, reps);
  const auto cycle =
      time_ms([&] { objective.cycle_loss(z, batch, *target_encoder, stats).backward(); }, 1, reps);
  std::printf("  %-6s target encoder on U=%lld x 512 future obs: %8.1f ms\n",
              pixels ? "pixels" : "state", static_cast<long long>(u), targets.mean_ms);
  std::printf("  %-6s prediction loss fwd+bwd (incl. targets):    %8.1f ms\n",
              pixels ? "pixels" : "state", prediction.mean_ms);
  std::printf("  %-6s cycle loss fwd+bwd (128 x M=10, t=6 there and back, %s): %8.1f ms\n",
              pixels ? "pixels" : "state", config.prospec.cycle_distance.c_str(), cycle.mean_ms);
}

void update_benchmark(bool pixels, int reps) {
  const double base = update_ms(pixels,
                                {"prospec.planner_enabled=false", "prospec.prediction_loss=false",
                                 "prospec.cycle_loss=false"},
                                reps);
  const double pred = update_ms(pixels, {"prospec.cycle_loss=false"}, reps);
  const double full = update_ms(pixels, {}, reps);
  const char* name = pixels ? "pixels" : "state";
  std::printf("update %-6s batch 512, SAC only:               %9.1f ms\n", name, base);
  std::printf("update %-6s batch 512, + prediction (U=5):     %9.1f ms  (+%.1f%%)\n", name, pred,
              100 * (pred - base) / base);
  std::printf("update %-6s batch 512, + prediction + cycle:   %9.1f ms  (+%.1f%%)\n", name, full,
              100 * (full - base) / base);
  breakdown(pixels, reps);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"prospec_benchmark: acting, planning and ProSpec update costs"};
  int threads = 1;
  bool quick = false, no_pixel_updates = false;
  app.add_option("--threads", threads, "libtorch threads")->check(CLI::Range(1, 1 << 30));
  app.add_flag("--quick", quick, "fewer repetitions");
  app.add_flag("--no-pixel-updates", no_pixel_updates, "skip the pixel update benchmark");
  CLI11_PARSE(app, argc, argv);
  const bool pixel_updates = !no_pixel_updates;
  keep_freed_memory_in_process();            // as prospec_train and prospec_agent run
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line, also into a file or a pipe
  torch::set_num_threads(threads);
  torch::manual_seed(1);
  std::printf("threads %d\n", threads);
  const int act_reps = quick ? 50 : 300;
  acting_benchmark(false, act_reps);
  acting_benchmark(true, quick ? 20 : 100);
  planner_only_benchmark(act_reps);
  update_benchmark(false, quick ? 4 : 10);
  if (pixel_updates) update_benchmark(true, quick ? 2 : 4);
  return 0;
}
