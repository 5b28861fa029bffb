#include "prospec/core/checkpoint.h"

#include <fcntl.h>
#include <torch/torch.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "prospec/core/generators.h"

namespace prospec::core {
namespace fs = std::filesystem;

namespace {

std::string system_reason(int error) {
  return std::error_code(error, std::generic_category()).message();
}

// Writes all of `size` bytes; false with errno set on failure.
bool write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

struct FileChecksum {
  uint64_t size = 0;
  uint32_t crc = 0;
};

// Reads `path` through, and (with `sync`) flushes it to the disk: size and CRC-32.
FileChecksum checksum_file(const fs::path& path, bool sync) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw CheckpointError("checkpoint: cannot read '" + path.string() +
                          "': " + system_reason(errno));
  }
  FileChecksum sum;
  uLong crc = crc32(0L, Z_NULL, 0);
  std::vector<unsigned char> buffer(1 << 20);
  int error = 0;
  while (true) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    if (n == 0) break;
    crc = crc32(crc, buffer.data(), static_cast<uInt>(n));
    sum.size += static_cast<uint64_t>(n);
  }
  if (error == 0 && sync && ::fsync(fd) != 0) error = errno;
  ::close(fd);
  if (error != 0) {
    throw CheckpointError("checkpoint: cannot read '" + path.string() +
                          "': " + system_reason(error));
  }
  sum.crc = static_cast<uint32_t>(crc);
  return sum;
}

// Writes `text` to `path`, synced; CheckpointError naming the file on any failure.
void write_text_file(const fs::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw CheckpointError("checkpoint: cannot create '" + path.string() +
                          "': " + system_reason(errno));
  }
  int error = write_all(fd, text.data(), text.size()) ? 0 : errno;
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    throw CheckpointError("checkpoint: cannot write '" + path.string() +
                          "': " + system_reason(error));
  }
}

// One line per file: "<crc32 hex> <size> <path relative to dir>", every file but the list.
void write_checksums(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename() != kCheckpointChecksumFile) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  std::ostringstream list;
  for (const auto& file : files) {
    const auto sum = checksum_file(file, /*sync=*/true);
    char crc[16];
    std::snprintf(crc, sizeof crc, "%08x", static_cast<unsigned>(sum.crc));
    list << crc << ' ' << sum.size << ' ' << file.lexically_relative(dir).string() << '\n';
  }
  write_text_file(dir / kCheckpointChecksumFile, list.str());
}

// A half-written file goes; only a regular file (never, say, a device written through).
void remove_partial_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(fs::symlink_status(path, ec))) fs::remove(path, ec);
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the renames are done either way
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void save_archive(torch::serialize::OutputArchive& archive, const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw CheckpointError("checkpoint: cannot create '" + path + "': " + system_reason(errno));
  }
  int error = 0;
  try {
    archive.save_to([&](const void* data, size_t size) -> size_t {
      if (error == 0 && !write_all(fd, static_cast<const char*>(data), size)) error = errno;
      // Always "all written": a short count makes libtorch throw, and throw again from its
      // writer's destructor. The error is reported below instead.
      return size;
    });
  } catch (...) {
    ::close(fd);
    remove_partial_file(path);
    throw;
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    remove_partial_file(path);
    throw CheckpointError("checkpoint: cannot write '" + path + "': " + system_reason(error));
  }
}

std::string previous_generation(const std::string& dir) {
  return fs::path(dir).lexically_normal().string() + ".previous";
}

void write_checkpoint_atomically(const std::string& dir,
                                 const std::function<void(const std::string&)>& write,
                                 bool keep_previous) {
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
    write_checksums(tmp);
    sync_directory(tmp);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  // Move the previous checkpoint aside, put the new one in place, then drop (or keep) the old.
  // Only a previous checkpoint that verifies becomes the fallback generation: after a resume
  // from the fallback (the newest was corrupt), the corrupt one must not replace it.
  const bool had_previous = fs::exists(target);
  bool keep = keep_previous && had_previous;
  if (keep) {
    try {
      verify_checkpoint_files(target.string());
    } catch (const CheckpointError&) {
      keep = false;
    }
  }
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
  if (had_previous) {
    if (keep) {
      const fs::path previous = previous_generation(target.string());
      fs::remove_all(previous, ec);
      fs::rename(old, previous, ec);
    }
    fs::remove_all(old, ec);
  }
  sync_directory(parent);
}

void verify_checkpoint_files(const std::string& dir) {
  const fs::path list_path = fs::path(dir) / kCheckpointChecksumFile;
  std::error_code ec;
  if (!fs::is_regular_file(list_path, ec)) return;
  std::ifstream list(list_path);
  std::string line;
  int line_number = 0;
  while (std::getline(list, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string crc_text, name;
    uint64_t size = 0;
    fields >> crc_text >> size;
    std::getline(fields >> std::ws, name);
    char* end = nullptr;
    const unsigned long crc = std::strtoul(crc_text.c_str(), &end, 16);
    if (end == crc_text.c_str() || *end != '\0' || name.empty()) {
      throw CheckpointError("checkpoint '" + dir + "': " + kCheckpointChecksumFile + " line " +
                            std::to_string(line_number) + " is damaged");
    }
    const fs::path file = fs::path(dir) / name;
    if (!fs::is_regular_file(file, ec)) {
      throw CheckpointError("checkpoint '" + dir + "': " + name + " is missing");
    }
    const auto sum = checksum_file(file, /*sync=*/false);
    if (sum.size != size) {
      throw CheckpointError("checkpoint '" + dir + "': " + name + " has " +
                            std::to_string(sum.size) + " bytes, " + std::to_string(size) +
                            " were written (truncated or replaced)");
    }
    if (sum.crc != static_cast<uint32_t>(crc)) {
      throw CheckpointError("checkpoint '" + dir + "': " + name +
                            " is corrupt (its CRC-32 differs from the one written with it)");
    }
  }
}

std::string checkpoint_to_resume(const std::string& dir, std::string* note) {
  if (note) note->clear();
  auto usable = [](const std::string& d, std::string& why) {
    std::error_code ec;
    if (!fs::is_regular_file(fs::path(d) / kCheckpointStateFile, ec)) {
      why = "checkpoint '" + d + "': " + kCheckpointStateFile + " is missing";
      return false;
    }
    try {
      verify_checkpoint_files(d);
      return true;
    } catch (const CheckpointError& e) {
      why = e.what();
      return false;
    }
  };
  std::string why, why_previous;
  if (usable(dir, why)) return dir;
  const std::string previous = previous_generation(dir);
  if (usable(previous, why_previous)) {
    if (note) *note = why + "; resuming from the generation before it, '" + previous + "'";
    return previous;
  }
  throw CheckpointError(why);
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
