// An OSMesa context (Mesa's software rasteriser, no display) drawing into a host-memory buffer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "prospec/sim/gl_context.h"

namespace prospec::sim {

class OsmesaContext : public GlContext {
 public:
  // Loads libOSMesa (kept for the life of the process) into the global symbol scope, where
  // MuJoCo looks for OSMesaGetProcAddress. Throws std::runtime_error when it cannot.
  OsmesaContext(int width, int height);
  ~OsmesaContext() override;
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void make_current() override;
  const std::string& description() const override { return description_; }

 private:
  struct Api;
  const Api* api_;
  void* context_ = nullptr;
  int width_, height_;
  std::vector<uint8_t> buffer_;  // OSMesa's default framebuffer (unused: MuJoCo draws to an FBO)
  std::string description_;
};

}  // namespace prospec::sim
