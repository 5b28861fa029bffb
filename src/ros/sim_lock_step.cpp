#include "prospec/ros/sim_lock_step.h"

#include <cmath>

namespace prospec::ros_bridge {

const char* to_string(ActionVerdict verdict) {
  switch (verdict) {
    case ActionVerdict::kAccept:
      return "accepted";
    case ActionVerdict::kNoObservation:
      return "no observation published yet";
    case ActionVerdict::kStale:
      return "stale seq (older observation, or already answered)";
    case ActionVerdict::kFuture:
      return "future seq (no such observation yet)";
    case ActionVerdict::kAfterLast:
      return "answers the last observation of an episode";
    case ActionVerdict::kDuplicate:
      return "answers the observation stepped last once more";
  }
  return "?";
}

void LockStepGate::observation_published(uint64_t seq, bool last) {
  if (published_ && latest_last_) {
    have_episode_end_ = true;
    episode_end_seq_ = latest_seq_;
  }
  published_ = true;
  answered_ = false;
  latest_seq_ = seq;
  latest_last_ = last;
}

ActionVerdict LockStepGate::check(uint64_t action_seq) const {
  if (!published_) return ActionVerdict::kNoObservation;
  if (action_seq > latest_seq_) return ActionVerdict::kFuture;
  if (have_episode_end_ && action_seq == episode_end_seq_) return ActionVerdict::kAfterLast;
  if (have_stepped_ && action_seq == stepped_seq_) return ActionVerdict::kDuplicate;
  if (action_seq < latest_seq_ || answered_) return ActionVerdict::kStale;
  if (latest_last_) return ActionVerdict::kAfterLast;
  return ActionVerdict::kAccept;
}

void LockStepGate::consume() {
  answered_ = true;
  have_stepped_ = true;
  stepped_seq_ = latest_seq_;
}

}  // namespace prospec::ros_bridge
