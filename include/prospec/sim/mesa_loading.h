// How the GL backends load Mesa into a process that already holds another copy of LLVM.
// Mesa's software rasteriser (llvmpipe, in libgallium) calls the LLVM C API of the libLLVM it was
// built against. Debian 13's libtorch 2.6 links its own LLVM (for the TensorExpr JIT) statically
// and exports that LLVM's C API too; a Mesa loaded into prospec_train then binds those calls to
// torch's LLVM and crashes creating its first context (OSMesa and EGL alike; measured in the
// trixie chroot: prospec_train_pixels_test, SIGSEGV in OSMesaCreateContextExt). Loading Mesa with
// RTLD_DEEPBIND makes it, and the libLLVM it loads, look up their own symbols first.
#pragma once

namespace prospec::sim {

// True when the process already exports the LLVM C API (LLVMCloneModule) from a library other
// than Mesa's libLLVM, and deep binding is available (not under ASan/TSan, which refuse it).
bool mesa_needs_deep_binding();

// dlopen flags for a Mesa library: `base` plus RTLD_DEEPBIND when mesa_needs_deep_binding().
int mesa_dlopen_flags(int base);

}  // namespace prospec::sim
