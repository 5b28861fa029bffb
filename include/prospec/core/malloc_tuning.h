// glibc serves every allocation above 32 MB with mmap and returns it with munmap, so each SAC
// update at batch 512 re-faults (and the kernel re-zeroes) gigabytes of fresh pages: that, not
// the arithmetic, made updates super-linear in batch size here (docs/BENCHMARKS.md). Call once at
// program start, before threads: big blocks then come from the heap and stay there for reuse.
#pragma once

#include <malloc.h>

namespace prospec::core {

inline bool keep_freed_memory_in_process() {
  const bool no_mmap = mallopt(M_MMAP_MAX, 0) == 1;
  const bool no_trim = mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;  // keep up to 1 GiB free on top
  return no_mmap && no_trim;
}

}  // namespace prospec::core
