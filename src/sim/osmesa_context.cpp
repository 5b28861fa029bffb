#include "prospec/sim/osmesa_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <stdexcept>

#include "prospec/sim/mesa_loading.h"

namespace prospec::sim {

// The OSMesa entry points, resolved once from the library loaded at run time.
struct OsmesaContext::Api {
  decltype(&OSMesaCreateContextExt) create = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy = nullptr;
  decltype(&glGetString) get_string = nullptr;
  std::string error;  // why loading failed (empty when it worked)
};

namespace {

template <typename F>
void resolve(void* library, const char* name, F& function, std::string& error) {
  function = reinterpret_cast<F>(dlsym(library, name));
  if (!function && error.empty()) error = std::string("libOSMesa has no ") + name;
}

}  // namespace

OsmesaContext::OsmesaContext(int width, int height) : width_(width), height_(height) {
  static const Api api = [] {
    Api a;
    // RTLD_GLOBAL: MuJoCo's loader looks OSMesaGetProcAddress up in the global scope.
    void* library = nullptr;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"})
      if ((library = dlopen(name, mesa_dlopen_flags(RTLD_NOW | RTLD_GLOBAL)))) break;
    if (!library) {
      a.error = std::string("cannot load libOSMesa.so.8 (Debian: libosmesa6): ") + dlerror();
      return a;
    }
    resolve(library, "OSMesaCreateContextExt", a.create, a.error);
    resolve(library, "OSMesaMakeCurrent", a.make_current, a.error);
    resolve(library, "OSMesaDestroyContext", a.destroy, a.error);
    resolve(library, "glGetString", a.get_string, a.error);
    return a;  // the library stays loaded: Mesa's drivers do not support unloading
  }();
  if (!api.error.empty()) throw std::runtime_error(api.error);
  api_ = &api;
  // RGBA, 24-bit depth, 8-bit stencil, no accumulation buffer.
  context_ = api_->create(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!context_) throw std::runtime_error("OSMesaCreateContextExt failed");
  buffer_.resize(static_cast<size_t>(width) * height * 4);
  make_current();
  const auto* renderer = api_->get_string(GL_RENDERER);
  description_ = std::string("OSMesa, ") +
                 (renderer ? reinterpret_cast<const char*>(renderer) : "unknown renderer");
}

OsmesaContext::~OsmesaContext() {
  if (context_) api_->destroy(static_cast<OSMesaContext>(context_));
}

void OsmesaContext::make_current() {
  if (!api_->make_current(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                          width_, height_))
    throw std::runtime_error("OSMesaMakeCurrent failed");
}

}  // namespace prospec::sim
