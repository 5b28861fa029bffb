// CheckpointWriter: how the runtime saves, one part of AgentRuntime. Every save is the core
// checkpoint with the probe head's file inside the same atomic write. The run's own saves follow
// the config as prospec_train's checkpoints do: the autosave (run_dir/autosave, the replay when
// train.checkpoint_replay, the previous one kept as autosave.previous) and the weights kept at
// multiples of train.keep_checkpoint_every_env_steps (run_dir/checkpoints/<env steps>). A save
// the acting thread makes on its own schedule pauses the learner around it and does not throw:
// a full disk must not stop training, so its failure waits, as text, for the next answer.
// No torch in this header.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace prospec::core {
class Agent;
}

namespace prospec::agent {

class ImaginationProbe;
class LearnerSchedule;

// Where a run dir's autosave goes (resume:=latest reads it, a fresh start checks it).
inline std::filesystem::path autosave_dir(const std::filesystem::path& run_dir) {
  return run_dir / "autosave";
}

class CheckpointWriter {
 public:
  // `probe` may be null (no probe); all three outlive the writer.
  CheckpointWriter(core::Agent& agent, const ImaginationProbe* probe, LearnerSchedule& learner,
                   std::filesystem::path run_dir, bool autosave_replay);

  // A checkpoint in `dir`; throws what core::Agent::save_checkpoint throws. The caller pauses
  // the learner (or has stopped it).
  void save(const std::filesystem::path& dir, bool include_replay,
            bool keep_previous = false) const;
  // The autosave, the learner stopped (shutdown); throws.
  void final_autosave() const;
  // The autosave on the training schedule at `env_steps`, the learner paused around it.
  void autosave(int64_t env_steps);
  // The weights at `env_steps` (no replay), for checks of a run's middle; as autosave().
  void keep(int64_t env_steps);
  // Why the last scheduled save failed, once (cleared by the call); none when it did not.
  std::optional<std::string> take_failure();

 private:
  void save_on_schedule(const std::filesystem::path& dir, bool include_replay, bool keep_previous,
                        const std::string& failure);
  core::Agent& agent_;
  const ImaginationProbe* probe_;
  LearnerSchedule& learner_;
  std::filesystem::path run_dir_;
  bool autosave_replay_;
  std::optional<std::string> failure_;
};

}  // namespace prospec::agent
