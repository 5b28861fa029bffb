// Checkpoint directories: <dir>/state.pt (every tensor of the training state, the config YAML,
// counters and generator states) and, on request, <dir>/replay.pt. A checkpoint is written into
// a temporary sibling directory that is renamed into place, so a crash mid-save never leaves a
// broken checkpoint under the final name. No torch here.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace prospec::core {

// A checkpoint that is missing, unreadable, corrupt or made for another task/network.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kCheckpointStateFile = "state.pt";
inline constexpr const char* kCheckpointReplayFile = "replay.pt";
inline constexpr int kCheckpointFormatVersion = 1;

// Runs write(tmp_dir) on a fresh temporary directory next to `dir`, then replaces `dir` by it
// (the previous checkpoint is removed only after the new one is in place). Throws
// CheckpointError when the directory cannot be created or renamed; cleans up on failure.
void write_checkpoint_atomically(const std::string& dir,
                                 const std::function<void(const std::string& tmp_dir)>& write);

// "<dir>/<file>"; throws CheckpointError naming the path when it does not exist.
std::string existing_checkpoint_file(const std::string& dir, const std::string& file);
bool checkpoint_file_exists(const std::string& dir, const std::string& file);

}  // namespace prospec::core
