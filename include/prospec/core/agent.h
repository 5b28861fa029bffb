// The whole agent: a Learner (training state + replay), an ActingModel (the consistent copy
// that picks actions), the episode frame stack and the run's counters, with checkpoints of all
// of it. Used by the headless trainer (one thread) and the ROS agent node (acting on the ROS
// callback thread, learning on a background thread).
//
// Thread-safety rules:
//  - act(), begin_episode(), observe(): the acting thread (serialised by an internal mutex).
//  - update(): the learning thread; it may run concurrently with act()/observe().
//  - sync(): either thread; copies learner weights into the acting copy atomically w.r.t. both.
//  - save_checkpoint(): any time (it locks both sides). load_checkpoint(): only while no thread
//    runs update() (the node pauses its learner first); it locks out act()/observe().
// Reproducible mode: call sync() at fixed update counts (the trainer syncs after every update).
// Streams: several simulators may feed one agent; each has its own episode (frame stack, replay
// episode), numbered 0 .. ReplayBuffer::kMaxStreams - 1. The trainer uses stream 0 alone.
#pragma once

#include <torch/torch.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "prospec/core/acting_model.h"
#include "prospec/core/checkpoint.h"
#include "prospec/core/config.h"
#include "prospec/core/replay_buffer.h"
#include "prospec/core/sac_learner.h"

namespace prospec::core {

struct TrainingProgress {
  int64_t agent_steps = 0;  // transitions observed
  int64_t env_steps = 0;    // agent_steps * action repeat
  int64_t episodes = 0;     // episodes finished
};

// One observation from the environment: the rendered frame (pixels), the state, extras.
using AgentObservation = ReplayObservation;

// What one stream wants acted on (Agent::act for several streams at once).
struct ActRequest {
  int stream = 0;
  bool deterministic = false;  // evaluation: the policy mean / planner candidate 0 the mean
  bool with_planner = true;
};

class Agent {
 public:
  Agent(const Config& config, const AgentSpec& spec);

  // Starts an episode: resets the frame stack and records the first observation in the replay.
  void begin_episode(const AgentObservation& obs, int stream = 0);
  // Training action: uniform random for the first config.initial_random_agent_steps() agent
  // steps, then the stochastic policy (or the planner when prospec.planner_enabled, from
  // prospec.planner_start_env_steps on).
  // Evaluation (deterministic): the policy mean, or the planner with candidate 0 the mean when
  // with_planner and the planner is enabled.
  ActResult act(bool deterministic, bool with_planner = true, int stream = 0);
  // Actions for several streams, in request order: the initial random ones drawn in that
  // order, the others in one batched pass per mode (deterministic, with_planner), the modes in
  // the order they first appear. Throws std::invalid_argument for a stream asked twice.
  std::vector<ActResult> act(const std::vector<ActRequest>& requests);
  // Records (a_t, r_{t+1}, discount, o_{t+1}, last) in the replay and advances the counters.
  void observe(const std::vector<double>& action, double reward, double discount,
               const AgentObservation& next, bool last, int stream = 0);

  // Evaluation episodes (never recorded): reset / push the frame stack only.
  void begin_evaluation_episode(const AgentObservation& obs, int stream = 0);
  void observe_evaluation(const AgentObservation& next, int stream = 0);

  // The acting copy's latent [D] of the stream's current observation (for pixels its frame
  // stack), as the next action would see it, and its dynamics model's open-loop prediction from
  // z0 [D] under actions [T, A] ([T+1, D]): what imagination is checked against
  // (agent/imagination_check.h, prospec_train's planner diagnostics, prospec_planner_check).
  torch::Tensor latent_now(int stream = 0);
  torch::Tensor imagine(const torch::Tensor& z0, const torch::Tensor& actions);
  // True once initial_random_agent_steps() agent steps are in the replay.
  bool ready_to_update() const;
  // The learner updates due (sac.updates_per_step per agent step from the first update on; see
  // agent.cpp), the stats of the last (empty when not ready). Throws core::UpdateAbandoned when
  // the abandon flag stops one: that one is owed, and runs with the next call or after a
  // resume.
  std::map<std::string, double> update();
  void sync();

  // Writes the checkpoint directory atomically (checkpoint.h). `write_extra(tmp_dir)`, when
  // given, adds the caller's own files to the directory before it is renamed into place, so
  // they appear together with the state or not at all. `keep_previous`: the checkpoint it
  // replaces stays as previous_generation(dir) (autosaves). CheckpointError naming the file and
  // the reason when it cannot be written (a full disk): nothing of the agent changes.
  void save_checkpoint(const std::string& dir, bool with_replay,
                       const std::function<void(const std::string& tmp_dir)>& write_extra = nullptr,
                       bool keep_previous = false) const;
  // Loads into fresh objects, then swaps them in: on any error (CheckpointError) *this is
  // untouched. Every file the checkpoint's checksum file lists is verified first (a corrupt
  // one is refused, naming it). A checkpoint whose config differs in a key that must match
  // (config_field.h: task, observations, network sizes, the ProSpec networks) is refused naming the
  // key. Without replay.pt the replay starts empty.
  void load_checkpoint(const std::string& dir);

  // While raised, learner updates are abandoned (update_abandon.h): an update in flight stops at
  // its next check with nothing changed, and no other starts. A lock-free atomic, so a signal
  // handler may raise it. Stays with the agent across checkpoint loads.
  std::atomic<bool>& abandon_flag() { return abandon_; }

  TrainingProgress progress() const;
  const Config& config() const { return config_; }
  const AgentSpec& spec() const { return spec_; }
  Learner& learner() { return *learner_; }
  ActingModel& acting() { return *acting_; }

 private:
  // A stream's current observation, as the acting copy takes it.
  struct StreamObservation {
    std::unique_ptr<FrameStack> frames;  // pixels
    torch::Tensor state;                 // state observations: the latest one
  };
  StreamObservation& stream_state(int stream);  // made on first use
  torch::Tensor current_observation(int stream);
  void remember(const AgentObservation& obs, bool first, int stream);

  Config config_;
  AgentSpec spec_;
  std::unique_ptr<Learner> learner_;
  std::unique_ptr<ActingModel> acting_;
  std::vector<StreamObservation> streams_;
  TrainingProgress progress_;
  std::atomic<bool> abandon_{false};
  mutable std::mutex acting_mutex_;
};

// Reads only the config stored in a checkpoint (the trainer resumes from it).
Config read_checkpoint_config(const std::string& dir);

}  // namespace prospec::core
