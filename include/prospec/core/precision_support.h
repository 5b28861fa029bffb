// Whether this machine can run the encoder precision a config asks for, without torch (the ROS
// node says so at start; encoder_compute() in sac_learner.h acts on it).
#pragma once

#include <string>

#include "prospec/core/config.h"

namespace prospec::core {

// Whether this CPU has native bf16 arithmetic (x86: AVX512-BF16 or AMX-BF16). Emulated bf16 is
// slower than fp32, so bf16 is only used where this holds (or on a GPU).
bool cpu_has_native_bf16();

// Empty when `system`'s encoder precision runs as asked; else the one line that says it falls
// back to fp32, and why.
std::string encoder_precision_note(const SystemConfig& system);

}  // namespace prospec::core
