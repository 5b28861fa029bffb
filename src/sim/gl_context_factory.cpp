#include "prospec/sim/gl_context_factory.h"

#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>

#include "prospec/sim/egl_context.h"
#include "prospec/sim/osmesa_context.h"

namespace prospec::sim {
namespace {

std::mutex backend_mutex;
RenderBackend chosen = RenderBackend::kAuto;  // kAuto until the first context exists

std::unique_ptr<GlContext> make_concrete(RenderBackend backend, int width, int height) {
  if (backend == RenderBackend::kEgl) return std::make_unique<EglContext>();
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace

std::unique_ptr<GlContext> make_gl_context(RenderBackend backend, int width, int height) {
  std::lock_guard<std::mutex> lock(backend_mutex);
  if (chosen != RenderBackend::kAuto) {
    if (backend != RenderBackend::kAuto && backend != chosen)
      throw std::runtime_error(std::string("render backend ") + render_backend_name(backend) +
                               " requested, but this process already renders with " +
                               render_backend_name(chosen) +
                               " (MuJoCo 2.2 uses one GL library per process)");
    return make_concrete(chosen, width, height);
  }
  std::unique_ptr<GlContext> context;
  if (backend == RenderBackend::kAuto) {
    try {
      context = make_concrete(RenderBackend::kEgl, width, height);
      chosen = RenderBackend::kEgl;
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "prospec: render backend auto: EGL unavailable (%s), using OSMesa\n",
                   e.what());
      context = make_concrete(RenderBackend::kOsmesa, width, height);
      chosen = RenderBackend::kOsmesa;
    }
  } else {
    context = make_concrete(backend, width, height);
    chosen = backend;
  }
  // Once per process: what renders (the renderer string tells a GPU from llvmpipe).
  std::fprintf(stderr, "prospec: rendering with %s\n", context->description().c_str());
  return context;
}

RenderBackend process_render_backend() {
  std::lock_guard<std::mutex> lock(backend_mutex);
  return chosen;
}

}  // namespace prospec::sim
