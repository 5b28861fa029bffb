#include "prospec/sim/offscreen_renderer.h"

#include <mujoco/mujoco.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "prospec/sim/gl_context_factory.h"

namespace prospec::sim {

struct OffscreenRenderer::Impl {
  mjModel* model = nullptr;
  int width = 0, height = 0;
  std::unique_ptr<GlContext> gl;
  std::vector<uint8_t> bottom_up;  // mjr_readPixels output, before the row flip
  mjvScene scene;
  mjrContext context;
  mjvCamera camera;
  mjvOption option;
  bool scene_made = false, context_made = false;
};

OffscreenRenderer::OffscreenRenderer(mjModel* model, int width, int height, int camera,
                                     RenderBackend backend)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096)
    throw std::invalid_argument("image size must be in 1..4096, got " + std::to_string(width) +
                                "x" + std::to_string(height));
  if (camera < 0 || camera >= model->ncam)
    throw std::invalid_argument("camera " + std::to_string(camera) + " not in the model (it has " +
                                std::to_string(model->ncam) + ")");
  Impl& r = *impl_;
  r.model = model;
  r.width = width;
  r.height = height;
  model->vis.global.offwidth = width;
  model->vis.global.offheight = height;

  r.gl = make_gl_context(backend, width, height);
  r.gl->make_current();

  mjv_defaultScene(&r.scene);
  mjv_makeScene(model, &r.scene, 2000);
  r.scene_made = true;
  mjr_defaultContext(&r.context);
  mjr_makeContext(model, &r.context, mjFONTSCALE_100);
  r.context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("MuJoCo offscreen framebuffer not available");

  mjv_defaultCamera(&r.camera);
  r.camera.type = mjCAMERA_FIXED;
  r.camera.fixedcamid = camera;
  mjv_defaultOption(&r.option);
  r.bottom_up.resize(static_cast<size_t>(width) * height * 3);
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& r = *impl_;
  // mjr_freeContext deletes GL objects: the context must be current (the GlContext goes after).
  try {
    if (r.gl) r.gl->make_current();
  } catch (const std::runtime_error&) {  // a destructor must not throw; the GL objects leak
    return;
  }
  if (r.context_made) mjr_freeContext(&r.context);
  if (r.scene_made) mjv_freeScene(&r.scene);
}

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }
const std::string& OffscreenRenderer::description() const { return impl_->gl->description(); }

void OffscreenRenderer::render(const mjData* data, std::vector<uint8_t>& rgb) {
  Impl& r = *impl_;
  r.gl->make_current();
  // mjv_updateScene takes a non-const mjData (it does not modify the physics state).
  mjv_updateScene(r.model, const_cast<mjData*>(data), &r.option, nullptr, &r.camera, mjCAT_ALL,
                  &r.scene);
  const mjrRect viewport{0, 0, r.width, r.height};
  mjr_render(viewport, &r.scene, &r.context);
  mjr_readPixels(r.bottom_up.data(), nullptr, viewport, &r.context);
  // GL rows run bottom-up; images run top-down.
  const size_t row = static_cast<size_t>(r.width) * 3;
  rgb.resize(row * r.height);
  for (int y = 0; y < r.height; ++y)
    std::memcpy(rgb.data() + y * row, r.bottom_up.data() + (r.height - 1 - y) * row, row);
}

}  // namespace prospec::sim
