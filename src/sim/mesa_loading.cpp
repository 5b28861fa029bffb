#include "prospec/sim/mesa_loading.h"

#include <dlfcn.h>

namespace prospec::sim {
namespace {

constexpr bool kSanitized =
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
    true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
    true;
#else
    false;
#endif
#else
    false;
#endif

}  // namespace

bool mesa_needs_deep_binding() {
  if (kSanitized) return false;  // their dlopen interceptor aborts on RTLD_DEEPBIND
  // Asked once, before any Mesa is loaded: afterwards Mesa's own libLLVM would answer too.
  static const bool foreign_llvm = dlsym(RTLD_DEFAULT, "LLVMCloneModule") != nullptr;
  return foreign_llvm;
}

int mesa_dlopen_flags(int base) { return base | (mesa_needs_deep_binding() ? RTLD_DEEPBIND : 0); }

}  // namespace prospec::sim
