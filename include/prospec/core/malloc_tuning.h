// glibc serves every allocation above 32 MB with mmap and returns it with munmap, so each SAC
// update at batch 512 re-faults (and the kernel re-zeroes) gigabytes of fresh pages: that, not
// the arithmetic, made updates super-linear in batch size here (docs/studies/learning_core.md).
// Call once at program start, before threads: big blocks then come from the heap and stay there for
// reuse.
#pragma once

#include <malloc.h>

#include <limits>

namespace prospec::core {

inline bool keep_freed_memory_in_process() {
  const bool no_mmap = mallopt(M_MMAP_MAX, 0) == 1;
  // Keep up to 2 GiB (mallopt's int limit) free on top: a ProSpec pixel update at batch 512
  // frees over 1 GB at once (its U = 5 sequences), more than the 1 GiB this kept before.
  const bool no_trim = mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max()) == 1;
  return no_mmap && no_trim;
}

}  // namespace prospec::core
