// Creates the GL context of one OffscreenRenderer for a requested backend. The backend the first
// context got is the process's from then on (see render_backend.h): asking for the other one
// later throws std::runtime_error, and kAuto then means that one. The GL libraries are loaded at
// run time (dlopen), so a binary runs where only one of libEGL.so.1 and libOSMesa.so.8 exists.
#pragma once

#include <memory>

#include "prospec/sim/gl_context.h"
#include "prospec/sim/render_backend.h"

namespace prospec::sim {

// Throws std::runtime_error with the reason when no context of that backend can be made.
std::unique_ptr<GlContext> make_gl_context(RenderBackend backend, int width, int height);

// The backend of this process's contexts (kAuto before the first one).
RenderBackend process_render_backend();

}  // namespace prospec::sim
