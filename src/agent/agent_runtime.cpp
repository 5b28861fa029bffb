#include "prospec/agent/agent_runtime.h"

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>

#include "prospec/agent/checkpoint_writer.h"
#include "prospec/agent/episode_book.h"
#include "prospec/agent/imagination_probe.h"
#include "prospec/agent/observation_sequencer.h"
#include "prospec/agent/probe_binding.h"
#include "prospec/agent/probe_head.h"
#include "prospec/agent/run_statistics.h"
#include "prospec/core/agent.h"
#include "prospec/core/checkpoint.h"
#include "prospec/core/error_text.h"
#include "prospec/core/prospec_config.h"

namespace prospec::agent {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// libtorch's intra-op thread count is an OpenMP setting of the calling thread here (ATen's
// OpenMP backend): every thread that runs torch code sets its own once.
void use_torch_threads(int threads) {
  thread_local int configured = 0;
  if (configured != threads) {
    at::set_num_threads(threads);
    configured = threads;
  }
}

void check_fit(const core::Config& config, const core::TaskDescription& task) {
  if (config.env.task != task.task) {
    throw std::invalid_argument("config env.task is '" + config.env.task +
                                "' but the simulator runs '" + task.task + "'");
  }
  if (config.pixels()) {
    if (task.image_width != config.env.render_size || task.image_height != config.env.render_size) {
      throw std::invalid_argument("the simulator renders " + std::to_string(task.image_width) +
                                  "x" + std::to_string(task.image_height) +
                                  " but config env.render_size is " +
                                  std::to_string(config.env.render_size));
    }
  }
  if (config.env.action_repeat != task.action_repeat) {
    throw std::invalid_argument("config env.action_repeat is " +
                                std::to_string(config.env.action_repeat) +
                                " but the simulator repeats " + std::to_string(task.action_repeat));
  }
}

void check_options(const RuntimeOptions& options) {
  if (options.streams < 1 || options.streams > core::ReplayBuffer::kMaxStreams) {
    throw std::invalid_argument("streams must be in [1, " +
                                std::to_string(core::ReplayBuffer::kMaxStreams) + "], got " +
                                std::to_string(options.streams));
  }
  if (options.max_planner_candidates < 1 || options.max_planner_horizon < 1 ||
      options.max_planner_candidates > core::kMaxPlannerCandidates ||
      options.max_planner_horizon > core::kMaxPlannerHorizon) {
    throw std::invalid_argument("max_planner_candidates/horizon must be in [1, " +
                                std::to_string(core::kMaxPlannerCandidates) + "] / [1, " +
                                std::to_string(core::kMaxPlannerHorizon) + "]");
  }
}

std::vector<double> to_doubles(const torch::Tensor& t) {
  auto flat = t.to(torch::kCPU, torch::kFloat64).contiguous().reshape({-1});
  return std::vector<double>(flat.data_ptr<double>(), flat.data_ptr<double>() + flat.numel());
}

}  // namespace

struct AgentRuntime::Impl {
  core::Config config;
  core::TaskDescription task;
  RuntimeOptions options;
  std::unique_ptr<core::Agent> agent;
  std::unique_ptr<ImaginationProbe> probe;        // null without the probe
  std::unique_ptr<RunStatistics> stats;           // made once the config is known to fit
  std::unique_ptr<core::EvaluationLog> eval_log;  // run_dir/eval.csv (acting thread)

  // One simulator's place in its stream (the acting thread's); its episode is in `episodes`.
  struct Stream {
    ObservationSequencer sequence;
    std::vector<double> prev_action;
  };

  // The acting thread's state, under acting_mutex.
  std::mutex acting_mutex;
  std::vector<Stream> streams;
  std::optional<EpisodeBook> episodes;  // made once the agent's progress is known
  bool shut_down = false;
  int64_t evaluations_completed = 0;               // eval.csv rows this runtime wrote
  std::optional<int64_t> final_after_evaluations;  // finish_run(): done past this many

  // k, t and the planner switch as the services last asked (thread-safe).
  std::optional<PlannerRequests> planner_requests;
  // The last action was for an evaluation episode (the learner is paused for it); read by the
  // node's diagnostics from another thread.
  std::atomic<bool> evaluation_under_way{false};
  // What the acting thread is doing that counts no env step, for the progress line (any thread
  // reads): an evaluation's episode i of n ({0, 0}: none), a checkpoint being written.
  std::atomic<int> evaluation_episode{0}, evaluation_episodes{0};
  std::atomic<bool> saving{false};
  struct Saving {  // `saving` while in scope
    explicit Saving(std::atomic<bool>& flag) : flag_(flag) { flag_ = true; }
    ~Saving() { flag_ = false; }
    std::atomic<bool>& flag_;
  };
  void note_evaluation_progress() {
    const auto [started, all] = episodes->evaluation_progress();
    evaluation_episode = started;
    evaluation_episodes = all;
  }

  // Its thread runs one_update(), which uses the members above: stopped first of all in ~Impl,
  // so the order of the members does not matter.
  std::unique_ptr<LearnerSchedule> learner;
  std::unique_ptr<CheckpointWriter> saves;  // pauses `learner` around scheduled saves

  Impl(const core::Config& c, const core::TaskDescription& t, const RuntimeOptions& o)
      : config(c), task(t), options(o) {}
  ~Impl() {
    if (learner) learner->stop();
  }

  int64_t agent_steps() const { return agent->progress().agent_steps; }

  int64_t one_update() {  // the learner thread
    auto losses = agent->learner().update(agent->progress().env_steps);
    const int64_t count = agent->learner().update_count();
    double probe_loss = std::numeric_limits<double>::quiet_NaN();
    if (probe && count % std::max(1, options.probe_every_updates) == 0)
      probe_loss = probe->train(agent->learner());
    stats->learner_update(losses, probe_loss);
    return count;
  }

  void sync_acting_copy() {
    agent->sync();
    if (probe) probe->sync();
  }

  void make_learner() {
    LearnerScheduleOptions o;
    o.mode = options.mode;
    o.first_update_agent_steps = config.first_update_agent_steps();
    o.updates_per_step = config.sac.updates_per_step;
    o.sync_every_updates = options.sync_every_updates;
    o.overlap_updates = options.overlap_updates;
    o.async_max_update_ratio = options.async_max_update_ratio;
    o.torch_threads = config.system.learner_threads_for(options.mode == LearnerMode::kAsynchronous);
    learner = std::make_unique<LearnerSchedule>(
        o, [this] { return one_update(); }, [this] { sync_acting_copy(); },
        agent->learner().update_count());
  }

  void make_probe() {
    if (options.probe)
      probe =
          make_imagination_probe(options, config, task, static_cast<int>(streams.size()), *agent);
  }

  // The schedules from the run's env steps now and its evaluations kept (EvaluationSchedule's
  // rule, as in prospec_train); the autosaves' and kept weights' first multiples after now.
  void reschedule(int64_t env_steps_now) {
    const EvaluationsSoFar so_far{env_steps_now, eval_log->last_env_steps()};
    if (episodes) {
      episodes->restart(so_far);
      note_evaluation_progress();
      return;
    }
    EpisodeBookSettings s;
    s.evaluation = evaluation_settings(config);
    s.autosave_every_env_steps = config.train.checkpoint_every_env_steps;
    s.keep_every_env_steps = config.train.keep_checkpoint_every_env_steps;
    episodes.emplace(static_cast<int>(streams.size()), s, so_far);
  }

  // A resumed or loaded run goes on from its checkpoint: eval.csv's later rows are no longer its
  // past, and the progress line's last evaluation is the last row kept.
  void rewind_evaluations(int64_t env_steps) {
    eval_log->rewind(env_steps);
    stats->set_last_evaluation(eval_log->last_row());
  }

  double stamp = 0;  // of the latest observation taken

  void publish_counters() {
    auto progress = agent->progress();
    stats->set_steps(progress.agent_steps, progress.env_steps, stamp);
  }

  core::AgentObservation replay_observation(const AgentInput& in, bool segment_start) {
    core::AgentObservation obs;
    if (config.pixels()) obs.image = in.image;
    obs.state = in.state;
    if (probe) obs.extras = probe->step_targets(in, segment_start);
    return obs;
  }

  void finish_episode(int stream) {
    const auto done = episodes->finish(stream);
    note_evaluation_progress();
    if (done.mode.evaluation) {
      auto row = stats->evaluation_episode(done.mode.with_planner, done.episode_return,
                                           done.evaluation_complete);
      if (row) {
        row->env_steps = agent->progress().env_steps;
        eval_log->append(*row);
        ++evaluations_completed;
      }
    } else {
      stats->training_episode(done.episode_return);
    }
  }

  void break_segment(int stream) {
    streams[stream].sequence.break_segment();
    if (probe) probe->break_segment(stream);
  }

  void break_all_segments() {
    for (size_t i = 0; i < streams.size(); ++i) break_segment(static_cast<int>(i));
  }

  void begin_segment(const AgentInput& in) {
    auto& s = streams[in.stream];
    if (in.first) episodes->begin(in.stream);
    note_evaluation_progress();
    if (probe) probe->break_segment(in.stream);
    auto obs = replay_observation(in, true);
    episodes->mode(in.stream).evaluation ? agent->begin_evaluation_episode(obs, in.stream)
                                         : agent->begin_episode(obs, in.stream);
    s.sequence.open_segment();
  }

  void continue_segment(const AgentInput& in) {
    auto& s = streams[in.stream];
    auto obs = replay_observation(in, false);
    episodes->add_reward(in.stream, in.reward);
    if (episodes->mode(in.stream).evaluation) {
      agent->observe_evaluation(obs, in.stream);
      return;
    }
    const double discount = in.terminal ? 0.0 : in.discount;
    agent->observe(s.prev_action, in.reward, discount, obs, in.last, in.stream);
    const auto due = episodes->training_step(agent->progress().env_steps);
    if (due.autosave || due.keep) {
      const Saving saving_now(saving);
      if (due.autosave) saves->autosave(agent->progress().env_steps);
      if (due.keep) saves->keep(*due.keep);
    }
  }

  void apply_planner_params() {
    auto* planner = agent->acting().planner();
    if (!planner) return;
    const auto wanted = planner_requests->params();
    if (planner->candidates() != wanted.k || planner->horizon() != wanted.t) {
      planner->set_params(wanted.k, wanted.t);
    }
  }

  // Whether the probe has not trained on the current observation when it is decoded: always in
  // evaluation (never stored); in training only when the learner waits for the answer
  // (overlapped reproducible mode), else an update may already have sampled the step.
  bool probe_held_out(int stream) const {
    return episodes->mode(stream).evaluation ||
           (options.mode == LearnerMode::kReproducible && options.overlap_updates);
  }

  // The probe's held-out error and the imagination check, from this step's real latent: the
  // one the action was chosen from, or (initial random actions) the acting encoder's now.
  void check_imagination(const AgentInput& in, const core::ActResult* result, Decision& d) {
    if (!probe) return;
    probe->check(
        in, result && result->plan, probe_held_out(in.stream),
        [&] { return step_latent(*agent, result); }, d);
  }

  // Acts on the inputs marked in `acting` (taken and stored already), one batched pass for all
  // that need an action; fills their decisions.
  void act(const std::vector<AgentInput>& inputs, const std::vector<bool>& acting,
           std::vector<Decision>& out, Clock::time_point start) {
    std::vector<core::ActRequest> requests;
    bool evaluating = false;
    for (size_t i = 0; i < inputs.size(); ++i) {
      if (!acting[i] || inputs[i].last) continue;  // an episode's end: no action is executed
      const auto& episode = episodes->mode(inputs[i].stream);
      // Evaluation episodes act in their protocol's mode; training ones plan unless the user
      // switched the planner off (set_planning).
      requests.push_back(
          {inputs[i].stream, episode.evaluation,
           episode.evaluation ? episode.with_planner : planner_requests->planning()});
      evaluating = evaluating || episode.evaluation;
    }
    std::vector<core::ActResult> results;
    double act_ms = 0;
    if (!requests.empty()) {
      // Evaluation: no learning. One pause for the evaluation, taken at its first step and
      // given back at the first training step after it (pauses nest: a save in between takes
      // and gives back its own).
      if (evaluating != evaluation_under_way.exchange(evaluating)) {
        if (evaluating) {
          learner->pause();
        } else {
          learner->resume();
        }
      }
      if (!evaluating) learner->before_acting(agent_steps());
      apply_planner_params();
      const auto act_start = Clock::now();
      results = agent->act(requests);
      act_ms = ms_since(act_start);
    }
    const bool exploring = agent_steps() < config.initial_random_agent_steps();
    size_t next_result = 0;
    for (size_t i = 0; i < inputs.size(); ++i) {
      if (!acting[i]) continue;
      const auto& in = inputs[i];
      auto& s = streams[in.stream];
      Decision& d = out[i];
      d.answer = true;
      const bool evaluation = episodes->mode(in.stream).evaluation;
      d.evaluation = evaluation;
      const core::ActResult* result = nullptr;
      if (in.last) {
        d.action = core::neutral_action(task);
      } else {
        result = &results[next_result++];
        d.random = !evaluation && exploring;
        d.act_ms = act_ms;
        d.action = result->action;
        if (result->plan) {
          d.cq = to_doubles(result->plan->cq);
          if (probe) d.candidates = probe->tracks(in, *result->plan, d.cq);
        }
      }
      check_imagination(in, result, d);
      s.prev_action = d.action;
      d.latency_ms = ms_since(start);
      if (!in.last && !d.random) stats->acted(d.cq, d.act_ms);
    }
  }

  Decision repeat(int stream, uint64_t seq, std::vector<double> action) const {
    Decision d;
    d.answer = true;
    d.repeated = true;
    d.stream = stream;
    d.seq = seq;
    d.action = std::move(action);
    return d;
  }

  Decision refusal(int stream, uint64_t seq, const std::string& problem) {
    auto& sequence = streams[stream].sequence;
    // The simulator publishes an unanswered observation again after a while: one answered
    // already gets the same answer again and nothing else happens.
    if (auto again = sequence.repeat_answer(seq)) return repeat(stream, seq, std::move(*again));
    // Not stored, and the step chain is broken: the next good observation starts a new
    // segment. It is still answered (neutral action) so a lock-step simulator never waits for
    // an answer that will not come. The stream position stays: a bad observation's seq is no
    // evidence of where the stream is.
    Decision refused;
    refused.stream = stream;
    refused.seq = seq;
    break_segment(stream);
    refused.notes = {{NoteKind::kRefused, "refused observation " + std::to_string(seq) +
                                              stream_label(stream) + ": " + problem}};
    refused.answer = true;
    refused.action = core::neutral_action(task);
    sequence.remember_answer(seq, refused.action);
    return refused;
  }

  // " of stream n" where there are several, so a note names the simulator.
  std::string stream_label(int stream) const {
    return streams.size() > 1 ? " of stream " + std::to_string(stream) : "";
  }

  std::vector<Decision> observe(const std::vector<AgentInput>& inputs) {
    const auto start = Clock::now();
    std::vector<Decision> out(inputs.size());
    if (auto problem = streams_problem(inputs, static_cast<int>(streams.size()))) {
      for (size_t i = 0; i < inputs.size(); ++i) {
        out[i].stream = inputs[i].stream;
        out[i].seq = inputs[i].seq;
        out[i].notes = {{NoteKind::kRefused, "refused: " + *problem}};
      }
      return out;
    }
    std::vector<bool> acting(inputs.size(), false);
    bool storing = false, training = false;
    for (size_t i = 0; i < inputs.size(); ++i) {
      const auto& in = inputs[i];
      auto& s = streams[in.stream];
      if (auto again = s.sequence.repeat_answer(in.seq)) {
        out[i] = repeat(in.stream, in.seq, std::move(*again));
        continue;
      }
      if (auto problem = check_input(in, task, config.pixels())) {
        out[i] = refusal(in.stream, in.seq, *problem);
        continue;
      }
      auto admission = s.sequence.admit(in.seq, in.first);
      stamp = in.stamp;
      std::vector<DecisionNote> notes;
      if (!admission.note.empty()) {
        notes.push_back({NoteKind::kStream, admission.note + stream_label(in.stream)});
      }
      // The updates started after the previous answer finish before this step is stored.
      if (!storing) learner->before_storing(agent_steps());
      storing = true;
      if (auto bad_reward = reward_problem(in)) {
        notes = {{NoteKind::kDropped, "observation " + std::to_string(in.seq) +
                                          stream_label(in.stream) + ": " + *bad_reward +
                                          ": transition dropped, new segment"}};
        admission.continues = false;
      }
      if (admission.continues) {
        continue_segment(in);
      } else {
        begin_segment(in);
      }
      if (auto failure = saves->take_failure())
        notes.push_back({NoteKind::kAutosave, std::move(*failure)});
      if (probe) probe->set_step_targets_valid(in.stream, admission.continues);
      if (in.last) finish_episode(in.stream);
      out[i].stream = in.stream;
      out[i].seq = in.seq;
      out[i].notes = std::move(notes);
      acting[i] = true;
      training = training || !episodes->mode(in.stream).evaluation;
    }
    if (!storing) return out;
    publish_counters();
    act(inputs, acting, out, start);
    for (size_t i = 0; i < inputs.size(); ++i) {
      if (acting[i] && inputs[i].last) break_segment(inputs[i].stream);
    }
    if (training) learner->after_answer(agent_steps());
    const auto failure = learner->error();
    for (size_t i = 0; i < inputs.size(); ++i) {
      if (!acting[i]) continue;
      if (failure) out[i].notes.push_back({NoteKind::kLearner, *failure});
      streams[inputs[i].stream].sequence.remember_answer(out[i].seq, out[i].action);
    }
    return out;
  }

  void leave(int stream) {
    if (stream < 0 || stream >= static_cast<int>(streams.size())) return;
    break_segment(stream);
    episodes->leave(stream);
  }
};

AgentRuntime::AgentRuntime(const core::Config& config, const core::TaskDescription& task,
                           const RuntimeOptions& options, const std::string& resume)
    : impl_(std::make_unique<Impl>(config, task, options)) {
  auto& m = *impl_;
  use_torch_threads(config.system.acting_threads);
  check_fit(config, task);
  check_options(options);
  m.streams.resize(options.streams);
  if (options.probe) m.config.replay.store_body_positions = true;
  m.agent = std::make_unique<core::Agent>(
      m.config, core::agent_spec(task, options.probe ? kProbeTargetDim : 0));
  m.make_probe();
  if (!resume.empty()) {
    m.agent->load_checkpoint(resume);  // CheckpointError propagates: nothing started yet
    if (m.probe) {
      if (auto head = m.probe->read(resume)) m.probe->adopt(std::move(head));
    }
  }
  m.planner_requests.emplace(m.config.prospec.planner_enabled, m.config.prospec.planner_candidates,
                             m.config.prospec.planner_horizon, options.max_planner_candidates,
                             options.max_planner_horizon);
  std::filesystem::create_directories(options.run_dir);
  m.stats = std::make_unique<RunStatistics>(
      (std::filesystem::path(options.run_dir) / "training_stats.csv").string(),
      m.config.evaluation_protocol_plans());
  m.eval_log = std::make_unique<core::EvaluationLog>(options.run_dir, m.config);
  if (!resume.empty()) m.rewind_evaluations(m.agent->progress().env_steps);
  m.reschedule(m.agent->progress().env_steps);
  m.publish_counters();
  m.make_learner();
  m.saves = std::make_unique<CheckpointWriter>(*m.agent, m.probe.get(), *m.learner, options.run_dir,
                                               m.config.train.checkpoint_replay);
}

AgentRuntime::~AgentRuntime() {
  try {
    shutdown();
  } catch (...) {
    // Destructors must not throw; shutdown() already reported what it could.
  }
}

Decision AgentRuntime::on_observation(const AgentInput& input) {
  return std::move(on_observations({input}).front());
}

std::vector<Decision> AgentRuntime::on_observations(const std::vector<AgentInput>& inputs) {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  use_torch_threads(impl_->config.system.acting_threads);
  if (impl_->shut_down) {
    std::vector<Decision> out(inputs.size());
    for (size_t i = 0; i < inputs.size(); ++i) {
      out[i].stream = inputs[i].stream;
      out[i].seq = inputs[i].seq;
      out[i].notes = {{NoteKind::kRefused, "the agent is shutting down"}};
    }
    return out;
  }
  return impl_->observe(inputs);
}

Decision AgentRuntime::refuse(uint64_t seq, const std::string& problem, int stream) {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  if (stream < 0 || stream >= static_cast<int>(impl_->streams.size())) {
    Decision d;
    d.stream = stream;
    d.seq = seq;
    d.notes = {{NoteKind::kRefused, "refused observation " + std::to_string(seq) + ": no stream " +
                                        std::to_string(stream)}};
    return d;
  }
  return impl_->refusal(stream, seq, problem);
}

void AgentRuntime::stream_left(int stream) {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  impl_->leave(stream);
}

ServiceResult AgentRuntime::save_checkpoint(const std::string& path, bool include_replay) {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  use_torch_threads(impl_->config.system.acting_threads);
  auto& m = *impl_;
  ServiceResult result;
  result.path =
      path.empty() ? (std::filesystem::path(m.options.run_dir) / m.options.checkpoint_name).string()
                   : path;
  // The checkpoint holds every update its replay owes, whatever the timing of the learner
  // thread: the same state for the same data (the updates would run before the next step).
  m.learner->settle(m.agent_steps());
  m.learner->pause();
  try {
    const Impl::Saving saving_now(m.saving);
    m.saves->save(result.path, include_replay);
    result.success = true;
    result.agent_steps = m.agent->progress().agent_steps;
    result.message = "saved " + std::to_string(result.agent_steps) + " agent steps, " +
                     std::to_string(m.agent->learner().update_count()) + " updates" +
                     (include_replay ? " and the replay" : " (no replay)");
  } catch (const std::exception& e) {
    result.success = false;
    result.message = "save to '" + result.path + "' failed: " + core::error_text(e);
    result.detail = core::error_detail(e);
  }
  m.learner->resume();
  return result;
}

ServiceResult AgentRuntime::load_checkpoint(const std::string& path) {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  use_torch_threads(impl_->config.system.acting_threads);
  auto& m = *impl_;
  ServiceResult result;
  result.path = path;
  if (path.empty()) {
    result.message = "load refused: no checkpoint path given";
    return result;
  }
  m.learner->pause();  // no update may run while the learner is swapped
  std::unique_ptr<ProbeHead> head;
  try {
    // The probe first, into a fresh head, so that a bad probe file changes nothing either.
    if (m.probe) head = m.probe->read(path);
    m.agent->load_checkpoint(path);
  } catch (const std::exception& e) {
    m.learner->resume();
    result.message = "load failed, nothing changed: " + core::error_text(e);
    result.detail = core::error_detail(e);
    return result;
  }
  const bool probe_restored = head != nullptr;
  if (head) m.probe->adopt(std::move(head));
  const auto progress = m.agent->progress();
  m.learner->restart_at(m.agent->learner().update_count());
  m.break_all_segments();  // each stream's next observation starts a new segment
  m.stats->abandon_evaluation();
  m.final_after_evaluations.reset();  // a final evaluation asked for before is the old run's
  m.rewind_evaluations(progress.env_steps);
  m.reschedule(progress.env_steps);  // and no episode under way
  m.publish_counters();
  m.learner->resume();
  result.success = true;
  result.agent_steps = progress.agent_steps;
  result.message = "loaded " + std::to_string(progress.agent_steps) + " agent steps, " +
                   std::to_string(m.agent->learner().update_count()) + " updates" +
                   (probe_restored ? "" : " (no probe state: probe starts fresh)");
  return result;
}

PlannerParamsResult AgentRuntime::set_planner_params(int k, int t) {
  return impl_->planner_requests->set(k, t);
}

PlannerParams AgentRuntime::planner_params() const { return impl_->planner_requests->params(); }

PlannerParams AgentRuntime::planner_ceiling() const {
  const auto& r = *impl_->planner_requests;
  return {r.max_k(), r.max_t(), r.params().enabled};
}

TrainingStatsRecord AgentRuntime::report(bool log_csv) {
  auto& m = *impl_;
  ImaginationErrors errors;
  errors.probe = NAN;
  if (m.probe) errors = m.probe->take_errors();
  return m.stats->report(m.learner->updates(), errors, log_csv);
}

std::vector<double> AgentRuntime::episode_returns() const {
  return impl_->stats->episode_returns();
}

std::vector<double> AgentRuntime::evaluation_returns() const {
  return impl_->stats->evaluation_returns();
}

double AgentRuntime::last_evaluation_return() const {
  return impl_->stats->last_evaluation_return();
}

size_t AgentRuntime::training_episodes() const { return impl_->stats->training_episodes(); }

uint64_t AgentRuntime::agent_steps() const { return impl_->stats->agent_steps(); }

uint64_t AgentRuntime::updates() const { return impl_->learner->updates(); }

std::optional<std::string> AgentRuntime::learner_error() const { return impl_->learner->error(); }

void AgentRuntime::pause_learning(bool paused) { impl_->learner->hold(paused); }

bool AgentRuntime::learning_paused() const { return impl_->learner->held(); }

bool AgentRuntime::evaluating() const { return impl_->evaluation_under_way.load(); }

std::string AgentRuntime::activity() const {
  if (impl_->saving) return "writing a checkpoint";
  const int episode = impl_->evaluation_episode, episodes = impl_->evaluation_episodes;
  if (episodes > 0) {
    return "evaluating, episode " + std::to_string(episode) + " of " + std::to_string(episodes);
  }
  return "";
}

void AgentRuntime::finish_run() {
  auto& m = *impl_;
  std::lock_guard<std::mutex> lock(m.acting_mutex);
  if (m.final_after_evaluations) return;
  m.episodes->evaluate_now();  // none when one is under way or due: that one is the final one
  m.final_after_evaluations = m.evaluations_completed;
}

bool AgentRuntime::final_evaluation_done() const {
  auto& m = *impl_;
  std::lock_guard<std::mutex> lock(m.acting_mutex);
  if (!m.final_after_evaluations) return false;
  return m.config.train.eval_episodes == 0 || m.evaluations_completed > *m.final_after_evaluations;
}

std::string AgentRuntime::set_planning(bool on) {
  return impl_->planner_requests->set_planning(on);
}

bool AgentRuntime::planning() const { return impl_->planner_requests->planning(); }

std::string AgentRuntime::set_evaluation_every(int64_t env_steps) {
  if (env_steps < 1) {
    return "refused: evaluations every " + std::to_string(env_steps) + " env steps (must be >= 1)";
  }
  auto& m = *impl_;
  std::lock_guard<std::mutex> lock(m.acting_mutex);
  m.episodes->set_evaluation_every(env_steps, m.agent->progress().env_steps);
  return "";
}

int64_t AgentRuntime::evaluation_every() const {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  return impl_->episodes->evaluation_every();
}

void AgentRuntime::settle() {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  impl_->learner->settle(impl_->agent_steps());
}

std::string AgentRuntime::run_dir() const { return impl_->options.run_dir; }

std::atomic<bool>& AgentRuntime::abandon_flag() { return impl_->agent->abandon_flag(); }

void AgentRuntime::shutdown() {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  auto& m = *impl_;
  if (m.shut_down) return;
  m.shut_down = true;
  m.agent->abandon_flag().store(true);
  m.learner->stop();
  if (m.options.save_on_shutdown) {
    use_torch_threads(m.config.system.acting_threads);
    const Impl::Saving saving_now(m.saving);
    m.saves->final_autosave();
  }
}

}  // namespace prospec::agent
