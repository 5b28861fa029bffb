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

// Runs write(tmp_dir) on a fresh temporary directory next to `dir`, then replaces `dir` by it
// (the previous checkpoint is removed only after the new one is in place). Throws
// CheckpointError when the directory cannot be created or renamed; cleans up on failure.
void write_checkpoint_atomically(const std::string& dir,
                                 const std::function<void(const std::string& tmp_dir)>& write);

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
