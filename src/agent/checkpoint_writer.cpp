#include "prospec/agent/checkpoint_writer.h"

#include <functional>
#include <utility>

#include "prospec/agent/imagination_probe.h"
#include "prospec/agent/learner_schedule.h"
#include "prospec/core/agent.h"
#include "prospec/core/error_text.h"

namespace prospec::agent {

CheckpointWriter::CheckpointWriter(core::Agent& agent, const ImaginationProbe* probe,
                                   LearnerSchedule& learner, std::filesystem::path run_dir,
                                   bool autosave_replay)
    : agent_(agent),
      probe_(probe),
      learner_(learner),
      run_dir_(std::move(run_dir)),
      autosave_replay_(autosave_replay) {}

void CheckpointWriter::save(const std::filesystem::path& dir, bool include_replay,
                            bool keep_previous) const {
  std::function<void(const std::string&)> extra;
  if (probe_) extra = [this](const std::string& tmp_dir) { probe_->save(tmp_dir); };
  agent_.save_checkpoint(dir.string(), include_replay, extra, keep_previous);
}

void CheckpointWriter::final_autosave() const {
  save(autosave_dir(run_dir_), autosave_replay_, /*keep_previous=*/true);
}

void CheckpointWriter::autosave(int64_t env_steps) {
  save_on_schedule(autosave_dir(run_dir_), autosave_replay_, /*keep_previous=*/true,
                   "autosave at " + std::to_string(env_steps) +
                       " env steps failed, training goes on with the previous autosave kept");
}

void CheckpointWriter::keep(int64_t env_steps) {
  save_on_schedule(run_dir_ / "checkpoints" / std::to_string(env_steps),
                   /*include_replay=*/false, /*keep_previous=*/false,
                   "keeping the weights at " + std::to_string(env_steps) +
                       " env steps failed, training goes on");
}

std::optional<std::string> CheckpointWriter::take_failure() { return std::exchange(failure_, {}); }

void CheckpointWriter::save_on_schedule(const std::filesystem::path& dir, bool include_replay,
                                        bool keep_previous, const std::string& failure) {
  learner_.pause();
  try {
    save(dir, include_replay, keep_previous);
  } catch (const std::exception& e) {
    failure_ = failure + ": " + core::error_text(e);
  }
  learner_.resume();
}

}  // namespace prospec::agent
