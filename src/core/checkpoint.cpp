#include "prospec/core/checkpoint.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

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

}  // namespace prospec::core
