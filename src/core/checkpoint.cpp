#include "prospec/core/checkpoint.h"

#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "prospec/core/generators.h"

namespace prospec::core {
namespace fs = std::filesystem;

void write_checkpoint_atomically(const std::string& dir,
                                 const std::function<void(const std::string&)>& write) {
  if (dir.empty()) throw CheckpointError("checkpoint: empty path");
  const fs::path target = fs::path(dir).lexically_normal();
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec)
    throw CheckpointError("checkpoint: cannot create '" + parent.string() + "': " + ec.message());
  const std::string suffix = "." + std::to_string(::getpid());
  const fs::path tmp = target.string() + ".tmp" + suffix;
  const fs::path old = target.string() + ".old" + suffix;
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec) || ec) {
    throw CheckpointError("checkpoint: cannot create '" + tmp.string() + "': " + ec.message());
  }
  try {
    write(tmp.string());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  // Move the previous checkpoint aside, put the new one in place, then drop the old one.
  const bool had_previous = fs::exists(target);
  if (had_previous) {
    fs::rename(target, old, ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      throw CheckpointError("checkpoint: cannot replace '" + target.string() + "'");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    if (had_previous) fs::rename(old, target, ec);
    fs::remove_all(tmp, ec);
    throw CheckpointError("checkpoint: cannot rename into '" + target.string() + "'");
  }
  if (had_previous) fs::remove_all(old, ec);
}

bool checkpoint_file_exists(const std::string& dir, const std::string& file) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / file, ec);
}

std::string existing_checkpoint_file(const std::string& dir, const std::string& file) {
  const fs::path path = fs::path(dir) / file;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw CheckpointError("checkpoint '" + dir + "': no such checkpoint directory");
  }
  if (!fs::is_regular_file(path, ec)) {
    throw CheckpointError("checkpoint '" + dir + "': " + file + " is missing");
  }
  return path.string();
}

namespace {

using TensorPairs = std::vector<std::pair<torch::Tensor, torch::Tensor>>;  // (destination, read)

void collect_tensors(torch::serialize::InputArchive& archive, const torch::nn::Module& module,
                     const std::string& path, TensorPairs& pairs) {
  auto take = [&](const std::string& name, const torch::Tensor& dst, bool is_buffer) {
    torch::Tensor src;
    if (!archive.try_read(name, src, is_buffer)) {
      throw CheckpointError("checkpoint: missing tensor '" + path + name + "'");
    }
    if (!src.sizes().equals(dst.sizes()) || src.scalar_type() != dst.scalar_type()) {
      std::ostringstream msg;
      msg << "checkpoint: tensor '" << path << name << "' has shape " << src.sizes() << " ("
          << src.scalar_type() << ") but this network has " << dst.sizes() << " ("
          << dst.scalar_type() << ")";
      throw CheckpointError(msg.str());
    }
    pairs.emplace_back(dst, src);
  };
  for (const auto& p : module.named_parameters(false)) take(p.key(), p.value(), false);
  for (const auto& b : module.named_buffers(false)) take(b.key(), b.value(), true);
  for (const auto& child : module.named_children()) {
    torch::serialize::InputArchive sub;
    if (!archive.try_read(child.key(), sub)) {
      throw CheckpointError("checkpoint: missing module '" + path + child.key() + "'");
    }
    collect_tensors(sub, *child.value(), path + child.key() + ".", pairs);
  }
}

torch::serialize::InputArchive sub_archive(torch::serialize::InputArchive& archive,
                                           const std::string& key) {
  torch::serialize::InputArchive sub;
  if (!archive.try_read(key, sub)) throw CheckpointError("checkpoint: missing '" + key + "'");
  return sub;
}

}  // namespace

void write_module(torch::serialize::OutputArchive& archive, const std::string& key,
                  const torch::nn::Module& module) {
  torch::serialize::OutputArchive sub;
  module.save(sub);
  archive.write(key, sub);
}

void read_module(torch::serialize::InputArchive& archive, const std::string& key,
                 torch::nn::Module& module) {
  auto sub = sub_archive(archive, key);
  TensorPairs pairs;
  collect_tensors(sub, module, key + ".", pairs);
  torch::NoGradGuard no_grad;
  for (auto& [dst, src] : pairs) dst.copy_(src);
}

void write_optimizer(torch::serialize::OutputArchive& archive, const std::string& key,
                     const torch::optim::Optimizer& optimizer) {
  torch::serialize::OutputArchive sub;
  optimizer.save(sub);
  archive.write(key, sub);
}

void read_optimizer(torch::serialize::InputArchive& archive, const std::string& key,
                    torch::optim::Optimizer& optimizer) {
  auto sub = sub_archive(archive, key);
  try {
    optimizer.load(sub);
  } catch (const c10::Error& e) {
    throw CheckpointError("checkpoint: '" + key +
                          "' does not fit this optimizer: " + e.what_without_backtrace());
  }
}

void write_generator(torch::serialize::OutputArchive& archive, const std::string& key,
                     const at::Generator& generator) {
  archive.write(key, generator_state(generator));
}

void read_generator(torch::serialize::InputArchive& archive, const std::string& key,
                    at::Generator& generator) {
  torch::Tensor state;
  if (!archive.try_read(key, state)) throw CheckpointError("checkpoint: missing '" + key + "'");
  try {
    set_generator_state(generator, state);
  } catch (const std::runtime_error&) {
    throw CheckpointError("checkpoint: '" + key + "' is not a CPU random generator state");
  }
}

}  // namespace prospec::core
