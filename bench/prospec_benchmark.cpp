// prospec_benchmark: what the ProSpec components cost on this CPU
// (docs/studies/acting_and_planner.md, "ProSpec components").
//   1. One action at batch 1 through ActingModel::act (encoder + policy, or encoder + planner):
//      plain policy vs planner (k=3, t=6), (k=9, t=3) and (k=32, t=6), pixels and state, each on
//      the libtorch networks and on FastActing (system.fast_acting), all interleaved; also plan()
//      alone on both paths, and what this CPU streams (read bandwidth, DenseLayer's GEMV rate)
//      against the bytes of weights one plan reads.
//   2. One Learner::update() at batch 512 without the ProSpec losses, with the prediction loss,
//      with prediction + cycle loss (pixels and state), and where the extra time goes: the
//      target encoder on the U future observations, the rest of the prediction loss, the cycle
//      loss (each forward + backward, measured alone on the same sizes).
//   prospec_benchmark [--threads N (1)] [--quick] [--no-pixel-updates] [--cpu-time] [--acting-only]
#include <torch/torch.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "prospec/core/acting_model.h"
#include "prospec/core/config.h"
#include "prospec/core/dense_layer.h"
#include "prospec/core/fast_acting.h"
#include "prospec/core/flow_dynamics.h"
#include "prospec/core/malloc_tuning.h"
#include "prospec/core/networks.h"
#include "prospec/core/prospec_factory.h"
#include "prospec/core/prospec_objective.h"
#include "prospec/core/replay_buffer.h"
#include "prospec/core/sac_learner.h"

namespace {

using namespace prospec::core;
using Clock = std::chrono::steady_clock;

// --cpu-time: time by this thread's CPU time instead of the wall clock. On the shared, niced
// machine a wall-clock median also counts the time other processes held the core.
bool use_cpu_time = false;

double now_ms() {
  if (use_cpu_time) {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
  }
  return std::chrono::duration<double, std::milli>(Clock::now().time_since_epoch()).count();
}

struct Timing {
  double median_ms, mean_ms;
};

// Warm-up runs, then `reps` timed runs; median and mean in milliseconds.
template <typename F>
Timing time_ms(F&& f, int warmup, int reps) {
  for (int i = 0; i < warmup; ++i) f();
  std::vector<double> ms;
  for (int i = 0; i < reps; ++i) {
    const double start = now_ms();
    f();
    ms.push_back(now_ms() - start);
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

// --profile files and --set overrides, applied after each measurement's own (e.g.
// system.encoder_precision=bf16).
std::vector<std::string> g_profiles, g_overrides;

Config make_config(bool pixels, std::vector<std::string> overrides) {
  Config config = parse_config("");
  overrides.push_back("replay.capacity=4000");
  if (!pixels) overrides.push_back("env.observation=state");
  apply_overrides(config, overrides);
  for (const auto& profile : g_profiles) apply_profile_file(config, profile);
  apply_overrides(config, g_overrides);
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
      const double start = now_ms();
      calls[i]();
      const double took = now_ms() - start;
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

// Each variant on both paths: [2 i] on the libtorch networks, [2 i + 1] on FastActing. The
// planner's added cost is over the plain policy of the same path.
void acting_benchmark(bool pixels, int reps) {
  const auto spec = walker_spec();
  const std::vector<std::pair<const char*, std::vector<std::string>>> variants = {
      {"plain policy", {"prospec.planner_enabled=false"}},
      {"planner k=3 t=6", {"prospec.planner_candidates=3", "prospec.planner_horizon=6"}},
      {"planner k=9 t=3", {"prospec.planner_candidates=9", "prospec.planner_horizon=3"}},
      {"planner k=32 t=6", {"prospec.planner_candidates=32", "prospec.planner_horizon=6"}},
  };
  std::vector<std::unique_ptr<ActingModel>> models;
  std::vector<std::function<void()>> calls;
  const auto obs = observation(make_config(pixels, {}), spec);
  for (const auto& variant : variants) {
    for (const char* fast : {"system.fast_acting=false", "system.fast_acting=true"}) {
      auto overrides = variant.second;
      overrides.push_back(fast);
      models.push_back(std::make_unique<ActingModel>(make_config(pixels, overrides), spec));
      auto* model = models.back().get();
      calls.emplace_back([model, &obs] { (void)model->act(obs, false); });
    }
  }
  const auto medians = interleaved_medians(calls, 5, reps);
  for (size_t i = 0; i < variants.size(); ++i) {
    for (size_t path = 0; path < 2; ++path) {
      const double ms = medians[2 * i + path];
      std::printf("act %-6s %-16s %-8s median %7.3f ms", pixels ? "pixels" : "state",
                  variants[i].first, path == 0 ? "libtorch" : "fast", ms);
      if (i > 0) std::printf("  (+%.3f ms over plain, same path)", ms - medians[path]);
      std::printf("\n");
    }
  }
}

// ----- what the CPU streams -----

int64_t numel(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

// GB/s of a 64-bit XOR over `bytes` (re-read `passes` times; the first pass is a warm-up).
double read_bandwidth(int64_t bytes, int passes) {
  std::vector<uint64_t> buffer(static_cast<size_t>(bytes / 8), 1);
  uint64_t sink = 0;
  std::vector<double> ms;
  for (int pass = 0; pass <= passes; ++pass) {
    const double start = now_ms();
    uint64_t x = 0;
    for (const uint64_t v : buffer) x ^= v;
    sink += x;
    if (pass > 0) ms.push_back(now_ms() - start);
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  if (sink == 42) std::printf(" ");  // keeps the reads
  return static_cast<double>(bytes) / (ms[ms.size() / 2] * 1e6);
}

// DenseLayer on `rows` rows through `layers` distinct 1024 x 1024 layers in turn (so that the
// weights come from where a plan's do, not from L2): GB/s of weights and GFLOP/s.
std::pair<double, double> dense_rate(int64_t rows, int layers, int reps) {
  const auto w = torch::randn({1024, 1024}) * 0.03;
  const auto b = torch::zeros({1024});
  std::vector<DenseLayer> stack;
  for (int i = 0; i < layers; ++i)
    stack.emplace_back(w.data_ptr<float>(), b.data_ptr<float>(), 1024, 1024);
  std::vector<float> x(static_cast<size_t>(rows * 1024), 0.5f), y(x.size());
  int next = 0;
  const auto t =
      time_ms([&] { stack[next++ % layers].apply(x.data(), rows, y.data(), true); }, layers, reps);
  const double bytes = 1024.0 * 1024 * 4;
  return {bytes / (t.median_ms * 1e6), 2.0 * rows * 1024 * 1024 / (t.median_ms * 1e6)};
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
  FastActing fast;
  fast.load(*actor, *critic, dynamic_cast<FlowDynamics*>(dynamics.get()));
  const auto m = interleaved_medians(
      {[&] { (void)actor->sample(z, gen); }, [&] { (void)actor->sample(zk, gen); },
       [&] { (void)dynamics->forward(zk, ak); }, [&] { (void)critic->min_q(z21, a21); },
       [&] { (void)p36.plan(z, *actor, *critic, *dynamics, false, gen); },
       [&] { (void)p93.plan(z, *actor, *critic, *dynamics, false, gen); },
       [&] { (void)p16.plan(z, *actor, *critic, *dynamics, false, gen); },
       [&] { (void)fast.policy_actions(z, false, gen); },
       [&] { (void)fast.plan(p36, z, false, gen); }, [&] { (void)fast.plan(p93, z, false, gen); },
       [&] { (void)fast.plan(p16, z, false, gen); }},
      5, reps);
  std::printf("policy sample [1, D] (latent -> action):  median %7.3f ms\n", m[0]);
  std::printf(
      "  parts: actor.sample [3, D] %.3f ms, dynamics.forward [3, D] %.3f ms, "
      "critic.min_q [21, D+A] %.3f ms -> 7 actor + 6 dynamics + 1 critic = %.3f ms\n",
      m[1], m[2], m[3], 7 * m[1] + 6 * m[2] + m[3]);
  std::printf("plan() k=3 t=6 (latent -> action):        median %7.3f ms\n", m[4]);
  std::printf("plan() k=9 t=3 (latent -> action):        median %7.3f ms\n", m[5]);
  std::printf("plan() k=1 t=6 (latent -> action):        median %7.3f ms\n", m[6]);
  std::printf("fast policy sample [1, D]:                 median %7.3f ms\n", m[7]);
  std::printf("fast plan() k=3 t=6 / k=9 t=3 / k=1 t=6:   median %7.3f / %.3f / %.3f ms\n", m[8],
              m[9], m[10]);
  std::printf(
      "added over the policy sample: libtorch k=3 t=6 +%.3f, k=9 t=3 +%.3f ms; "
      "fast +%.3f, +%.3f ms\n",
      m[4] - m[0], m[5] - m[0], m[8] - m[7], m[9] - m[7]);

  // The machine's limit for the fast path: each plan reads the actor's weights once per step
  // (t+1 passes, sequential: a_j needs z_j), the critic's once and the flow's t times; the
  // actor (4.5 MB at Table 14) does not fit this CPU's L2, so every pass streams it again.
  const double actor_mb = 4e-6 * static_cast<double>(numel(*actor));
  const double critic_mb = 4e-6 * static_cast<double>(numel(*critic));
  const double flow_mb = 4e-6 * static_cast<double>(numel(*dynamics));
  for (auto [k, t, ms] : {std::tuple{3, 6, m[8]}, {9, 3, m[9]}}) {
    const double mb = (t + 1) * actor_mb + critic_mb + t * flow_mb;
    std::printf("fast plan() k=%d t=%d reads %.1f MB of weights: %.1f GB/s achieved\n", k, t, mb,
                mb / ms);
  }
  std::printf(
      "read bandwidth (64-bit XOR): %.1f GB/s over %.1f MB (the weights of actor + "
      "critic + flow), %.1f GB/s over 256 MB\n",
      read_bandwidth(static_cast<int64_t>((actor_mb + critic_mb + flow_mb) * 1e6), 20),
      actor_mb + critic_mb + flow_mb, read_bandwidth(int64_t{256} << 20, 5));
  for (int64_t rows : {1, 3, 21}) {
    const auto [gbs, gflops] = dense_rate(rows, 8, reps);
    std::printf(
        "DenseLayer [%2lld, 1024] x 1024^2 over 8 layers (32 MB): %.1f GB/s, %.1f GFLOP/s\n",
        static_cast<long long>(rows), gbs, gflops);
  }
  std::printf("DenseLayer kernel: %s\n", DenseLayer::vectorised() ? "AVX-512" : "portable");
  // What a sync costs on each path (prospec_train syncs after every update): libtorch copies the
  // learner's modules, fast acting packs the learner's actor and critic instead of copying them.
  const auto config = make_config(false, {});
  Learner learner(config, walker_spec());
  ActingModel slow(make_config(false, {"system.fast_acting=false"}), walker_spec());
  ActingModel quick(config, walker_spec());
  const auto sync = interleaved_medians(
      {[&] { slow.sync_from(learner); }, [&] { quick.sync_from(learner); }}, 2, 20);
  std::printf("sync_from (state, Table 14 sizes): libtorch %.2f ms, fast %.2f ms\n", sync[0],
              sync[1]);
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
  const auto compute = encoder_compute(config, shape);
  Encoder encoder(config.network, shape, compute), target_encoder(config.network, shape, compute);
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

// ----- 3. a state update at the configured sizes, part by part -----

// Where a full ProSpec state update's time goes beyond plain SAC's, at the batch and cycle
// sizes of the config (--profile config/profiles/cpu_state.yaml: what the state grids run).
// Issue 28's target is a full run <= 2x plain SAC's wall time. Learner::update variants and
// the objective's parts (forward + backward each) run interleaved.
void update_parts(int reps) {
  const auto spec = walker_spec();
  const std::vector<std::pair<const char*, std::vector<std::string>>> variants = {
      {"SAC only",
       {"prospec.planner_enabled=false", "prospec.prediction_loss=false",
        "prospec.cycle_loss=false"}},
      {"+ prediction (ProSpec-NC)", {"prospec.cycle_loss=false"}},
      {"full ProSpec", {}},
  };
  std::vector<std::unique_ptr<Learner>> learners;
  std::vector<std::function<void()>> calls;
  for (const auto& variant : variants) {
    learners.push_back(std::make_unique<Learner>(make_config(false, variant.second), spec));
    fill_replay(learners.back()->replay(), 1500, 500);
    auto* learner = learners.back().get();
    calls.emplace_back([learner] { (void)learner->update(0); });
  }
  const auto config = make_config(false, {});
  const int64_t b = config.sac.batch_size, u = config.prospec.prediction_steps;
  const int64_t latent = config.network.latent_dim, actions = spec.action_dim;
  const auto shape = observation_shape(config, spec);
  const auto compute = encoder_compute(config, shape);
  Encoder target_encoder(config.network, shape, compute);
  auto dynamics = make_latent_dynamics(config.prospec, latent, actions);
  ProSpecObjective objective(config.prospec, dynamics, latent, actions, config.system.seed);
  torch::optim::Adam optimizer(objective.parameters(), torch::optim::AdamOptions(1e-4));
  SequenceBatch batch;
  batch.first_obs = torch::randn({b, spec.state_dim});
  batch.future_obs = torch::randn({b, u, spec.state_dim});
  batch.actions = torch::rand({b, u, actions}) * 2 - 1;
  batch.rewards = torch::zeros({b, u});
  batch.valid = torch::ones({b, u});
  const auto z = torch::tanh(torch::randn({b, latent})).requires_grad_(true);
  std::map<std::string, double> stats;
  auto* flow = dynamic_cast<FlowDynamics*>(dynamics.get());
  calls.emplace_back(
      [&] { objective.prediction_loss(z, batch, *target_encoder, stats).backward(); });
  calls.emplace_back([&] { objective.cycle_loss(z, batch, *target_encoder, stats).backward(); });
  calls.emplace_back([&] { objective.loss(z, batch, *target_encoder, 0, stats).backward(); });
  calls.emplace_back([&] {
    if (flow) flow->orthogonal_weight().sum().backward();
  });
  calls.emplace_back([&] {
    torch::nn::utils::clip_grad_norm_(objective.parameters(), 10.0);
    optimizer.step();
  });
  calls.emplace_back([&] { objective.update_targets(); });
  const auto ms = interleaved_medians(calls, 3, reps);
  std::printf("state update parts, batch %lld, cycle %lld starts x M = %lld, t = %lld, U = %lld:\n",
              static_cast<long long>(b), static_cast<long long>(config.prospec.cycle_batch),
              static_cast<long long>(config.prospec.virtual_trajectories),
              static_cast<long long>(config.prospec.cycle_horizon), static_cast<long long>(u));
  for (size_t i = 0; i < variants.size(); ++i) {
    std::printf("  Learner::update %-26s median %7.2f ms", variants[i].first, ms[i]);
    if (i > 0) std::printf("  (%.2fx SAC)", ms[i] / ms[0]);
    std::printf("\n");
  }
  const char* parts[] = {"prediction loss fwd+bwd",      "cycle loss fwd+bwd",
                         "whole auxiliary loss fwd+bwd", "orthogonal weight W fwd+bwd",
                         "aux clip + Adam step",         "heads' EMA target update"};
  for (size_t i = 0; i < std::size(parts); ++i) {
    std::printf("  %-40s median %7.2f ms\n", parts[i], ms[variants.size() + i]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"prospec_benchmark: acting, planning and ProSpec update costs"};
  int threads = 1;
  bool quick = false, no_pixel_updates = false;
  app.add_option("--threads", threads, "libtorch threads")->check(CLI::Range(1, 1 << 30));
  app.add_flag("--quick", quick, "fewer repetitions");
  app.add_option("--set", g_overrides,
                 "config override for every measurement, e.g. system.encoder_precision=bf16 "
                 "(repeatable)");
  app.add_flag("--no-pixel-updates", no_pixel_updates, "skip the pixel update benchmark");
  app.add_flag("--cpu-time", use_cpu_time, "time by thread CPU time, not the wall clock");
  bool acting_only = false, parts_only = false;
  app.add_flag("--acting-only", acting_only, "acting and planning only (no update benchmark)");
  app.add_option("--profile", g_profiles,
                 "partial config for every measurement, e.g. config/profiles/cpu_state.yaml "
                 "(repeatable, before --set)")
      ->check(CLI::ExistingFile);
  app.add_flag("--update-parts", parts_only,
               "only the state update part by part, at the configured sizes (with --profile)");
  CLI11_PARSE(app, argc, argv);
  const bool pixel_updates = !no_pixel_updates;
  keep_freed_memory_in_process();            // as prospec_train and prospec_agent run
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line, also into a file or a pipe
  torch::set_num_threads(threads);
  torch::manual_seed(1);
  std::printf("threads %d, %s\n", threads, use_cpu_time ? "thread CPU time" : "wall clock");
  if (parts_only) {
    update_parts(quick ? 20 : 100);
    return 0;
  }
  const int act_reps = quick ? 50 : 300;
  acting_benchmark(false, act_reps);
  acting_benchmark(true, quick ? 20 : 100);
  planner_only_benchmark(act_reps);
  if (acting_only) return 0;
  update_benchmark(false, quick ? 4 : 10);
  if (pixel_updates) update_benchmark(true, quick ? 2 : 4);
  return 0;
}
