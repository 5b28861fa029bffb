#pragma once
// Decision: what the runtime answers to one observation (the action, or why there is none),
// with its notes by kind, the planner's tracks and the latencies. ROS-free; the node turns it
// into messages and log lines.

#include <cstdint>
#include <string>
#include <vector>

#include "prospec/agent/candidate_trajectories.h"
#include "prospec/agent/imagination_check.h"

namespace prospec::agent {

// What a note on a decision is about. The node logs each kind under its own throttle, so a
// burst of one kind (a simulator sending bad images) does not hide another (a failing learner).
enum class NoteKind {
  kRefused,   // the observation was not taken: bad input, an unknown stream, shutting down
  kDropped,   // taken and answered, its transition not stored (a bad reward)
  kStream,    // the stream's order broke: a restart, a gap, an episode left unfinished
  kAutosave,  // an autosave failed; training goes on
  kLearner,   // the background learner stopped on an error
};

struct DecisionNote {
  NoteKind kind;
  std::string text;  // one line for the user
};

struct Decision {
  bool answer = false;  // publish `action` as the answer to `seq` of `stream`
  int stream = 0;
  uint64_t seq = 0;
  std::vector<double> action;
  std::vector<DecisionNote> notes;  // why the observation was refused or handled specially
  bool repeated = false;  // the observation answered last, again: the same answer, nothing else
  bool evaluation = false;
  bool random = false;                          // an initial uniform random step
  std::vector<CandidateTrajectory> candidates;  // the planner's tracks (stream 0, with probe)
  // Imagined tracks whose t steps have now all been observed, each beside the true track.
  std::vector<RealisedTrack> realised;
  std::vector<double> cq;
  double latency_ms = 0;  // observation in -> action out, inside the runtime (with any wait
                          // for the learner in reproducible mode)
  double act_ms = 0;      // the acting copy alone: encoder + planner (or policy), the whole
                          // batched pass this action came from

  // The notes' texts joined by "; " (empty without notes): for logs and tests.
  std::string note() const;
  bool has_note(NoteKind kind) const;
};

}  // namespace prospec::agent
