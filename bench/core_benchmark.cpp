// prospec_core_benchmark: this CPU's GEMM rate, the encoder's forward+backward scaling with batch
// size (the super-linear conv backward of debian_stack.md), full SAC update times with their FLOP
// counts and % of the GEMM rate, and the replay's memory for 100k 84x84 steps.
//   prospec_core_benchmark [--threads 1,2] [--quick]
// FLOPs are counted analytically (multiply-add = 2 FLOPs) from the layer shapes: conv
// 2*Cin*k*k*Cout*Hout*Wout, linear 2*in*out; backward = 2x forward (input and weight grads).
#include <ATen/Parallel.h>
#include <torch/torch.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "prospec/core/augmentation.h"
#include "prospec/core/generators.h"
#include "prospec/core/malloc_tuning.h"
#include "prospec/core/networks.h"
#include "prospec/core/replay_buffer.h"
#include "prospec/core/sac_learner.h"

namespace {

using namespace prospec::core;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Median-free simple timing: warm-up once, then the mean of `reps` runs.
template <typename F>
double time_it(F&& f, int reps) {
  f();
  const auto t = Clock::now();
  for (int i = 0; i < reps; ++i) f();
  return seconds_since(t) / reps;
}

double gemm_gflops(int64_t n) {
  auto a = torch::randn({n, n}), b = torch::randn({n, n});
  const double s = time_it([&] { (void)torch::mm(a, b); }, 5);
  return 2.0 * n * n * n / s / 1e9;
}

// Forward FLOPs of the pixel encoder for one sample (convs + fc).
double encoder_flops(const NetworkConfig& n, int64_t channels, int64_t side) {
  double flops = 0;
  int64_t in = channels, s = side;
  for (int i = 0; i < n.num_conv_layers; ++i) {
    s = (i == 0) ? (s - 3) / 2 + 1 : s - 2;
    flops += 2.0 * in * 9 * n.num_filters * s * s;
    in = n.num_filters;
  }
  return flops + 2.0 * in * s * s * n.latent_dim;
}

double mlp_flops(int64_t in, int64_t hidden, int64_t out) {
  return 2.0 * (in * hidden + hidden * hidden + hidden * out);
}

// FLOPs of one Learner::update() per sample, averaged over the actor's every-2nd update:
// target: online enc(next) + target enc(next) + actor + target critic; critic: enc fwd+bwd +
// critic fwd+bwd; actor (every 2nd): enc(obs) no-grad + actor fwd+bwd + critic fwd+bwd.
double update_flops_per_sample(const Config& c, double enc) {
  const int64_t a = 6, d = c.network.latent_dim, h = c.network.hidden_dim;
  const double actor = mlp_flops(d, h, 2 * a), critic = 2 * mlp_flops(d + a, h, 1);
  const double target = 2 * enc + actor + critic;
  const double critic_step = 3 * enc + 3 * critic;
  const double actor_step = (enc + 3 * actor + 3 * critic) / c.sac.actor_update_every_updates;
  return target + critic_step + actor_step;
}

Config bench_config(bool pixels, int batch, int micro) {
  Config c = parse_config("");
  std::vector<std::string> o = {"prospec.planner_enabled=false",
                                "prospec.prediction_loss=false",
                                "prospec.cycle_loss=false",
                                "replay.capacity=4000",
                                "sac.batch_size=" + std::to_string(batch),
                                "sac.encoder_micro_batch=" + std::to_string(micro)};
  if (!pixels) o.push_back("env.observation=state");
  apply_overrides(c, o);
  return c;
}

AgentSpec walker_spec() {
  AgentSpec s;
  s.task = "walker_walk";
  s.state_dim = 24;
  s.action_dim = 6;
  s.action_low.assign(6, -1);
  s.action_high.assign(6, 1);
  return s;
}

void fill_random(ReplayBuffer& replay, int64_t steps, int64_t episode_length) {
  const auto& l = replay.layout();
  ReplayObservation obs;
  auto gen = make_generator(1, GeneratorRole::kReplay);
  auto next = [&] {
    if (l.pixels) {
      auto img = torch::randint(0, 256, {l.frame_height * l.frame_width * 3}, gen, torch::kUInt8);
      obs.image.assign(img.data_ptr<uint8_t>(), img.data_ptr<uint8_t>() + img.numel());
    } else {
      auto s = torch::randn({l.state_dim}, gen);
      obs.state.assign(s.data_ptr<float>(), s.data_ptr<float>() + s.numel());
    }
    return obs;
  };
  std::vector<float> action(l.action_dim, 0.1f);
  for (int64_t i = 0; i < steps; ++i) {
    if (i % (episode_length + 1) == 0) {
      replay.add_first(next());
    } else {
      replay.add(action, 0.5, 1.0, next(), i % (episode_length + 1) == episode_length);
    }
  }
}

void update_benchmark(bool pixels, int batch, int micro, int reps, double gemm) {
  Config c = bench_config(pixels, batch, micro);
  Learner learner(c, walker_spec());
  fill_random(learner.replay(), 1200, 500);
  const double s = time_it([&] { learner.update(0); }, reps);
  const double enc = pixels ? encoder_flops(c.network, 9, 84) : 2.0 * (24 * 256 + 256 * 50);
  const double flops = update_flops_per_sample(c, enc) * batch;
  std::printf(
      "update %-6s batch %3d micro %3d: %8.3f s  %7.1f GFLOP/update  %6.1f GFLOP/s  "
      "%5.1f%% of GEMM\n",
      pixels ? "pixels" : "state", batch, micro, s, flops / 1e9, flops / s / 1e9,
      100.0 * flops / s / 1e9 / gemm);
}

// One pixel update per encoder path, fp32 first (the reference of the same run): SAC alone and
// full ProSpec (Table 14's prediction and cycle losses, planner off: acting is not measured).
struct EncoderPath {
  const char* name;
  const char* precision;
  bool channels_last;
  int micro;
};

void precision_benchmark(int batch, bool prospec, int reps, double gemm) {
  const EncoderPath paths[] = {{"fp32, micro 64 (the fp32 default)", "fp32", false, 64},
                               {"bf16, micro 64", "bf16", false, 64},
                               {"bf16, one pass", "bf16", false, 0},
                               {"bf16, channels-last, micro 64", "bf16", true, 64},
                               {"bf16, channels-last, one pass", "bf16", true, 0}};
  double reference = 0;
  for (const auto& path : paths) {
    Config c = bench_config(true, batch, path.micro);
    std::vector<std::string> o = {
        std::string("system.encoder_precision=") + path.precision,
        std::string("system.encoder_channels_last=") + (path.channels_last ? "true" : "false")};
    if (prospec) {
      o.push_back("prospec.prediction_loss=true");
      o.push_back("prospec.cycle_loss=true");
    }
    apply_overrides(c, o);
    std::string note;
    encoder_compute(c, observation_shape(c, walker_spec()), &note);
    if (!note.empty()) {
      std::printf("  %s: skipped: %s\n", path.name, note.c_str());
      continue;
    }
    Learner learner(c, walker_spec());
    fill_random(learner.replay(), 1200, 500);
    const double s = time_it([&] { learner.update(60000); }, reps);
    if (reference == 0) reference = s;
    const double enc = encoder_flops(c.network, 9, 84);
    const double flops = update_flops_per_sample(c, enc) * batch;
    std::printf(
        "  %-5s %-7s batch %3d %-34s %7.3f s  x%.2f of fp32  %6.1f GFLOP/s (SAC part)  "
        "%5.1f%% of fp32 GEMM\n",
        "pixel", prospec ? "ProSpec" : "SAC", batch, path.name, s, reference / s, flops / s / 1e9,
        100.0 * flops / s / 1e9 / gemm);
  }
}

double bf16_gemm_gflops(int64_t n) {
  auto a = torch::randn({n, n}).to(torch::kBFloat16), b = torch::randn({n, n}).to(torch::kBFloat16);
  const double s = time_it([&] { (void)torch::mm(a, b); }, 5);
  return 2.0 * n * n * n / s / 1e9;
}

// Encoder forward + backward + Adam step alone, at one batch size, optionally micro-batched.
void encoder_scaling(int batch, int micro, bool channels_last, double gemm) {
  NetworkConfig n;
  Encoder enc(n, ObservationShape{true, 9, 84, 84, 0});
  if (channels_last) {
    for (auto& p : enc->parameters()) {
      if (p.dim() == 4) p.set_data(p.contiguous(torch::MemoryFormat::ChannelsLast));
    }
  }
  torch::optim::Adam opt(enc->parameters(), 1e-4);
  auto obs = torch::randint(0, 256, {batch, 9, 84, 84}, torch::kUInt8).to(torch::kFloat32);
  if (channels_last) obs = obs.contiguous(torch::MemoryFormat::ChannelsLast);
  const double s = time_it(
      [&] {
        opt.zero_grad();
        const int64_t chunk = micro > 0 ? micro : batch;
        std::vector<torch::Tensor> parts;
        for (const auto& part : obs.split(chunk, 0)) parts.push_back(enc->forward(part));
        torch::cat(parts, 0).pow(2).mean().backward();
        opt.step();
      },
      2);
  const double flops = 3 * encoder_flops(n, 9, 84) * batch;
  std::printf("encoder fwd+bwd batch %3d micro %3d%s: %8.3f s  %6.1f GFLOP/s  %5.1f%% of GEMM\n",
              batch, micro, channels_last ? " channels_last" : "", s, flops / s / 1e9,
              100.0 * flops / s / 1e9 / gemm);
}

// The input side of an update alone: replay sampling (uint8 gather of the frame stacks) and the
// augmentation of obs and next_obs.
void sampling_benchmark(int batch) {
  Config c = bench_config(true, batch, 0);
  Learner learner(c, walker_spec());
  fill_random(learner.replay(), 1200, 500);
  auto gen = make_generator(2, GeneratorRole::kReplay);
  Augmenter aug(c.augmentation, c.env.render_size, c.env.image_size);
  ReplayBatch raw;
  const double sample = time_it([&] { raw = learner.replay().sample(batch, 0, gen); }, 3);
  const double augment = time_it(
      [&] {
        (void)aug.augment(raw.obs, gen);
        (void)aug.augment(raw.next_obs, gen);
      },
      3);
  std::printf("input batch %3d: replay sample %.3f s, augment obs+next_obs %.3f s\n", batch, sample,
              augment);
  // With the ProSpec losses' sequences (U = 5 future observations per row, augmented as well).
  const double sample_u = time_it([&] { raw = learner.replay().sample(batch, 5, gen); }, 3);
  const double augment_u = time_it([&] { (void)aug.augment(raw.future_obs, gen); }, 3);
  std::printf("input batch %3d, U = 5: replay sample %.3f s, augment future_obs %.3f s\n", batch,
              sample_u, augment_u);
}

// DrQ's shift (the CPU pixel profile's augmentation) of a batch's U = 5 sequences: read from the
// uint8 frames (the CPU path) against pad-then-crop in float (the path before 2026-12-24, still
// the one for float and CUDA frames), on the same frames.
void shift_benchmark(int batch) {
  AugmentationConfig shift = parse_config("").augmentation;
  shift.mode = "shift";
  Augmenter aug(shift, 84, 84);
  auto bytes = torch::randint(0, 256, {batch, 5, 9, 84, 84}, torch::kUInt8);
  auto gen = make_generator(2, GeneratorRole::kAugmentation);
  const double from_bytes = time_it([&] { (void)aug.augment(bytes, gen); }, 3);
  const double padded = time_it([&] { (void)aug.augment(bytes.to(torch::kFloat32), gen); }, 3);
  std::printf("shift future_obs batch %3d x 5: from bytes %.3f s, pad then crop in float %.3f s\n",
              batch, from_bytes, padded);
}

int64_t rss_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  }
  return -1;
}

void replay_memory() {
  ReplayLayout l;
  l.frame_height = l.frame_width = 84;
  l.action_dim = 6;
  l.capacity = 100000;
  const int64_t before = rss_bytes();
  ReplayBuffer replay(l);
  fill_random(replay, 100000, 500);
  const int64_t after = rss_bytes();
  std::printf(
      "replay 100k steps of 84x84x3: %.2f GiB resident (%.0f bytes/step measured, "
      "%lld bytes/step by layout)\n",
      (after - before) / double(1 << 30), (after - before) / 1e5,
      static_cast<long long>(replay.bytes_per_step()));
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  CLI::App app{"prospec_core_benchmark: encoder, sampling and update throughput of the core"};
  bool glibc_malloc = false, quick = false, skip_replay = false, updates_only = false;
  std::vector<int> threads = {1, 2};
  app.add_flag("--glibc-default-malloc", glibc_malloc,
               "leave glibc's malloc thresholds as they are");
  app.add_flag("--quick", quick, "fewer repetitions");
  app.add_flag("--no-replay", skip_replay, "skip the replay memory figure");
  app.add_flag("--updates-only", updates_only, "only the update benchmarks");
  bool precision = false;
  app.add_flag("--precision", precision,
               "only the pixel update per encoder precision (fp32 / bf16, channels-last, micro "
               "batch), SAC and ProSpec at batch 128 and 512");
  app.add_option("--threads", threads, "libtorch thread counts to measure, e.g. 1,2")
      ->delimiter(',')
      ->check(CLI::Range(1, 1 << 30));
  CLI11_PARSE(app, argc, argv);
  const bool tuned = !glibc_malloc;
  if (tuned) keep_freed_memory_in_process();
  std::printf(
      "malloc: %s\n",
      tuned ? "big blocks kept in the heap (keep_freed_memory_in_process)"
            : "glibc default (mmap above 32 MB)");  // progress shows when redirected to a file
  std::printf("%s\n", torch::show_config().c_str());
  std::printf("mkldnn available: %s\n", at::hasMKLDNN() ? "yes" : "no");
  for (int t : threads) {
    torch::set_num_threads(t);
    const double gemm = gemm_gflops(2048);
    std::printf("\n== %d thread(s): GEMM 2048x2048 %.1f GFLOP/s\n", t, gemm);
    if (precision) {
      sampling_benchmark(512);
      for (int b : {128, 512}) shift_benchmark(b);
      std::printf("   bf16 GEMM 2048x2048 %.1f GFLOP/s; native bf16: %s\n", bf16_gemm_gflops(2048),
                  cpu_has_native_bf16() ? "yes" : "no");
      for (bool prospec : {false, true}) {
        for (int b : {128, 512}) precision_benchmark(b, prospec, quick ? 1 : 2, gemm);
      }
      continue;
    }
    if (!updates_only) {
      for (int b : {64, 128, 256, 512}) encoder_scaling(b, 0, false, gemm);
      encoder_scaling(512, 0, true, gemm);
      encoder_scaling(512, 64, false, gemm);
      encoder_scaling(512, 128, false, gemm);
    }
    sampling_benchmark(128);
    sampling_benchmark(512);
    for (int b : {128, 512}) shift_benchmark(b);
    update_benchmark(true, 128, 0, quick ? 1 : 3, gemm);
    update_benchmark(true, 512, 64, quick ? 1 : 2, gemm);
    update_benchmark(true, 512, 128, quick ? 1 : 2, gemm);
    if (!quick) update_benchmark(true, 512, 0, 1, gemm);
    update_benchmark(false, 512, 0, 20, gemm);
  }
  if (!skip_replay) replay_memory();
  return 0;
}
