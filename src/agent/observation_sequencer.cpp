#include "prospec/agent/observation_sequencer.h"

namespace prospec::agent {

std::optional<std::vector<double>> ObservationSequencer::repeat_answer(uint64_t seq) const {
  if (!have_answer_ || seq != answered_seq_) return std::nullopt;
  return answered_action_;
}

Admission ObservationSequencer::admit(uint64_t seq, bool first) {
  Admission a;
  if (have_seq_ && seq <= last_seq_) {
    // Not the one answered last, so not a repeat: the simulator restarted (seq from 0), or a
    // seq taken earlier was bogus. Follow the simulator's stream from here, at once: a lock-step
    // simulator publishes nothing new until this one is answered.
    a.note = (first ? "simulator restarted (seq " : "sequence re-synchronised (seq ") +
             std::to_string(seq) + " after " + std::to_string(last_seq_) + "): new " +
             (first ? "episode" : "segment");
    segment_open_ = false;
  } else if (segment_open_ && !first && seq != last_seq_ + 1) {
    a.note = "observations " + std::to_string(last_seq_ + 1) + ".." + std::to_string(seq - 1) +
             " missing: new segment";
    segment_open_ = false;
  } else if (segment_open_ && first) {
    a.note = "new episode without 'last': the previous one is left unfinished";
    segment_open_ = false;
  }
  have_seq_ = true;
  last_seq_ = seq;
  a.continues = segment_open_;
  return a;
}

void ObservationSequencer::remember_answer(uint64_t seq, const std::vector<double>& action) {
  have_answer_ = true;
  answered_seq_ = seq;
  answered_action_ = action;
}

}  // namespace prospec::agent
