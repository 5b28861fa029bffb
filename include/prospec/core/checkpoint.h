// Checkpoint directories: <dir>/state.pt (every tensor of the training state, the config YAML,
// counters and generator states) and, on request, <dir>/replay.pt. A checkpoint is written into
// a temporary sibling directory that is renamed into place, so a crash mid-save never leaves a
// broken checkpoint under the final name. Every module, optimizer and random generator of the
// state is written and read by the functions below. Torch types are only declared here, so code
// that only names checkpoints builds without torch's headers.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace at {
struct Generator;
}  // namespace at
namespace torch::nn {
class Module;
}  // namespace torch::nn
namespace torch::optim {
class Optimizer;
}  // namespace torch::optim
namespace torch::serialize {
class InputArchive;
class OutputArchive;
}  // namespace torch::serialize

namespace prospec::core {

// A checkpoint that is missing, unreadable, corrupt or made for another task/network.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kCheckpointStateFile = "state.pt";
inline constexpr const char* kCheckpointReplayFile = "replay.pt";
inline constexpr int kCheckpointFormatVersion = 1;

// Lists every file of a checkpoint with its size and CRC-32 (zlib), written last; a checkpoint
// without it (written before it existed) is loaded unchecked.
inline constexpr const char* kCheckpointChecksumFile = "checksums.txt";

// Runs write(tmp_dir) on a fresh temporary directory next to `dir`, adds the checksum file,
// syncs the files to disk, then replaces `dir` by it. The previous checkpoint is removed only
// after the new one is in place or, with `keep_previous`, becomes previous_generation(dir) (the
// one before that is removed) when its files verify, so a checkpoint found corrupt later has a
// fallback (a corrupt one is dropped and the older fallback stays). Throws
// CheckpointError naming the file and the system's reason when anything cannot be written (a
// full disk) or renamed; the temporary directory is removed and `dir` is left as it was.
void write_checkpoint_atomically(const std::string& dir,
                                 const std::function<void(const std::string& tmp_dir)>& write,
                                 bool keep_previous = false);

// Writes `archive` to `path` through our own file writer: libtorch's throws again from its
// destructor on a write error (a full disk) and ends the process. CheckpointError naming the
// file and the reason when it cannot be written completely.
void save_archive(torch::serialize::OutputArchive& archive, const std::string& path);

// "<dir>.previous": the generation write_checkpoint_atomically(dir, ..., true) keeps.
std::string previous_generation(const std::string& dir);

// Checks every file that `dir`'s checksum file lists (size and CRC-32); CheckpointError naming
// the first file that is missing or differs. Nothing to check without a checksum file.
void verify_checkpoint_files(const std::string& dir);

// The checkpoint to resume from when `dir` is asked for: `dir` when it is there and its files
// verify, else its previous generation when that verifies (`note` then says in one line why
// `dir` was passed over). CheckpointError when neither can be used (the reason for `dir`).
std::string checkpoint_to_resume(const std::string& dir, std::string* note = nullptr);

// "<dir>/<file>"; throws CheckpointError naming the path when it does not exist.
std::string existing_checkpoint_file(const std::string& dir, const std::string& file);
bool checkpoint_file_exists(const std::string& dir, const std::string& file);

// `module`'s parameters and buffers (and its children's) under `key` of `archive`.
void write_module(torch::serialize::OutputArchive& archive, const std::string& key,
                  const torch::nn::Module& module);
// Reads what write_module wrote into `module`. Module::load would take tensors of any shape, so
// every tensor is read and checked (name, shape, type) before any is copied: CheckpointError
// naming the tensor, and `module` unchanged, when one is missing or differs.
void read_module(torch::serialize::InputArchive& archive, const std::string& key,
                 torch::nn::Module& module);

void write_optimizer(torch::serialize::OutputArchive& archive, const std::string& key,
                     const torch::optim::Optimizer& optimizer);
// CheckpointError naming `key` when it is missing or does not fit `optimizer`.
void read_optimizer(torch::serialize::InputArchive& archive, const std::string& key,
                    torch::optim::Optimizer& optimizer);

void write_generator(torch::serialize::OutputArchive& archive, const std::string& key,
                     const at::Generator& generator);
// CheckpointError naming `key` (generator unchanged) when it is missing or not a CPU state.
void read_generator(torch::serialize::InputArchive& archive, const std::string& key,
                    at::Generator& generator);

}  // namespace prospec::core
