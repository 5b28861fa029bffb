// A window-less EGL context: on a GPU through EGL_EXT_platform_device (the NVIDIA driver), else
// Mesa's EGL_MESA_platform_surfaceless (llvmpipe on a CPU-only machine, so the same code path is
// tested there). No surface at all: MuJoCo renders into its own framebuffer object.
#pragma once

#include <string>

#include "prospec/sim/gl_context.h"

namespace prospec::sim {

class EglContext : public GlContext {
 public:
  // Loads libEGL.so.1 with RTLD_LOCAL and moves it into the global symbol scope (where MuJoCo
  // finds eglGetProcAddress) only once a context works, so that a failed attempt leaves OSMesa
  // usable. Throws std::runtime_error naming what failed.
  EglContext();
  ~EglContext() override;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void make_current() override;
  const std::string& description() const override { return description_; }

  struct Api;  // the entry points loaded from libEGL (egl_context.cpp)

 private:
  const Api* api_;
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_;
};

}  // namespace prospec::sim
