#include "prospec/agent/observation_assembler.h"

#include <cmath>
#include <stdexcept>

namespace prospec::agent {

ObservationAssembler::ObservationAssembler(AssemblerOptions options) : options_(options) {
  const auto& o = options_;
  if (o.state_dim < 0 || o.image_bytes < 0 || o.episode_steps < 0)
    throw std::invalid_argument("ObservationAssembler: sizes and episode_steps must be >= 0");
  if (o.state_dim == 0 && o.image_bytes == 0)
    throw std::invalid_argument("ObservationAssembler: needs a camera image or a state vector");
  if (!(o.reward_timeout >= 0) || !(o.max_sample_age >= 0) || !(o.reset_settle >= 0) ||
      !(o.sample_period >= 0))
    throw std::invalid_argument("ObservationAssembler: times must be >= 0");
}

bool ObservationAssembler::taking_samples(double now) const {
  return phase_ == Phase::kRunning && now >= settle_until_;
}

std::string ObservationAssembler::add_sample(AssemblerSample sample, double now) {
  if (phase_ != Phase::kRunning) return "sample dropped: the robot is being reset";
  if (now < settle_until_) return "sample dropped: taken before the reset settled";
  if (static_cast<int>(sample.state.size()) != options_.state_dim) {
    return "state has " + std::to_string(sample.state.size()) + " values, the task " +
           std::to_string(options_.state_dim);
  }
  for (float v : sample.state)
    if (!std::isfinite(v)) return "state holds a non-finite value";
  if (static_cast<int>(sample.image.size()) != options_.image_bytes) {
    return "image has " + std::to_string(sample.image.size()) + " bytes, the frame " +
           std::to_string(options_.image_bytes);
  }
  if (options_.max_sample_age > 0 && sample.age > options_.max_sample_age) {
    return "stale sample: stamped " + std::to_string(sample.age) + " s ago (~max_sample_age " +
           std::to_string(options_.max_sample_age) + " s)";
  }
  if (sample.stamp > 0 && sample.stamp < last_stamp_) {
    return "sample stamp goes back (" + std::to_string(sample.stamp) + " s after " +
           std::to_string(last_stamp_) + " s)";
  }
  if (options_.sample_period > 0) {
    // Due times advance by the period, not from each taken sample, so the rate does not drift;
    // 10 % early still counts (stamps jitter); after a gap the schedule starts again.
    const double t = sample.stamp > 0 ? sample.stamp : now;
    const double period = options_.sample_period;
    if (next_due_ && t < *next_due_ - 0.1 * period) {
      ++skipped_;
      return "";
    }
    next_due_ = next_due_ && t < *next_due_ + period ? *next_due_ + period : t + period;
  }
  if (sample.stamp > 0) last_stamp_ = sample.stamp;
  if (pending_) ++replaced_;
  pending_ = std::move(sample);
  pending_since_ = now;
  return "";
}

std::string ObservationAssembler::add_reward(double reward) {
  if (!std::isfinite(reward)) return "reward is not finite";
  // An episode's first observation carries no reward: what comes before it belongs to no step.
  if (phase_ != Phase::kRunning || next_first_) return "";
  reward_sum_ += reward;
  ++rewards_;
  return "";
}

void ObservationAssembler::end_episode(bool terminal) {
  if (phase_ != Phase::kRunning || next_first_) return;  // no episode under way to end
  end_requested_ = true;
  end_terminal_ = end_terminal_ || terminal;
}

std::optional<AssembledObservation> ObservationAssembler::take(double now) {
  if (!pending_ || phase_ != Phase::kRunning) return std::nullopt;
  const bool first = next_first_;
  bool missing = false;
  if (!first && options_.reward_expected && rewards_ == 0) {
    if (now - pending_since_ < options_.reward_timeout) return std::nullopt;
    missing = true;
  }
  AssembledObservation o;
  o.seq = next_seq_++;
  o.first = first;
  if (first) {
    if (o.seq > 0) ++episode_;
    step_ = 0;
    episode_first_seq_ = o.seq;
    last_of_episode_.reset();
  } else {
    ++step_;
    o.reward = static_cast<float>(reward_sum_);
  }
  o.episode = episode_;
  o.step = step_;
  o.reward_missing = missing;
  const bool time_limit =
      options_.episode_steps > 0 && step_ >= static_cast<uint32_t>(options_.episode_steps);
  o.last = !first && (end_requested_ || time_limit);
  o.terminal = o.last && end_terminal_;
  o.discount = o.terminal ? 0.0f : 1.0f;
  o.stamp = pending_->stamp;
  o.image = std::move(pending_->image);
  o.state = std::move(pending_->state);
  pending_.reset();
  reward_sum_ = 0;
  rewards_ = 0;
  next_first_ = o.last;
  if (o.last) {
    end_requested_ = end_terminal_ = false;
    last_of_episode_ = o.seq;
    if (options_.reset_between_episodes) phase_ = Phase::kResetDue;
  }
  return o;
}

void ObservationAssembler::reset_started() {
  if (phase_ == Phase::kResetDue) phase_ = Phase::kResetting;
}

void ObservationAssembler::reset_done(double now) {
  if (phase_ != Phase::kResetting) return;
  phase_ = Phase::kRunning;
  settle_until_ = now + options_.reset_settle;
  pending_.reset();  // taken before the reset
}

bool ObservationAssembler::accept_action(uint64_t seq) {
  if (seq >= next_seq_ || seq < episode_first_seq_) return false;  // unknown, or a past episode
  if (last_of_episode_ && seq >= *last_of_episode_) return false;  // the episode is over
  if (last_action_seq_ && seq < *last_action_seq_) return false;   // a newer one went out
  last_action_seq_ = seq;
  return true;
}

}  // namespace prospec::agent
