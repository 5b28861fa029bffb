#include "prospec/agent/run_dir_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>

namespace prospec::agent {
namespace fs = std::filesystem;

namespace {

std::string holder_text(int fd) {
  char buffer[512] = {};
  const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text(buffer, n > 0 ? static_cast<size_t>(n) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text.empty() ? "a process that has not yet said who it is" : text;
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return stamp;
}

}  // namespace

fs::path RunDirLock::lock_path(const fs::path& run_dir) {
  auto dir = run_dir.lexically_normal();
  if (!dir.has_filename()) dir = dir.parent_path();  // "runs/a/" -> "runs/a"
  return dir.string() + ".lock";
}

RunDirLock::RunDirLock(const fs::path& run_dir) {
  const auto path = lock_path(run_dir);
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("run dir " + run_dir.string() + ": cannot open its lock " +
                             path.string() + " (" + std::strerror(errno) + ")");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = error == EWOULDBLOCK ? holder_text(fd_) : "";
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw std::runtime_error("run dir " + run_dir.string() + " is in use by a live run (" +
                               holder + "): give this run another run dir, or stop that one");
    }
    throw std::runtime_error("run dir " + run_dir.string() + ": cannot lock " + path.string() +
                             " (" + std::strerror(error) + ")");
  }
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::string text =
      "pid " + std::to_string(getpid()) + " on " + host + ", since " + utc_now() + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, text.data(), text.size(), 0);
  }
}

RunDirLock::~RunDirLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor drops the flock
}

}  // namespace prospec::agent
