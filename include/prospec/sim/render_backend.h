// Which GL implementation renders the camera images. MuJoCo 2.2 resolves its GL entry points
// process-wide (each mjr_makeContext looks up eglGetProcAddress, then OSMesaGetProcAddress, in the
// global symbol scope), so one process renders through one backend: the first renderer fixes it.
#pragma once

#include <string>

namespace prospec::sim {

enum class RenderBackend {
  kOsmesa,  // Mesa's off-screen software GL (libOSMesa.so.8); works everywhere, CPU only
  kEgl,     // EGL without a window: a GPU through EGL_EXT_platform_device, else Mesa surfaceless
  kAuto,    // EGL when a context can be made, else OSMesa (with a one-line log of why)
};

// "osmesa" | "egl" | "auto"; throws std::invalid_argument naming the accepted values otherwise.
RenderBackend parse_render_backend(const std::string& name);
const char* render_backend_name(RenderBackend backend);

}  // namespace prospec::sim
