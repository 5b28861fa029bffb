#include "prospec/sim/render_backend.h"

#include <stdexcept>

namespace prospec::sim {

RenderBackend parse_render_backend(const std::string& name) {
  if (name == "osmesa") return RenderBackend::kOsmesa;
  if (name == "egl") return RenderBackend::kEgl;
  if (name == "auto") return RenderBackend::kAuto;
  throw std::invalid_argument("render backend '" + name + "' unknown: use osmesa, egl or auto");
}

const char* render_backend_name(RenderBackend backend) {
  switch (backend) {
    case RenderBackend::kOsmesa:
      return "osmesa";
    case RenderBackend::kEgl:
      return "egl";
    case RenderBackend::kAuto:
      break;
  }
  return "auto";
}

}  // namespace prospec::sim
