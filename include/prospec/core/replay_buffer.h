// Experience replay that stores each agent-step frame once (uint8, CHW), never obs and next_obs
// twice and never stacked: frame stacks and the sequences of the auxiliary losses are assembled
// at sample time and never cross an episode boundary (at an episode start the first frame is
// repeated, as DMC frame stacking does). Several streams (simulators) may add episodes at once,
// interleaved: each stored step links to the previous and next step of its own episode, so a
// stack or sequence follows its stream, not the storage order. With one stream the links are
// the neighbouring slots and everything is as for a single episode at a time.
// Thread-safe: add*() and sample() may run on different threads (one internal mutex).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <mutex>
#include <vector>

namespace prospec::core {

struct ReplayLayout {
  bool pixels = true;
  int64_t frame_height = 100, frame_width = 100;  // rendered frames (before cropping)
  int64_t state_dim = 0;                          // only for !pixels
  int64_t action_dim = 1;
  int64_t extras_dim = 0;  // optional per-step float vector (e.g. body positions), 0 = none
  int64_t frame_stack = 3;
  int64_t capacity = 100000;
};

// One observation as the environment gives it.
struct ReplayObservation {
  std::vector<uint8_t> image;  // H*W*3 rgb8, row-major (pixels)
  std::vector<float> state;    // (state)
  std::vector<float> extras;   // extras_dim values, or empty when extras_dim == 0
};

// Raw (un-augmented) batch on the CPU. Pixels are uint8 [B, 3*stack, H, W]; state float [B, S].
struct ReplayBatch {
  torch::Tensor obs, next_obs;
  torch::Tensor action;    // [B, A]
  torch::Tensor reward;    // [B, 1]
  torch::Tensor discount;  // [B, 1]: the environment's (1, or 0 after a terminal state)
  torch::Tensor extras;    // [B, E] of obs, undefined when extras_dim == 0; NaN rows: not
                           // recorded (steps loaded from a replay stored without extras)
  // Filled when sequence_length U > 0: o_1..o_U, a_0..a_{U-1}, r_1..r_U, valid (float).
  torch::Tensor future_obs, future_actions, future_rewards, future_valid;
  torch::Tensor indices;  // [B] int64 global step index of o_0 (for tests and debugging)
};

class ReplayBuffer {
 public:
  // Streams are numbered 0 .. kMaxStreams - 1.
  static constexpr int kMaxStreams = 64;

  explicit ReplayBuffer(const ReplayLayout& layout);

  // Starts an episode of `stream` with its first observation (an open episode of that stream
  // is simply left unfinished).
  void add_first(const ReplayObservation& obs, int stream = 0);
  // Records action a_t, reward r_{t+1}, discount (0 on a terminal state) and o_{t+1} in the
  // open episode of `stream`. `last` closes the episode (a time-limit end keeps discount 1 and
  // is bootstrapped). If the episode's previous step has meanwhile been overwritten (other
  // streams filled the whole capacity), o_{t+1} starts a new episode instead: the transition
  // has nothing left to start from. Throws std::logic_error without an open episode,
  // std::invalid_argument on wrong sizes or stream; nothing is changed then.
  void add(const std::vector<float>& action, double reward, double discount,
           const ReplayObservation& next, bool last, int stream = 0);

  // Uniform over stored transitions whose frame stack is still in the buffer. Throws
  // std::logic_error when none is stored yet.
  ReplayBatch sample(int64_t batch_size, int64_t sequence_length, at::Generator& gen) const;

  int64_t num_transitions() const;  // transitions that sample() can draw from
  int64_t num_steps() const;        // observations stored (<= capacity)
  int64_t total_steps_added() const;
  const ReplayLayout& layout() const { return layout_; }
  // Storage bytes per stored step (frame + state + action + reward + discount + bookkeeping).
  int64_t bytes_per_step() const;

  void save(torch::serialize::OutputArchive& archive) const;
  // Throws std::runtime_error on a layout mismatch; *this is untouched then.
  void load(torch::serialize::InputArchive& archive);

 private:
  int64_t slot(int64_t global) const { return global % layout_.capacity; }
  int64_t oldest() const;
  bool sampleable(int64_t global) const;
  void write_observation(int64_t global, const ReplayObservation& obs, int64_t step_in_episode,
                         int64_t previous);
  void check_observation(const ReplayObservation& obs) const;
  static void check_stream(int stream);
  // Global indices of the frame stack of `global`, oldest first, never before its episode start.
  void stack_indices(int64_t global, int64_t* out) const;
  // The global index of the step after / before `global` in its episode (-1: none).
  int64_t next_of(int64_t global) const { return next_[slot(global)]; }
  int64_t previous_of(int64_t global) const { return previous_[slot(global)]; }
  torch::Tensor gather_observations(const std::vector<int64_t>& globals) const;

  ReplayLayout layout_;
  torch::Tensor frames_;     // uint8 [capacity, 3, H, W] (pixels)
  torch::Tensor states_;     // float [capacity, S] (state)
  torch::Tensor actions_;    // float [capacity, A]: action taken at that step
  torch::Tensor rewards_;    // float [capacity]: reward received after it
  torch::Tensor discounts_;  // float [capacity]
  torch::Tensor extras_;     // float [capacity, E]
  std::vector<int64_t> step_in_episode_;
  std::vector<int64_t> previous_, next_;  // global indices within the episode, -1: none
  int64_t total_ = 0;                     // steps ever written; the newest is total_ - 1
  std::vector<int64_t> open_tail_;        // per stream: its open episode's newest step, or -1
  mutable std::mutex mutex_;
};

}  // namespace prospec::core
