// The ROS-free agent runtime behind the prospec_agent node: takes observations from one or
// several streams (simulators), each in seq order, possibly with gaps, repeats, restarts and bad
// data, keeps each stream's frame stack and replay episodes through core::Agent, and acts with
// the acting copy (the prospective planner when enabled), one batched pass for the streams'
// observations that arrived together. It composes the parts that do the rest:
//   ObservationSequencer  where an observation stands in its stream (repeat, segment, resync)
//   LearnerSchedule       when the background learner updates and the acting copy syncs
//   EvaluationSchedule    when evaluations and autosaves run, in which mode
//   ProbeVisualiser       the probe head that decodes imagined latents into tracks
//   ImaginationCheck      imagined tracks and latents against what followed
//   (ImaginationProbe holds the two; probe_binding.h connects it to the agent)
//   CheckpointWriter      the saves: autosave, kept weights, services, shutdown
//   RunStatistics         returns, losses, rates: TrainingStats and its CSV
// No ROS and no torch in this header (pimpl).
//
// Threads: on_observation() on one acting thread; save/load/set/get/report from any thread
// (service and timer threads). Checkpoint loads pause the learner, load into fresh objects and
// swap them in between two observations.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "prospec/agent/agent_input.h"
#include "prospec/agent/candidate_trajectories.h"
#include "prospec/agent/decision.h"
#include "prospec/agent/imagination_check.h"
#include "prospec/agent/learner_schedule.h"
#include "prospec/agent/planner_requests.h"
#include "prospec/agent/training_stats.h"
#include "prospec/core/config.h"

namespace prospec::agent {

struct RuntimeOptions {
  LearnerMode mode = LearnerMode::kReproducible;
  // The acting copy takes the learner's weights every this many updates.
  int sync_every_updates = 1;
  // Reproducible mode: the updates due for observation n run after n is answered, while the
  // simulator steps, and observation n + 1 waits for them before it is stored and acted on
  // (acting then uses the weights of one update earlier than with false, where n waits for its
  // updates before it is answered). Either order is fixed, so either is reproducible.
  bool overlap_updates = true;
  // Asynchronous mode: at most this many updates per agent step taken so far (0 = no limit).
  double async_max_update_ratio = 0;
  // Simulators feeding the agent (streams 0 .. streams - 1). The updates due count every
  // stream's transitions: sac.updates_per_step per agent step of any stream. The probe's
  // imagination check (and the node's rviz tracks) follow stream 0.
  int streams = 1;
  std::string run_dir = "runs/agent";          // statistics CSV, checkpoints
  std::string checkpoint_name = "checkpoint";  // save_checkpoint("") writes run_dir/<this>
  // Autosaves (run_dir/autosave) follow the config as prospec_train's checkpoints do:
  // every train.checkpoint_every_env_steps (0: only at the end), with the replay when
  // train.checkpoint_replay; the weights alone every train.keep_checkpoint_every_env_steps in
  // run_dir/checkpoints/<env steps>; evaluations as prospec_train's (EvaluationSchedule).
  bool save_on_shutdown = true;     // the end: autosave once more in shutdown()
  int max_planner_candidates = 32;  // set_planner_params refuses more (or the config's k/t)
  int max_planner_horizon = 32;
  // Train and use the probe head (imagined trajectories in rviz, the imagination check). Its
  // targets are stored with every replay step, so the runtime runs with
  // replay.store_body_positions on whatever the config says (its checkpoints record the config
  // as run, with it on).
  bool probe = true;
  int probe_hidden = 128;
  double probe_lr = 1e-3;
  int probe_batch = 64;
  int probe_every_updates = 1;
  // The body the probe decodes; empty: the simulator's first body (each task lists its main
  // moving body first: walker / cheetah torso, cartpole cart, finger distal, reacher finger,
  // ball_in_cup ball).
  std::string probe_body;
};

struct ServiceResult {
  bool success = false;
  std::string message;       // one line for the user (no backtrace)
  std::string detail;        // failure: the whole error text (libtorch's backtrace), for debug logs
  std::string path;          // save: the directory written
  uint64_t agent_steps = 0;  // load: the step count restored
};

class AgentRuntime {
 public:
  // Throws std::invalid_argument (naming the problem) when the config does not fit the task,
  // core::ConfigError on a bad config, core::CheckpointError when `resume` (a checkpoint
  // directory, or empty) cannot be loaded.
  AgentRuntime(const core::Config& config, const core::TaskDescription& task,
               const RuntimeOptions& options, const std::string& resume = "");
  ~AgentRuntime();
  AgentRuntime(const AgentRuntime&) = delete;
  AgentRuntime& operator=(const AgentRuntime&) = delete;

  // Observations come in seq order from one simulator, which publishes an unanswered one again
  // after a while. The one answered last, again, gets the same answer again (`repeated`) and
  // changes nothing; any other seq is taken: a lower one starts a new segment (the simulator
  // restarted, or an earlier seq was bogus), so no seq ever seen can stall the pair. Bad data
  // is refused but answered (neutral action) so that a lock-step simulator goes on.
  Decision on_observation(const AgentInput& input);
  // Observations of several streams that arrived together, at most one per stream: each is
  // taken as on_observation() takes it, in the given order (reproducible mode: a fixed order,
  // e.g. by stream), and those that need an action are acted on in one batched pass. The
  // decisions come in the same order. An input naming no stream of this runtime, or a stream
  // twice, is refused unanswered.
  std::vector<Decision> on_observations(const std::vector<AgentInput>& inputs);
  // An observation that could not even be converted (e.g. a wrong image encoding): refused
  // like a bad one (answered with a neutral action, the episode segment broken).
  Decision refuse(uint64_t seq, const std::string& problem, int stream = 0);
  // A stream stopped (its simulator is gone): its segment ends, and an evaluation episode it
  // was running is run again by the next stream to start an episode, so that no evaluation
  // waits for it or goes without one of its episodes (a stream that restarts mid-episode does
  // the same). Its next observation rejoins it as a new segment.
  void stream_left(int stream);

  ServiceResult save_checkpoint(const std::string& path, bool include_replay);
  ServiceResult load_checkpoint(const std::string& path);
  PlannerParamsResult set_planner_params(int k, int t);
  PlannerParams planner_params() const;
  // The highest k and t set_planner_params accepts (the options' ceilings, raised to the run's
  // own k and t).
  PlannerParams planner_ceiling() const;

  // Current statistics (sim_time: the stamp of the latest observation taken, with the counters
  // it brought); also appended to run_dir/training_stats.csv when `log_csv`.
  TrainingStatsRecord report(bool log_csv);
  // Episode returns of finished training and evaluation episodes, in order.
  std::vector<double> episode_returns() const;
  std::vector<double> evaluation_returns() const;
  double last_evaluation_return() const;  // RunStatistics::last_evaluation_return()
  size_t training_episodes() const;       // episode_returns().size()
  uint64_t agent_steps() const;
  // Updates done so far. With overlap_updates the ones due after the last answer may still be
  // running; settle() first waits for them.
  uint64_t updates() const;
  // Pauses (true) or resumes learning while acting goes on (BackgroundLearner::hold); the updates
  // owed meanwhile run once resumed. Any thread.
  void pause_learning(bool paused);
  bool learning_paused() const;
  // An evaluation episode is under way (no learning meanwhile). Any thread.
  bool evaluating() const;
  // What the run does that counts no env step: "evaluating, episode i of n", "writing a
  // checkpoint", or "" (the progress line's words for a pause in the env steps). Any thread.
  std::string activity() const;
  // Whether training episodes act with the planner (true) or the policy alone, from the next
  // action on; evaluation episodes keep their protocol's mode. "" or why refused (switching on
  // a run without a planner). Any thread.
  std::string set_planning(bool on);
  bool planning() const;
  // Evaluations every `env_steps` (>= 1) from now on (train.eval_every_env_steps, live): the next
  // at its first multiple after the current env steps. "" or why refused (nothing changed).
  // Waits for the observation under way (the acting mutex). Any thread.
  std::string set_evaluation_every(int64_t env_steps);
  int64_t evaluation_every() const;
  // The run reached train.total_env_steps: its final evaluation (as prospec_train's, so that
  // the curve ends at the run's last step; the one under way or due, if any, is it) starts with
  // the next episode. Idempotent; a checkpoint load clears it. Any thread.
  void finish_run();
  // finish_run() was called and the final evaluation has ended (at once without evaluation
  // episodes, train.eval_episodes = 0). Any thread.
  bool final_evaluation_done() const;
  // Why the learner stopped, once it failed (a non-finite loss, a libtorch error); else nullopt.
  std::optional<std::string> learner_error() const;
  void settle();
  std::string run_dir() const;

  // Stops the learner (and autosaves when configured). Idempotent. The update in flight is
  // abandoned (core/update_abandon.h: weights and optimiser state as after the last whole
  // update), so the stop does not wait for it however long updates take.
  void shutdown();
  // Raised, updates stop at once as in shutdown() (the acting thread's wait for one ends too);
  // for a signal handler (a lock-free atomic store), before shutdown() runs.
  std::atomic<bool>& abandon_flag();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prospec::agent
