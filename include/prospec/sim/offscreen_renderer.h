// Headless MuJoCo rendering through OSMesa (software GL): no display, no GLFW, no EGL.
// Each renderer owns its OSMesa context and makes it current on the calling thread before
// every GL call, so it may be used from any one thread at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

struct mjModel_;
struct mjData_;

namespace prospec::sim {

class OffscreenRenderer {
 public:
  // Sets model->vis.global.offwidth/offheight to the image size (MuJoCo 2.2 cannot resize the
  // offscreen buffer after mjr_makeContext). Throws std::invalid_argument on a bad size or
  // camera id, std::runtime_error when the GL context cannot be created.
  OffscreenRenderer(mjModel_* model, int width, int height, int camera);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const;
  int height() const;

  // Renders `data` (mj_forward must have run) into `rgb` (height*width*3, top row first).
  void render(const mjData_* data, std::vector<uint8_t>& rgb);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prospec::sim
