// A GL context MuJoCo's mjr_* functions can draw with. They draw into MuJoCo's own offscreen
// framebuffer object, so the context needs no window or visible surface: any current context
// with the legacy (compatibility) GL API will do.
#pragma once

#include <string>

namespace prospec::sim {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current on the calling thread; throws std::runtime_error on failure.
  virtual void make_current() = 0;
  // What renders, for logs: backend, platform and GL_RENDERER (e.g. "EGL surfaceless, llvmpipe").
  virtual const std::string& description() const = 0;
};

}  // namespace prospec::sim
