#include "prospec/agent/agent_runtime.h"

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>

#include "prospec/agent/background_learner.h"
#include "prospec/agent/probe_head.h"
#include "prospec/core/agent.h"
#include "prospec/core/checkpoint.h"
#include "prospec/core/error_text.h"
#include "prospec/core/prospec_config.h"

namespace prospec::agent {

LearnerMode parse_learner_mode(const std::string& name) {
  if (name == "reproducible") return LearnerMode::kReproducible;
  if (name == "async") return LearnerMode::kAsynchronous;
  throw std::invalid_argument("learner mode must be 'reproducible' or 'async', got '" + name + "'");
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kProbeFile = "probe.pt";

// Reads the probe head's file of a checkpoint; a file that cannot be read is a CheckpointError
// naming it (libtorch's own message carries a backtrace).
void load_probe(ProbeHead& probe, const std::filesystem::path& file) {
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(file.string());
    probe.load(archive);
  } catch (const std::exception&) {
    throw core::CheckpointError("checkpoint '" + file.parent_path().string() +
                                "': " + file.filename().string() +
                                " cannot be read (truncated or corrupt)");
  }
}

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

core::AgentSpec agent_spec(const TaskDescription& task, bool probe) {
  core::AgentSpec spec;
  spec.task = task.task;
  spec.state_dim = task.state_dim;
  spec.action_dim = task.action_dim;
  spec.action_low = task.action_low;
  spec.action_high = task.action_high;
  spec.extras_dim = probe ? kProbeTargetDim : 0;
  return spec;
}

void check_fit(const core::Config& config, const TaskDescription& task) {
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

}  // namespace

struct AgentRuntime::Impl {
  core::Config config;
  TaskDescription task;
  RuntimeOptions options;
  std::unique_ptr<core::Agent> agent;
  std::unique_ptr<ProbeHead> training_probe, acting_probe;
  std::mutex probe_mutex;  // acting_probe: decoded by the acting thread, refreshed at syncs
  std::unique_ptr<BackgroundLearner> learner;
  int torso_index = 0;

  // Acting state (the acting thread, under acting_mutex).
  std::mutex acting_mutex;
  bool have_seq = false;
  uint64_t last_seq = 0;     // the latest observation taken as data
  bool have_answer = false;  // the latest answer, sent again when its observation comes again
  uint64_t answered_seq = 0;
  std::vector<double> answered_action;
  bool segment_open = false;  // the replay / frame stack hold this episode's previous step
  bool evaluating = false;    // the current episode is an evaluation episode
  bool eval_planner = false;  // ... acting with the planner (else the policy mean)
  // Evaluation episodes still to run, in order (true = with the planner): the protocol's mode
  // first (train.eval_with_planner), then the other one when the planner is enabled.
  std::deque<bool> eval_queue;
  std::vector<double> eval_batch[2];  // this evaluation's returns: [0] policy, [1] planner
  std::vector<double> prev_action;
  double prev_torso_x = 0;
  double episode_return = 0;
  int64_t synced_at = -1;  // learner update count of the acting copy (reproducible mode)
  int64_t next_eval_at = 0, next_autosave_at = 0;
  bool shut_down = false;

  // Planner parameters requested through the service (applied before the next action).
  mutable std::mutex params_mutex;
  int wanted_k = 0, wanted_t = 0;

  // Statistics (any thread).
  mutable std::mutex stats_mutex;
  std::map<std::string, double> learner_stats;
  double probe_loss = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> returns, eval_returns;
  // The last evaluation's means: the protocol's, the policy mean's, the planner's.
  double last_eval_return = std::numeric_limits<double>::quiet_NaN();
  double last_eval_policy = std::numeric_limits<double>::quiet_NaN();
  double last_eval_planner = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> last_cq;
  double last_latency_ms = 0;
  uint64_t agent_steps = 0, env_steps = 0, episodes = 0;
  uint64_t report_steps = 0, report_updates = 0;
  Clock::time_point report_time = Clock::now();
  std::unique_ptr<TrainingStatsCsv> csv;

  Impl(const core::Config& c, const TaskDescription& t, const RuntimeOptions& o)
      : config(c), task(t), options(o) {}

  int64_t eval_every() const {
    return options.eval_every_env_steps >= 0 ? options.eval_every_env_steps
                                             : config.train.eval_every_env_steps;
  }
  int eval_count() const {
    return options.eval_episodes >= 0 ? options.eval_episodes : config.train.eval_episodes;
  }

  // Updates the learner owes after `steps` transitions: updates_per_step for every agent step
  // from the one that makes the agent ready (core::Agent::ready_to_update) on.
  int64_t updates_due(int64_t steps) const {
    const int64_t start = config.first_update_agent_steps();
    if (steps < start) return 0;
    return (steps - start + 1) * config.sac.updates_per_step;
  }

  void one_update() {  // the learner thread
    auto stats = agent->learner().update(agent->progress().env_steps);
    const int64_t count = agent->learner().update_count();
    double probe = std::numeric_limits<double>::quiet_NaN();
    if (training_probe && count % std::max(1, options.probe_every_updates) == 0) {
      probe = training_probe->train_step(agent->learner(), options.probe_batch);
    }
    if (options.mode == LearnerMode::kAsynchronous &&
        count % std::max(1, options.sync_every_updates) == 0) {
      sync_acting_copy();
    }
    std::lock_guard<std::mutex> lock(stats_mutex);
    learner_stats = std::move(stats);
    if (!std::isnan(probe)) probe_loss = probe;
  }

  void sync_acting_copy() {
    agent->sync();
    if (training_probe) {
      std::lock_guard<std::mutex> lock(probe_mutex);
      acting_probe->copy_from(*training_probe);
    }
  }

  void make_probes() {
    if (!options.probe) return;
    training_probe = std::make_unique<ProbeHead>(config.network.latent_dim, options.probe_hidden,
                                                 options.probe_lr, config.system.seed);
    acting_probe = std::make_unique<ProbeHead>(config.network.latent_dim, options.probe_hidden,
                                               options.probe_lr, config.system.seed);
    acting_probe->copy_from(*training_probe);
  }

  // The first multiple of `every` after `now` (never, for every <= 0).
  static int64_t next_multiple(int64_t now, int64_t every) {
    return every > 0 ? (now / every + 1) * every : std::numeric_limits<int64_t>::max();
  }

  void reschedule(int64_t env_steps_now) {
    next_eval_at = next_multiple(env_steps_now, eval_every());
    next_autosave_at = next_multiple(env_steps_now, options.autosave_every_env_steps);
  }

  void publish_counters() {
    auto progress = agent->progress();
    std::lock_guard<std::mutex> lock(stats_mutex);
    agent_steps = progress.agent_steps;
    env_steps = progress.env_steps;
  }

  core::AgentObservation replay_observation(const AgentInput& in, bool segment_start) {
    core::AgentObservation obs;
    if (config.pixels()) obs.image = in.image;
    obs.state = in.state;
    if (training_probe) {
      const auto& torso = in.body_positions[torso_index];
      const double vx =
          segment_start ? 0.0 : (torso[0] - prev_torso_x) / std::max(task.control_timestep, 1e-9);
      obs.extras = {static_cast<float>(vx), static_cast<float>(torso[1]),
                    static_cast<float>(torso[2])};
      prev_torso_x = torso[0];
    }
    return obs;
  }

  // One evaluation: eval_count() episodes in the protocol's mode, then as many in the other
  // mode when the planner is enabled, so both figures exist for every evaluation.
  void schedule_evaluation() {
    const bool protocol = config.evaluation_protocol_plans();
    eval_queue.assign(eval_count(), protocol);
    if (config.prospec.planner_enabled)
      eval_queue.insert(eval_queue.end(), eval_count(), !protocol);
  }

  std::vector<double> neutral_action() const {
    std::vector<double> a(task.action_dim);
    for (int i = 0; i < task.action_dim; ++i)
      a[i] = 0.5 * (task.action_low[i] + task.action_high[i]);
    return a;
  }

  void finish_episode() {
    std::lock_guard<std::mutex> lock(stats_mutex);
    if (evaluating) {
      eval_batch[eval_planner ? 1 : 0].push_back(episode_return);
      eval_returns.push_back(episode_return);
      if (eval_queue.empty()) {
        auto mean = [](const std::vector<double>& v) {
          return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                           : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
        };
        last_eval_policy = mean(eval_batch[0]);
        last_eval_planner = mean(eval_batch[1]);
        last_eval_return =
            config.evaluation_protocol_plans() ? last_eval_planner : last_eval_policy;
        eval_batch[0].clear();
        eval_batch[1].clear();
      }
    } else {
      returns.push_back(episode_return);
      ++episodes;
    }
  }

  void begin_segment(const AgentInput& in) {
    if (in.first) {
      evaluating = !eval_queue.empty();
      if (evaluating) {
        eval_planner = eval_queue.front();
        eval_queue.pop_front();
      }
      episode_return = 0;
    }
    auto obs = replay_observation(in, true);
    evaluating ? agent->begin_evaluation_episode(obs) : agent->begin_episode(obs);
    segment_open = true;
  }

  void continue_segment(const AgentInput& in) {
    auto obs = replay_observation(in, false);
    episode_return += in.reward;
    if (evaluating) {
      agent->observe_evaluation(obs);
      return;
    }
    const double discount = in.terminal ? 0.0 : in.discount;
    agent->observe(prev_action, in.reward, discount, obs, in.last);
    const int64_t env_now = agent->progress().env_steps;
    if (env_now >= next_eval_at) {
      schedule_evaluation();  // from the next episode on
      next_eval_at = next_multiple(env_now, eval_every());
    }
    if (env_now >= next_autosave_at) {
      autosave();
      next_autosave_at = next_multiple(env_now, options.autosave_every_env_steps);
    }
  }

  void autosave() {
    const auto dir = (std::filesystem::path(options.run_dir) / "autosave").string();
    learner->pause();
    try {
      save_to(dir, options.autosave_replay);
    } catch (...) {
      learner->resume();
      throw;
    }
    learner->resume();
  }

  // Writes the core checkpoint, then the probe next to it (temporary name + rename).
  void save_to(const std::string& dir, bool include_replay) {
    agent->save_checkpoint(dir, include_replay);
    if (training_probe) {
      const auto file = (std::filesystem::path(dir) / kProbeFile).string();
      torch::serialize::OutputArchive archive;
      training_probe->save(archive);
      archive.save_to(file + ".tmp");
      std::filesystem::rename(file + ".tmp", file);
    }
  }

  bool overlapping() const {
    return options.mode == LearnerMode::kReproducible && options.overlap_updates;
  }

  // Reproducible mode: runs the updates due after the transitions stored so far and waits for
  // them, then takes the learner's weights if a sync point was passed.
  void catch_up_learner() {
    const int64_t due = updates_due(agent->progress().agent_steps);
    learner->set_limit(due);
    learner->wait_for(due);
    const int64_t count = learner->count();
    const int64_t every = std::max(1, options.sync_every_updates);
    if (count / every != synced_at / every) {
      sync_acting_copy();
      synced_at = count;
    }
  }

  // Overlapped reproducible mode, after an answer: the updates now due start in the learner
  // thread while the simulator steps; the next observation waits for them (catch_up_learner).
  void start_due_updates() {
    if (overlapping() && !evaluating)
      learner->set_limit(updates_due(agent->progress().agent_steps));
  }

  void train_before_acting() {
    if (options.mode == LearnerMode::kReproducible) {
      if (!overlapping()) catch_up_learner();  // overlapped: done when the observation came
      return;
    }
    const int64_t due = updates_due(agent->progress().agent_steps);
    const double ratio = options.async_max_update_ratio;
    const int64_t limit = due == 0    ? 0
                          : ratio > 0 ? static_cast<int64_t>(ratio * agent->progress().agent_steps)
                                      : std::numeric_limits<int64_t>::max();
    learner->set_limit(limit);
  }

  void apply_planner_params() {
    auto* planner = agent->acting().planner();
    if (!planner) return;
    std::lock_guard<std::mutex> lock(params_mutex);
    if (planner->candidates() != wanted_k || planner->horizon() != wanted_t) {
      planner->set_params(wanted_k, wanted_t);
    }
  }

  std::vector<CandidateTrajectory> tracks(const core::PlanResult& plan, const AgentInput& in) {
    torch::Tensor decoded;
    {
      std::lock_guard<std::mutex> lock(probe_mutex);
      decoded = acting_probe->decode(plan.latents).to(torch::kFloat64).contiguous();
    }
    const int64_t k = decoded.size(0), steps = decoded.size(1);
    std::vector<std::vector<Point3>> per_step(k, std::vector<Point3>(steps));
    auto acc = decoded.accessor<double, 3>();
    for (int64_t i = 0; i < k; ++i) {
      for (int64_t j = 0; j < steps; ++j)
        per_step[i][j] = {acc[i][j][0], acc[i][j][1], acc[i][j][2]};
    }
    const auto& torso = in.body_positions[torso_index];
    auto points =
        integrate_probe_tracks(per_step, {torso[0], torso[1], torso[2]}, task.control_timestep);
    auto cq_tensor = plan.cq.to(torch::kCPU, torch::kFloat64).contiguous();
    std::vector<double> cq(cq_tensor.data_ptr<double>(), cq_tensor.data_ptr<double>() + k);
    return rank_candidates(std::move(points), cq, static_cast<int>(plan.best));
  }

  Decision act(const AgentInput& in, Clock::time_point start) {
    Decision d;
    d.answer = true;
    d.seq = in.seq;
    d.evaluation = evaluating;
    if (in.last) {
      // The episode is over: no action of ours is executed, so spend no planning on it.
      d.action = neutral_action();
    } else {
      if (evaluating) {
        learner->pause();  // evaluation: no learning
      } else {
        learner->resume();
        train_before_acting();
      }
      apply_planner_params();
      d.random = !evaluating && agent->progress().agent_steps < config.initial_random_agent_steps();
      const auto act_start = Clock::now();
      auto result = agent->act(evaluating, !evaluating || eval_planner);
      d.act_ms = ms_since(act_start);
      d.action = result.action;
      if (result.plan) {
        auto cq = result.plan->cq.to(torch::kCPU, torch::kFloat64).contiguous();
        d.cq.assign(cq.data_ptr<double>(), cq.data_ptr<double>() + cq.numel());
        if (acting_probe) d.candidates = tracks(*result.plan, in);
      }
    }
    prev_action = d.action;
    d.latency_ms = ms_since(start);
    std::lock_guard<std::mutex> lock(stats_mutex);
    if (!d.cq.empty()) last_cq = d.cq;
    if (!in.last && !d.random) last_latency_ms = d.act_ms;
    return d;
  }

  // The simulator publishes an unanswered observation again after a while (its answer or the
  // observation itself may have been lost): one we answered already gets the same answer again,
  // and nothing else happens (no transition, no learning, no statistics).
  std::optional<Decision> repeat_of_answered(uint64_t seq) const {
    if (!have_answer || seq != answered_seq) return std::nullopt;
    Decision d;
    d.answer = true;
    d.repeated = true;
    d.seq = seq;
    d.action = answered_action;
    return d;
  }

  void remember_answer(const Decision& d) {
    if (!d.answer) return;
    have_answer = true;
    answered_seq = d.seq;
    answered_action = d.action;
  }

  Decision refusal(uint64_t seq, const std::string& problem) {
    if (auto again = repeat_of_answered(seq)) return *again;
    // Not stored, and the step chain is broken: the next good observation starts a new
    // segment. It is still answered (neutral action) so a lock-step simulator never waits for
    // an answer that will not come.
    Decision refused;
    refused.seq = seq;
    segment_open = false;
    refused.problem = "refused observation " + std::to_string(seq) + ": " + problem;
    // last_seq stays: a bad observation's seq is no evidence of where the stream is.
    refused.answer = true;
    refused.action = neutral_action();
    remember_answer(refused);
    return refused;
  }

  Decision observe(const AgentInput& in) {
    const auto start = Clock::now();
    if (auto again = repeat_of_answered(in.seq)) return *again;
    if (auto problem = check_input(in, task, config.pixels())) return refusal(in.seq, *problem);
    std::string note;
    if (have_seq && in.seq <= last_seq) {
      // Not the one answered last, so not a repeat: the simulator restarted (seq from 0), or
      // a seq taken earlier was bogus. Follow the simulator's stream from here, at once: a
      // lock-step simulator publishes nothing new until this one is answered.
      note = (in.first ? "simulator restarted (seq " : "sequence re-synchronised (seq ") +
             std::to_string(in.seq) + " after " + std::to_string(last_seq) + "): new " +
             (in.first ? "episode" : "segment");
      segment_open = false;
    } else if (segment_open && !in.first && in.seq != last_seq + 1) {
      note = "observations " + std::to_string(last_seq + 1) + ".." + std::to_string(in.seq - 1) +
             " missing: new segment";
      segment_open = false;
    } else if (segment_open && in.first) {
      note = "new episode without 'last': the previous one is left unfinished";
    }
    have_seq = true;
    last_seq = in.seq;
    // The updates started after the previous answer finish before this step is stored.
    if (overlapping()) catch_up_learner();
    if (auto bad_reward = reward_problem(in)) {
      note = "observation " + std::to_string(in.seq) + ": " + *bad_reward +
             ": transition dropped, new segment";
      segment_open = false;
    }
    if (in.first || !segment_open) {
      begin_segment(in);
    } else {
      continue_segment(in);
    }
    if (in.last) {
      segment_open = false;
      finish_episode();
    }
    publish_counters();
    auto d = act(in, start);
    start_due_updates();
    if (auto failure = learner->error()) note += (note.empty() ? "" : "; ") + *failure;
    d.problem = note;
    remember_answer(d);
    return d;
  }
};

AgentRuntime::AgentRuntime(const core::Config& config, const TaskDescription& task,
                           const RuntimeOptions& options, const std::string& resume)
    : impl_(std::make_unique<Impl>(config, task, options)) {
  auto& m = *impl_;
  use_torch_threads(config.system.acting_threads);
  check_fit(config, task);
  if (options.probe) {
    if (task.body_names.empty())
      throw std::invalid_argument("probe: the simulator reports no bodies (set probe: false)");
    auto it = options.probe_body.empty()
                  ? task.body_names.begin()
                  : std::find(task.body_names.begin(), task.body_names.end(), options.probe_body);
    if (it == task.body_names.end()) {
      throw std::invalid_argument("probe_body '" + options.probe_body +
                                  "' is not among the simulator's bodies");
    }
    m.torso_index = static_cast<int>(it - task.body_names.begin());
    m.config.replay.store_body_positions = true;
  }
  if (options.max_planner_candidates < 1 || options.max_planner_horizon < 1 ||
      options.max_planner_candidates > core::kMaxPlannerCandidates ||
      options.max_planner_horizon > core::kMaxPlannerHorizon) {
    throw std::invalid_argument("max_planner_candidates/horizon must be in [1, " +
                                std::to_string(core::kMaxPlannerCandidates) + "] / [1, " +
                                std::to_string(core::kMaxPlannerHorizon) + "]");
  }
  m.agent = std::make_unique<core::Agent>(m.config, agent_spec(task, options.probe));
  m.make_probes();
  if (!resume.empty()) {
    m.agent->load_checkpoint(resume);  // CheckpointError propagates: nothing started yet
    const auto probe_file = std::filesystem::path(resume) / kProbeFile;
    if (m.training_probe && std::filesystem::exists(probe_file)) {
      load_probe(*m.training_probe, probe_file);
      m.acting_probe->copy_from(*m.training_probe);
    }
  }
  m.wanted_k = m.config.prospec.planner_candidates;
  m.wanted_t = m.config.prospec.planner_horizon;
  m.synced_at = m.agent->learner().update_count();
  m.reschedule(m.agent->progress().env_steps);
  m.publish_counters();
  std::filesystem::create_directories(options.run_dir);
  m.csv = std::make_unique<TrainingStatsCsv>(
      (std::filesystem::path(options.run_dir) / "training_stats.csv").string());
  m.learner = std::make_unique<BackgroundLearner>([this] { impl_->one_update(); },
                                                  config.system.learner_threads,
                                                  m.agent->learner().update_count());
}

AgentRuntime::~AgentRuntime() {
  try {
    shutdown();
  } catch (...) {
    // Destructors must not throw; shutdown() already reported what it could.
  }
}

Decision AgentRuntime::on_observation(const AgentInput& input) {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  use_torch_threads(impl_->config.system.acting_threads);
  if (impl_->shut_down) {
    Decision d;
    d.seq = input.seq;
    d.problem = "the agent is shutting down";
    return d;
  }
  return impl_->observe(input);
}

Decision AgentRuntime::refuse(uint64_t seq, const std::string& problem) {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  return impl_->refusal(seq, problem);
}

ServiceResult AgentRuntime::save_checkpoint(const std::string& path, bool include_replay) {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  use_torch_threads(impl_->config.system.acting_threads);
  auto& m = *impl_;
  ServiceResult result;
  result.path =
      path.empty() ? (std::filesystem::path(m.options.run_dir) / m.options.checkpoint_name).string()
                   : path;
  m.learner->pause();
  try {
    m.save_to(result.path, include_replay);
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
  std::unique_ptr<ProbeHead> probe;
  try {
    const auto probe_file = std::filesystem::path(path) / kProbeFile;
    if (m.training_probe && std::filesystem::exists(probe_file)) {
      // Read the probe first into a fresh head, so a bad probe file changes nothing either.
      probe = std::make_unique<ProbeHead>(m.config.network.latent_dim, m.options.probe_hidden,
                                          m.options.probe_lr, m.config.system.seed);
      load_probe(*probe, probe_file);
    }
    m.agent->load_checkpoint(path);
  } catch (const std::exception& e) {
    m.learner->resume();
    result.message = "load failed, nothing changed: " + core::error_text(e);
    result.detail = core::error_detail(e);
    return result;
  }
  const bool probe_restored = probe != nullptr;
  if (probe) {
    m.training_probe = std::move(probe);
    std::lock_guard<std::mutex> probe_lock(m.probe_mutex);
    m.acting_probe->copy_from(*m.training_probe);
  }
  const auto progress = m.agent->progress();
  m.learner->reset_count(m.agent->learner().update_count());
  m.synced_at = m.agent->learner().update_count();
  m.segment_open = false;  // the next observation starts a new segment
  m.evaluating = false;
  m.eval_queue.clear();
  m.reschedule(progress.env_steps);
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
  auto& m = *impl_;
  PlannerParamsResult result;
  result.params = planner_params();
  if (!result.params.enabled) {
    result.message = "refused: the planner is disabled (prospec.planner_enabled is false)";
    return result;
  }
  if (k < 1 || t < 1) {
    result.message = "refused: k and t must be >= 1 (got k=" + std::to_string(k) +
                     ", t=" + std::to_string(t) + ")";
    return result;
  }
  if (k > m.options.max_planner_candidates || t > m.options.max_planner_horizon) {
    result.message = "refused: k must be <= " + std::to_string(m.options.max_planner_candidates) +
                     " and t <= " + std::to_string(m.options.max_planner_horizon) +
                     " (got k=" + std::to_string(k) + ", t=" + std::to_string(t) + ")";
    return result;
  }
  {
    std::lock_guard<std::mutex> lock(m.params_mutex);
    m.wanted_k = k;
    m.wanted_t = t;
  }
  result.success = true;
  result.params = planner_params();
  result.message =
      "k=" + std::to_string(k) + ", t=" + std::to_string(t) + " apply from the next action";
  return result;
}

PlannerParams AgentRuntime::planner_params() const {
  std::lock_guard<std::mutex> lock(impl_->params_mutex);
  PlannerParams p;
  p.k = impl_->wanted_k;
  p.t = impl_->wanted_t;
  p.enabled = impl_->config.prospec.planner_enabled;
  return p;
}

TrainingStatsRecord AgentRuntime::report(double sim_time, bool log_csv) {
  auto& m = *impl_;
  const int64_t updates = m.learner->count();
  std::lock_guard<std::mutex> lock(m.stats_mutex);
  TrainingStatsRecord r;
  r.sim_time = sim_time;
  r.env_steps = m.env_steps;
  r.agent_steps = m.agent_steps;
  r.updates = updates;
  r.episode = static_cast<uint32_t>(m.episodes);
  r.episode_return = m.returns.empty() ? NAN : static_cast<float>(m.returns.back());
  r.eval_return = static_cast<float>(m.last_eval_return);
  r.eval_return_policy = static_cast<float>(m.last_eval_policy);
  r.eval_return_planner = static_cast<float>(m.last_eval_planner);
  auto stat = [&m](const char* key) {
    auto it = m.learner_stats.find(key);
    return it == m.learner_stats.end() ? NAN : static_cast<float>(it->second);
  };
  r.critic_loss = stat("critic_loss");
  r.actor_loss = stat("actor_loss");
  r.alpha_loss = stat("alpha_loss");
  r.prediction_loss = stat("prospec/pred_loss");
  r.cycle_loss = stat("prospec/cycle_loss");
  r.temperature = stat("alpha");
  r.probe_loss = static_cast<float>(m.probe_loss);
  const double seconds = std::chrono::duration<double>(Clock::now() - m.report_time).count();
  if (seconds > 0) {
    r.updates_per_second = static_cast<float>((updates - m.report_updates) / seconds);
    r.agent_steps_per_second = static_cast<float>((m.agent_steps - m.report_steps) / seconds);
  }
  m.report_time = Clock::now();
  m.report_updates = updates;
  m.report_steps = m.agent_steps;
  r.planner_latency_ms = static_cast<float>(m.last_latency_ms);
  r.candidate_cq.assign(m.last_cq.begin(), m.last_cq.end());
  if (log_csv) m.csv->write(r);
  return r;
}

std::vector<double> AgentRuntime::episode_returns() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex);
  return impl_->returns;
}

std::vector<double> AgentRuntime::evaluation_returns() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex);
  return impl_->eval_returns;
}

uint64_t AgentRuntime::agent_steps() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex);
  return impl_->agent_steps;
}

uint64_t AgentRuntime::updates() const { return impl_->learner->count(); }

void AgentRuntime::settle() {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  if (impl_->overlapping())
    impl_->learner->wait_for(impl_->updates_due(impl_->agent->progress().agent_steps));
}

std::string AgentRuntime::run_dir() const { return impl_->options.run_dir; }

void AgentRuntime::shutdown() {
  std::lock_guard<std::mutex> lock(impl_->acting_mutex);
  auto& m = *impl_;
  if (m.shut_down) return;
  m.shut_down = true;
  m.learner->stop();
  if (m.options.save_on_shutdown && m.options.autosave_every_env_steps > 0) {
    use_torch_threads(m.config.system.acting_threads);
    m.save_to((std::filesystem::path(m.options.run_dir) / "autosave").string(),
              m.options.autosave_replay);
  }
}

}  // namespace prospec::agent
