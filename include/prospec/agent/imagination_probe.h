// ImaginationProbe: the probe head and the imagination check as the runtime uses them, one part
// of AgentRuntime. The probe body's targets go with each replay step; the probe trains on the
// learner thread and syncs with the acting copy; the planner's candidates become world tracks;
// and on stream 0 each imagined track is held against what followed (ImaginationCheck), with
// the probe's error on latents it never trained on. No torch here: the runtime hands over the
// latents and the acting copy's dynamics (ImagineFn).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "prospec/agent/agent_input.h"
#include "prospec/agent/candidate_trajectories.h"
#include "prospec/agent/decision.h"
#include "prospec/agent/imagination_check.h"
#include "prospec/agent/probe_visualiser.h"

namespace prospec::agent {

// (core::Learner, core::PlanResult and ProbeHead are declared by probe_visualiser.h.)
class ImaginationProbe {
 public:
  // One step-target slot per stream; `imagine` rolls the acting copy's dynamics.
  ImaginationProbe(const ProbeOptions& options, int streams, ImagineFn imagine);
  ~ImaginationProbe();

  // The replay extras of `input`: the probe body's targets, kept as its stream's current step.
  std::vector<float> step_targets(const AgentInput& input, bool segment_start);
  // Whether the current step's targets are real (in a continuing segment, so a velocity exists).
  void set_step_targets_valid(int stream, bool valid);
  // A segment of `stream` starts or ends: the open imagined tracks (stream 0's) are dropped.
  void break_segment(int stream);

  double train(core::Learner& learner);  // one training step (the learner thread); NaN: no data
  void sync();                           // the acting head takes the training head's weights

  // The plan's candidates as world tracks from the probe body's position in `input`, ranked by
  // `cq`; stream 0 only (other streams' are not drawn: empty).
  std::vector<CandidateTrajectory> tracks(const AgentInput& input, const core::PlanResult& plan,
                                          const std::vector<double>& cq);
  // After the answer to stream 0's `input` (others: nothing): one held-out sample of the probe
  // when `held_out` (the probe cannot have trained on this step) and the step's targets are
  // real, then the imagination check's record of the step, into d.realised. `latent` gives the
  // step's real latent; it is called only when something needs it. `planned`: d.action came
  // from the planner, whose chosen candidate (in d.candidates) starts an imagined track.
  void check(const AgentInput& input, bool planned, bool held_out,
             const std::function<Latent()>& latent, Decision& d);
  ImaginationErrors take_errors();  // the imagination check's averages since the last call

  // Checkpoints (ProbeVisualiser's): the training head into dir; a head read into a fresh one.
  void save(const std::filesystem::path& dir) const;
  std::unique_ptr<ProbeHead> read(const std::filesystem::path& dir) const;
  void adopt(std::unique_ptr<ProbeHead> head);

 private:
  struct Step {
    std::vector<float> targets;  // {vx, y, z} of the stream's current step
    bool valid = false;
  };
  ProbeVisualiser probe_;
  ImaginationCheck imagination_;
  std::vector<Step> steps_;  // per stream (the acting thread's)
};

}  // namespace prospec::agent
