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
  // One arena for every thread: a thread's own arena (the agent node's learner thread) gives
  // its freed heap back to the kernel whatever M_TRIM_THRESHOLD says, so the node's pixel
  // updates re-faulted their batches each time, twice the headless trainer's step (1.0 s
  // against 0.5 s on walker_walk; with one arena 0.5 s, docs/decisions.md).
  const bool one_arena = mallopt(M_ARENA_MAX, 1) == 1;
  const bool no_mmap = mallopt(M_MMAP_MAX, 0) == 1;
  // Keep up to 2 GiB (mallopt's int limit) free on top: a ProSpec pixel update at batch 512
  // frees over 1 GB at once (its U = 5 sequences), more than the 1 GiB this kept before.
  const bool no_trim = mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max()) == 1;
  return one_arena && no_mmap && no_trim;
}

}  // namespace prospec::core
