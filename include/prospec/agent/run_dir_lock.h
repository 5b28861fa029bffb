// RunDirLock: one live run per run directory. An OS file lock (flock) on <run_dir>.lock, beside
// the directory so that moving an earlier run aside does not move the lock, held for the
// object's life and dropped by the kernel when the process ends in any way (kill -9 included):
// a second run into a live run's directory is refused, a crashed run's is not. The file's text
// names the holder (pid, host, start time) for the refusal; the lock, not the text, decides.
// No torch, no ROS: the agent node, prospec_train and (in Python) the grid runner take it.
#pragma once

#include <filesystem>

namespace prospec::agent {

class RunDirLock {
 public:
  // Takes the lock of `run_dir` (creating its parent directory). Throws std::runtime_error, one
  // line naming the holder, when a live process holds it; nothing is written then.
  explicit RunDirLock(const std::filesystem::path& run_dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

  // <run_dir>.lock (a trailing separator of run_dir ignored).
  static std::filesystem::path lock_path(const std::filesystem::path& run_dir);

 private:
  int fd_ = -1;
};

}  // namespace prospec::agent
