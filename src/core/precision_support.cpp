#include "prospec/core/precision_support.h"

namespace prospec::core {

bool cpu_has_native_bf16() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512bf16") || __builtin_cpu_supports("amx-bf16");
#else
  return false;  // no check written for other architectures: fp32, said in the note
#endif
}

std::string encoder_precision_note(const SystemConfig& system) {
  if (system.encoder_precision != "bf16" || system.device != "cpu" || cpu_has_native_bf16()) {
    return "";
  }
  return "system.encoder_precision is bf16 but this CPU has no native bf16 arithmetic "
         "(AVX512-BF16 or AMX): the encoder computes in fp32";
}

}  // namespace prospec::core
