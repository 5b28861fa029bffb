// ObservationAssembler: a robot's own topics -> the agent's observations. What the
// observation_assembler node does that is not ROS: the node hands it each synchronised sample
// (the camera image, converted by image_conversion.h, and/or the state vector), each reward and
// each episode end as they arrive; it numbers the observations (seq over the whole run, episode,
// step), marks first / last / terminal, gives each step the reward that arrived for it, and says
// which actions may go to the robot. The node publishes what take() gives and calls the robot's
// reset when reset_due() says so.
//
// Rewards come on their own topic without a stamp, so a reward belongs to the step by arrival:
// an observation (other than an episode's first) goes out once its sample and at least one
// reward since the previous observation are in (the sum, if several), in whichever order they
// came; after reward_timeout seconds without one it goes out with reward 0, and take() says so.
// Episodes end by the time limit (episode_steps actions: last, not terminal) or by end_episode()
// (the robot's own episode-end topic); with reset_between_episodes the robot is reset after each
// last observation, and samples until reset_settle seconds after the reset returned are dropped
// (they may have been taken before it). Clocks: wall seconds for the waits, the samples' own
// ROS time (age) for staleness.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace prospec::agent {

struct AssemblerOptions {
  int state_dim = 0;                    // length of every sample's state vector; 0: none
  int image_bytes = 0;                  // bytes of every sample's (converted) image; 0: none
  int episode_steps = 0;                // time limit in actions per episode; 0: none
  bool reward_expected = true;          // false: no reward topic, every reward is 0
  double reward_timeout = 0.5;          // s (wall) a sample waits for its reward
  double max_sample_age = 0.5;          // s (ROS time) after its stamp a sample is stale; 0: any
  bool reset_between_episodes = false;  // the node resets the robot after a last observation
  double reset_settle = 0.1;            // s (wall) after a reset before samples count again
  // One sample per this many s (by the sample's stamp, else wall time): a robot's 500 Hz joint
  // states become one observation per control step. 0: every sample.
  double sample_period = 0;
};

struct AssemblerSample {
  double stamp = 0;  // s (ROS time): the header stamp of the sample's stamped message; 0: none
  double age = 0;    // s (ROS time) since the stamp, when the node received it
  std::vector<uint8_t> image;  // rgb8 at the agent's frame size (convert_image)
  std::vector<float> state;
};

struct AssembledObservation {
  uint64_t seq = 0;
  uint32_t episode = 0, step = 0;
  bool first = false, last = false, terminal = false;
  float reward = 0, discount = 1;
  double stamp = 0;
  std::vector<uint8_t> image;
  std::vector<float> state;
  bool reward_missing = false;  // went out after reward_timeout without a reward
};

class ObservationAssembler {
 public:
  // Throws std::invalid_argument on an option out of range (negative sizes or times, no input).
  explicit ObservationAssembler(AssemblerOptions options);

  // Whether a sample received at wall time `now` can be taken: false while the robot is reset
  // and until the reset settled (expected, not an error of the robot's).
  bool taking_samples(double now) const;
  // A synchronised sample received at wall time `now`: "" if taken (replacing one still waiting
  // for its reward, counted in replaced()) or skipped because the next is not due yet
  // (sample_period, counted in skipped()), else the one-line reason it was dropped (wrong
  // sizes, non-finite state, stale, stamp going back, not taking_samples()), nothing changed.
  std::string add_sample(AssemblerSample sample, double now);
  // The reward of the step under way: "" or why it was refused (not finite). Rewards before an
  // episode's first observation, or after its last, belong to no step and are dropped.
  std::string add_reward(double reward);
  // The robot says the episode ends: the next observation is its last (terminal: discount 0).
  void end_episode(bool terminal);
  // The observation ready at wall time `now`, if any.
  std::optional<AssembledObservation> take(double now);

  // After a last observation with reset_between_episodes, until reset_started().
  bool reset_due() const { return phase_ == Phase::kResetDue; }
  void reset_started();
  // The reset call returned (whether or not it succeeded: the next sample starts an episode).
  void reset_done(double now);

  // Whether an action answering observation `seq` goes to the robot: it answers an observation
  // of the episode under way that is not its last, and is not older than one already sent.
  bool accept_action(uint64_t seq);

  uint64_t next_seq() const { return next_seq_; }
  uint64_t replaced() const { return replaced_; }  // samples that lost their place to a newer one
  uint64_t skipped() const { return skipped_; }    // samples between two due ones
  const AssemblerOptions& options() const { return options_; }

 private:
  enum class Phase { kRunning, kResetDue, kResetting };

  AssemblerOptions options_;
  Phase phase_ = Phase::kRunning;
  double settle_until_ = 0;  // wall time; samples received before it are dropped
  std::optional<AssemblerSample> pending_;
  double pending_since_ = 0;
  double reward_sum_ = 0;
  int rewards_ = 0;
  bool end_requested_ = false, end_terminal_ = false;
  bool next_first_ = true;  // the next observation starts an episode
  double last_stamp_ = 0;
  uint64_t next_seq_ = 0;
  uint32_t episode_ = 0, step_ = 0;
  uint64_t episode_first_seq_ = 0;
  std::optional<uint64_t> last_of_episode_;  // seq of the episode's last observation, once out
  std::optional<uint64_t> last_action_seq_;
  uint64_t replaced_ = 0, skipped_ = 0;
  std::optional<double> next_due_;  // time (stamp or wall) the next sample is due
};

}  // namespace prospec::agent
