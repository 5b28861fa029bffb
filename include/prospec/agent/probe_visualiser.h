// The probe head's life in the runtime (probe_head.h): the training head (learner thread) and
// the acting head (acting thread) it is copied into at syncs, the probe body's targets stored
// with each replay step, the decoding of the planner's candidates into drawable tracks, and its
// file in a checkpoint. No torch in this header.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "prospec/agent/agent_input.h"
#include "prospec/agent/candidate_trajectories.h"

namespace prospec::core {
class Learner;
struct PlanResult;
}  // namespace prospec::core

namespace prospec::agent {

class ProbeHead;

struct ProbeOptions {
  int64_t latent_dim = 0;
  int hidden = 128;
  double lr = 1e-3;
  int batch = 64;
  uint64_t seed = 0;
  int body_index = 0;           // which of the simulator's bodies it decodes
  double control_timestep = 0;  // sim seconds per agent step (the velocity target's)
};

class ProbeVisualiser {
 public:
  static constexpr const char* kFile = "probe.pt";

  explicit ProbeVisualiser(const ProbeOptions& options);
  ~ProbeVisualiser();

  // The probe body's world position in an observation.
  Point3 body_position(const AgentInput& input) const;
  // The targets stored with the replay step of `input` ({vx, y, z}; vx 0 at a segment's start,
  // where no previous position exists). Call once per step of each stream, in order (the
  // acting thread).
  std::vector<float> targets(const AgentInput& input, bool segment_start);
  // One training step of the training head (the learner thread); NaN before data exists.
  double train(core::Learner& learner);
  // The acting head takes the training head's weights.
  void sync();
  // The candidates of a plan as world tracks from the probe body's position now, ranked by
  // `cq` (the plan's, as doubles).
  std::vector<CandidateTrajectory> tracks(const core::PlanResult& plan,
                                          const std::vector<double>& cq, const Point3& now);
  // The acting head's decoding {vx, y, z} of one real latent.
  Point3 decode(const std::vector<float>& latent);

  // Writes the training head to dir/kFile (inside a checkpoint's atomic write: no rename here).
  void save(const std::filesystem::path& dir) const;
  // Reads dir/kFile into a fresh head without touching this one (nullptr: no such file);
  // throws core::CheckpointError naming the file when it cannot be read.
  std::unique_ptr<ProbeHead> read(const std::filesystem::path& dir) const;
  // Takes a head read() returned as the training and acting head.
  void adopt(std::unique_ptr<ProbeHead> head);

 private:
  std::unique_ptr<ProbeHead> make_head() const;

  ProbeOptions options_;
  std::unique_ptr<ProbeHead> training_;  // the learner thread (and save/load, learner paused)
  std::mutex acting_mutex_;              // acting_: decoded by the acting thread, set at syncs
  std::unique_ptr<ProbeHead> acting_;
  // Per stream, the probe body's x at the previous step (the velocity target).
  std::vector<double> previous_x_;
};

}  // namespace prospec::agent
