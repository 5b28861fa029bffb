// Where an observation stands in the simulator's stream, by its seq alone (no torch, no data):
// the one answered last arriving again (answer it again, change nothing), the next one of the
// open episode segment, or one that must start a new segment (a restart, a gap, a stray seq
// taken earlier, a new episode without 'last'). Every seq not answered last is taken, so no seq
// ever seen can stall a lock-step simulator: the stream re-synchronises on it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace prospec::agent {

struct Admission {
  bool continues = false;  // the step continues the open segment (a transition may be stored)
  std::string note;        // why a segment was cut, for the log; empty on the normal path
};

class ObservationSequencer {
 public:
  // The answer sent for `seq` when it was the one answered last; nullopt otherwise.
  std::optional<std::vector<double>> repeat_answer(uint64_t seq) const;
  // Takes a good observation: records its seq and says whether it continues the open segment.
  Admission admit(uint64_t seq, bool first);
  // The open segment ends: 'last', a refusal, a dropped transition, a checkpoint load.
  void break_segment() { segment_open_ = false; }
  // A segment starts with the observation just admitted.
  void open_segment() { segment_open_ = true; }
  // The answer sent for `seq`, sent again if `seq` comes again.
  void remember_answer(uint64_t seq, const std::vector<double>& action);

 private:
  bool have_seq_ = false;
  uint64_t last_seq_ = 0;  // the latest observation taken as data (refusals leave it)
  bool segment_open_ = false;
  bool have_answer_ = false;
  uint64_t answered_seq_ = 0;
  std::vector<double> answered_action_;
};

}  // namespace prospec::agent
