// OSMesa and EGL render the same walker and cartpole states to the same pixels, within a
// tolerance measured on Mesa (docs/architecture.md, "Rendering"). MuJoCo 2.2 uses one GL library
// per process, so each backend renders in a child process of its own and sends its frames back
// through a pipe; the test process itself never creates a GL context.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>

#include "prospec/sim/environment.h"
#include "prospec/sim/gl_context_factory.h"
#include "prospec/sim/offscreen_renderer.h"
#include "prospec/sim/render_backend.h"

namespace prospec::sim {
namespace {

// Largest and mean absolute difference per 8-bit channel allowed between the two backends.
// Measured with Mesa 22.3 (Debian 12) and 25.0 (Debian 13), llvmpipe behind both: max 0, mean 0
// over these 24 frames; the margin leaves room for a Mesa update changing one backend's
// rasteriser settings before the other's.
constexpr int kMaxChannelDifference = 8;
constexpr double kMeanChannelDifference = 0.05;

struct ChildResult {
  bool ok = false;
  std::string bytes;  // the frames (ok) or the error text
};

// Runs `work` in a forked child; what it returns (or the what() of what it throws) comes back.
ChildResult run_in_child(const std::function<std::string()>& work) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    std::string out;
    char status = 0;
    try {
      out = work();
    } catch (const std::exception& e) {
      out = e.what();
      status = 1;
    }
    const auto write_all = [&](const char* p, size_t n) {
      while (n > 0) {
        const ssize_t w = write(fds[1], p, n);
        if (w <= 0) _exit(3);
        p += w;
        n -= static_cast<size_t>(w);
      }
    };
    write_all(&status, 1);
    write_all(out.data(), out.size());
    close(fds[1]);
    _exit(0);  // no atexit handlers: the GL libraries' teardown belongs to no test
  }
  close(fds[1]);
  std::string received;
  char buffer[65536];
  ssize_t n;
  while ((n = read(fds[0], buffer, sizeof(buffer))) > 0) received.append(buffer, n);
  close(fds[0]);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  ChildResult r;
  if (received.empty() || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
    r.bytes = "child ended without a result (status " + std::to_string(wstatus) + ")";
    return r;
  }
  r.ok = received[0] == 0;
  r.bytes = received.substr(1);
  return r;
}

constexpr int kStepsPerTask = 11;  // 12 frames each: the reset's and 11 steps'

// Frames of walker_walk and cartpole_swingup (reset, then fixed actions) rendered with `backend`.
std::string render_frames(RenderBackend backend, double* ms_per_frame) {
  std::string frames;
  double seconds = 0;
  int count = 0;
  for (const char* task : {"walker_walk", "cartpole_swingup"}) {
    EnvironmentOptions o;
    o.task = task;
    o.image_width = o.image_height = 100;  // env.render_size of the configs
    o.render_backend = backend;
    o.seed = 7;
    Environment env(o);
    TimeStep ts = env.reset();
    frames.append(ts.image.begin(), ts.image.end());
    std::vector<double> action(env.spec().action_dim);
    for (int i = 0; i < kStepsPerTask; ++i) {
      for (size_t j = 0; j < action.size(); ++j) action[j] = std::sin(0.7 * i + j);
      ts = env.step(action);
      frames.append(ts.image.begin(), ts.image.end());
    }
    // Render speed of this backend (the state is fixed: rendering only).
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 20; ++i) env.render();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    count += 20;
  }
  *ms_per_frame = 1000 * seconds / count;
  return frames;
}

TEST(RenderBackends, OsmesaAndEglRenderTheSamePixels) {
  double osmesa_ms = 0, egl_ms = 0;
  const ChildResult osmesa = run_in_child([&] {
    double ms;
    std::string f = render_frames(RenderBackend::kOsmesa, &ms);
    return std::string(reinterpret_cast<const char*>(&ms), sizeof ms) + f;
  });
  ASSERT_TRUE(osmesa.ok) << osmesa.bytes;
  const ChildResult egl = run_in_child([&] {
    double ms;
    std::string f = render_frames(RenderBackend::kEgl, &ms);
    return std::string(reinterpret_cast<const char*>(&ms), sizeof ms) + f;
  });
  if (!egl.ok && std::getenv("PROSPEC_REQUIRE_EGL") == nullptr)
    GTEST_SKIP() << "EGL unavailable here (" << egl.bytes << "); set PROSPEC_REQUIRE_EGL=1 to fail";
  ASSERT_TRUE(egl.ok) << egl.bytes;
  std::memcpy(&osmesa_ms, osmesa.bytes.data(), sizeof osmesa_ms);
  std::memcpy(&egl_ms, egl.bytes.data(), sizeof egl_ms);
  const std::string a = osmesa.bytes.substr(sizeof(double)), b = egl.bytes.substr(sizeof(double));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 2u * (kStepsPerTask + 1) * 100 * 100 * 3);
  int max_difference = 0;
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const int d = std::abs(int(uint8_t(a[i])) - int(uint8_t(b[i])));
    max_difference = std::max(max_difference, d);
    sum += d;
  }
  const double mean = sum / a.size();
  std::printf("osmesa %.2f ms/frame, egl %.2f ms/frame (100x100); max |diff| %d, mean %.5f\n",
              osmesa_ms, egl_ms, max_difference, mean);
  EXPECT_LE(max_difference, kMaxChannelDifference);
  EXPECT_LE(mean, kMeanChannelDifference);
}

TEST(RenderBackends, AutoPicksEglAndTheProcessKeepsItsBackend) {
  const ChildResult r = run_in_child([] {
    EnvironmentOptions o;
    o.task = "cartpole_swingup";
    o.render_backend = RenderBackend::kAuto;
    Environment first(o);
    std::string log = render_backend_name(process_render_backend());
    // The other concrete backend is refused with a clear error; auto follows the process.
    const RenderBackend other = process_render_backend() == RenderBackend::kEgl
                                    ? RenderBackend::kOsmesa
                                    : RenderBackend::kEgl;
    try {
      o.render_backend = other;
      Environment second(o);
      log += " second-accepted";
    } catch (const std::runtime_error& e) {
      log += std::string(" refused: ") + e.what();
    }
    o.render_backend = RenderBackend::kAuto;
    Environment third(o);
    if (third.render().empty()) log += " empty";
    return log;
  });
  ASSERT_TRUE(r.ok) << r.bytes;
  // auto falls back to OSMesa only where EGL is missing; either way the rest holds.
  EXPECT_TRUE(r.bytes.rfind("egl ", 0) == 0 || r.bytes.rfind("osmesa ", 0) == 0) << r.bytes;
  EXPECT_NE(r.bytes.find(" refused: render backend "), std::string::npos) << r.bytes;
  EXPECT_NE(r.bytes.find("one GL library per process"), std::string::npos) << r.bytes;
  EXPECT_EQ(r.bytes.find("empty"), std::string::npos) << r.bytes;
}

TEST(RenderBackends, NamesParseAndBadNamesAreRefused) {
  EXPECT_EQ(parse_render_backend("osmesa"), RenderBackend::kOsmesa);
  EXPECT_EQ(parse_render_backend("egl"), RenderBackend::kEgl);
  EXPECT_EQ(parse_render_backend("auto"), RenderBackend::kAuto);
  for (auto b : {RenderBackend::kOsmesa, RenderBackend::kEgl, RenderBackend::kAuto})
    EXPECT_EQ(parse_render_backend(render_backend_name(b)), b);
  try {
    parse_render_backend("vulkan");
    ADD_FAILURE() << "vulkan accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "render backend 'vulkan' unknown: use osmesa, egl or auto");
  }
}

}  // namespace
}  // namespace prospec::sim
