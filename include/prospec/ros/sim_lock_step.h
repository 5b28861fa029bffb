// The rules by which the mujoco_sim node accepts actions, without ROS so they can be tested
// alone. Lock-step: exactly one action per observation, the one whose seq names the latest
// observation; anything else is refused (and nothing is stepped).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "prospec/sim/environment.h"

namespace prospec::ros_bridge {

enum class ActionVerdict {
  kAccept,
  kNoObservation,  // nothing published yet
  kStale,          // answers an older observation (or the latest was answered already)
  kFuture,         // names an observation not published yet
  kAfterLast,      // answers the episode's last observation: nothing to step (not an error)
  kDuplicate,      // answers the observation stepped last once more (the agent answers an
                   // observation published again a second time): nothing to do, not an error
};

const char* to_string(ActionVerdict verdict);

class LockStepGate {
 public:
  // Called for every published observation.
  void observation_published(uint64_t seq, bool last);
  ActionVerdict check(uint64_t action_seq) const;
  // Called once the accepted action was stepped: the observation is answered.
  void consume();
  bool waiting_for_action() const { return published_ && !answered_; }
  uint64_t latest_seq() const { return latest_seq_; }

 private:
  bool published_ = false, answered_ = false, latest_last_ = false;
  uint64_t latest_seq_ = 0;
  // seq of the most recent episode-ending observation (the node resets right after it).
  bool have_episode_end_ = false;
  uint64_t episode_end_seq_ = 0;
  // seq of the observation whose action was stepped last.
  bool have_stepped_ = false;
  uint64_t stepped_seq_ = 0;
};

}  // namespace prospec::ros_bridge
