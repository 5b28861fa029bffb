// Headless MuJoCo rendering through OSMesa (software GL) or EGL (a GPU, or Mesa surfaceless):
// no display, no GLFW. Each renderer owns its GL context (gl_context.h) and makes it current on
// the calling thread before every GL call, so it may be used from any one thread at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "prospec/sim/render_backend.h"

struct mjModel_;
struct mjData_;

namespace prospec::sim {

class OffscreenRenderer {
 public:
  // Sets model->vis.global.offwidth/offheight to the image size (MuJoCo 2.2 cannot resize the
  // offscreen buffer after mjr_makeContext). Throws std::invalid_argument on a bad size or
  // camera id, std::runtime_error when the GL context cannot be created (or `backend` is not
  // the one this process already renders with: render_backend.h).
  OffscreenRenderer(mjModel_* model, int width, int height, int camera,
                    RenderBackend backend = RenderBackend::kOsmesa);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const;
  int height() const;

  // Renders `data` (mj_forward must have run) into `rgb` (height*width*3, top row first).
  void render(const mjData_* data, std::vector<uint8_t>& rgb);

  // What renders (backend, platform, GL_RENDERER), for logs.
  const std::string& description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prospec::sim
