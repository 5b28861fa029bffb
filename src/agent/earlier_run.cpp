#include "prospec/agent/earlier_run.h"

#include <ctime>
#include <stdexcept>
#include <string>
#include <system_error>

#include "prospec/agent/checkpoint_writer.h"
#include "prospec/core/checkpoint.h"

namespace prospec::agent {
namespace fs = std::filesystem;

bool holds_earlier_run(const fs::path& run_dir) {
  std::error_code ec;
  const auto autosave = autosave_dir(run_dir).string();
  return fs::exists(run_dir / "eval.csv", ec) || fs::exists(run_dir / "training_stats.csv", ec) ||
         fs::exists(fs::path(autosave) / core::kCheckpointStateFile, ec) ||
         fs::exists(fs::path(core::previous_generation(autosave)) / core::kCheckpointStateFile, ec);
}

fs::path set_aside_earlier_run(const fs::path& run_dir, std::chrono::system_clock::time_point now) {
  if (!holds_earlier_run(run_dir)) return {};
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  // "run/" names the run dir with an empty last part: its new name goes beside it, not in it.
  auto from = run_dir.lexically_normal();
  if (from.filename().empty()) from = from.parent_path();
  const auto base = from.string() + ".earlier-" + stamp;
  fs::path to = base;
  std::error_code ec;
  for (int n = 2; fs::exists(to, ec); ++n) to = base + "-" + std::to_string(n);
  fs::rename(from, to, ec);
  if (ec)
    throw std::runtime_error("run dir " + from.string() +
                             " holds an earlier run and could not be moved to " + to.string() +
                             " (" + ec.message() +
                             "): resume:=latest goes on with it, or give another run_dir");
  return to;
}

}  // namespace prospec::agent
