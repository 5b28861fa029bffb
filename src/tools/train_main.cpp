// prospec_train: headless training of SAC / ProSpec on a prospec::sim task, in-process (no ROS).
//   prospec_train --config config/walker_walk.yaml --out runs/ww_1 [--seed 1] [--obs state]
//                 [--profile config/profiles/cpu_state.yaml] [--set sac.batch_size=128 ...]
//   prospec_train --resume runs/ww_1/checkpoint [--set train.total_env_steps=200000]
// Writes <out>/config.yaml, <out>/train.csv (one row per episode), <out>/eval.csv (one row per
// evaluation: the protocol's mode in mean_return.., and both modes' means when the planner is
// enabled) and <out>/checkpoint (replaced atomically). Episodes are seeded from the run seed
// and their index, so a resumed run sees the same episodes as an uninterrupted one.
#include <torch/torch.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <utility>
#include <vector>

#include <unistd.h>

#include "environment_setup.h"
#include "planner_diagnostics.h"
#include "prospec/agent/evaluation_schedule.h"
#include "prospec/agent/progress_report.h"
#include "prospec/agent/run_dir_lock.h"
#include "prospec/core/agent.h"
#include "prospec/core/checkpoint.h"
#include "prospec/core/config.h"
#include "prospec/core/csv_rows.h"
#include "prospec/core/error_text.h"
#include "prospec/core/evaluation_log.h"
#include "prospec/core/malloc_tuning.h"
#include "prospec/core/precision_support.h"
#include "prospec/core/step_profile.h"
#include "prospec/core/update_abandon.h"
#include "prospec/sim/environment.h"
#include "prospec/task_table.h"

namespace {

using prospec::core::Agent;
using prospec::core::Config;
using prospec::core::ReturnSummary;
using prospec::tools::agent_observation;
namespace fs = std::filesystem;

// train.csv's planner columns (PlannerDiagnostics, means over the episode's planned actions).
constexpr const char* kPlannerColumns[] = {"planner_override_fraction", "planner_cq_spread",
                                           "planner_action_change", "planner_latent_mse",
                                           "planner_q_error"};

// The auxiliary side at the episode's last update, after grad_norm (added later, so last): the
// auxiliary modules' gradient norm before clipping and each ProSpec loss term (eq. 4 alone, the
// cycle loss, the latent-consistency term), to tell which of them moves when aux_loss does.
constexpr std::pair<const char*, const char*> kLossTermColumns[] = {
    {"aux_grad_norm", "aux_grad_norm"},
    {"pred_loss", "prospec/pred_loss"},
    {"cycle_loss", "prospec/cycle_loss"},
    {"latent_consistency", "prospec/latent_consistency"}};

// SIGINT / SIGTERM: stop after the agent step (or evaluation step) under way, save the
// checkpoint and exit; a second signal exits at once (the last checkpoint stays as it was).
volatile std::sig_atomic_t g_stop = 0;
// The agent's abandon flag: an update in flight stops at once (it is owed, and runs after the
// resume), so the stop does not wait for an update of many seconds.
std::atomic<std::atomic<bool>*> g_abandon{nullptr};
void on_signal(int) {
  if (g_stop) std::_Exit(130);
  g_stop = 1;
  if (auto* flag = g_abandon.load()) flag->store(true);
  const char note[] =
      "prospec_train: stopping after this step (checkpoint follows; again: quit now)\n";
  [[maybe_unused]] auto written = write(STDERR_FILENO, note, sizeof note - 1);
}

struct Options {
  std::string config_path, out_dir, resume, obs;
  std::vector<std::string> profiles, overrides;
  int64_t seed = -1;
  int64_t profile_steps = 0;
  bool check = false, tasks = false;
};

Config build_config(const Options& o) {
  Config config;
  if (!o.resume.empty()) {
    config = prospec::core::read_checkpoint_config(o.resume);
    if (o.seed >= 0 || !o.obs.empty() || !o.config_path.empty() || !o.profiles.empty()) {
      throw std::invalid_argument("--resume takes the run's own config: use --set for changes");
    }
  } else {
    if (o.config_path.empty()) throw std::invalid_argument("--config or --resume is required");
    config = prospec::core::load_config_file(o.config_path);
    for (const auto& profile : o.profiles) prospec::core::apply_profile_file(config, profile);
    if (!o.obs.empty()) prospec::core::apply_overrides(config, {"env.observation=" + o.obs});
    if (o.seed >= 0) {
      prospec::core::apply_overrides(config, {"system.seed=" + std::to_string(o.seed)});
    }
  }
  prospec::core::apply_overrides(config, o.overrides);
  return config;
}

// Episode seeds: a function of the run seed and the episode index only, so a resumed run sees
// the episodes an uninterrupted one would. Training episode e of run seed s is simulator seed
// s * kRunSeedStride + e; evaluation episode k of round r adds kEvaluationSeedOffset +
// r * kEvaluationRoundStride + k to s * kRunSeedStride.
constexpr uint64_t kRunSeedStride = 1000003;
constexpr uint64_t kEvaluationSeedOffset = 500000000;
constexpr uint64_t kEvaluationRoundStride = 1000;  // a longer round shares seeds with the next
uint64_t episode_seed(const Config& c, int64_t episode) {
  return c.system.seed * kRunSeedStride + episode;
}
uint64_t eval_seed(const Config& c, int64_t round, int k) {
  return c.system.seed * kRunSeedStride + kEvaluationSeedOffset + round * kEvaluationRoundStride +
         k;
}

// A fresh run in a directory that holds a run's checkpoint would replace it at its first save
// and drop its rows: refused, so that the only way on from a checkpoint is --resume.
void refuse_fresh_run_over_checkpoint(const fs::path& out) {
  const auto checkpoint = (out / "checkpoint").string();
  for (const auto& dir : {checkpoint, prospec::core::previous_generation(checkpoint)}) {
    if (fs::exists(fs::path(dir) / prospec::core::kCheckpointStateFile))
      throw std::invalid_argument("--out " + out.string() + " holds a run's checkpoint (" + dir +
                                  "): --resume " + dir +
                                  " goes on with it, a fresh run needs another --out");
  }
}

class Trainer {
 public:
  Trainer(const Config& config, const std::string& out_dir, int64_t profile_steps = 0)
      : profile_steps_(profile_steps),
        config_(config),
        out_(out_dir),
        env_(prospec::tools::environment_options(config)),
        agent_(config, prospec::tools::agent_spec(env_.spec(), config)) {}

  void resume(const std::string& checkpoint) {
    agent_.load_checkpoint(checkpoint);
    if (!fs::exists(fs::path(checkpoint) / prospec::core::kCheckpointReplayFile))
      std::fprintf(stderr,
                   "warning: %s holds no replay (saved with train.checkpoint_replay=false): the "
                   "learner goes on from an empty replay, not as the interrupted run would\n",
                   checkpoint.c_str());
    std::printf("resumed from %s at %lld env steps (%lld episodes)\n", checkpoint.c_str(),
                static_cast<long long>(agent_.progress().env_steps),
                static_cast<long long>(agent_.progress().episodes));
  }

  std::atomic<bool>& abandon_flag() { return agent_.abandon_flag(); }

  void run() {
    fs::create_directories(out_);
    std::ofstream(out_ / "config.yaml") << prospec::core::to_yaml(config_);
    const auto& t = config_.train;
    const int64_t now = agent_.progress().env_steps;
    // The agent runtime's schedules (src/agent), checked at episode ends: evaluations as
    // EvaluationSchedule says (at 0, each multiple, owed after a resume: a run stopped during an
    // evaluation redoes it, with the same weights and episode seeds, so the same result); the
    // checkpoint and the kept weights at the first episode end past each multiple.
    eval_round_ = open_csv(now);
    evaluations_.emplace(prospec::agent::evaluation_settings(config_),
                         prospec::agent::EvaluationsSoFar{now, eval_log_->last_env_steps()});
    prospec::agent::Milestone checkpoints(t.checkpoint_every_env_steps, now);
    prospec::agent::Milestone kept(t.keep_checkpoint_every_env_steps, now);
    start_ = std::chrono::steady_clock::now();
    progress_.emplace(progress_context(), progress_sample());
    while (agent_.progress().env_steps < t.total_env_steps && !g_stop) {
      if (evaluations_->evaluation_pending()) {
        evaluate();
        if (g_stop) break;
      }
      train_episode();
      const int64_t steps = agent_.progress().env_steps;
      evaluations_->on_training_step(steps);
      if (checkpoints.reached(steps)) save(config_.train.checkpoint_replay);
      const int64_t keep_at = kept.next();  // named by the first multiple passed
      if (kept.reached(steps)) keep(keep_at);
    }
    if (!g_stop) {
      evaluations_->evaluate_now();  // the curve ends at the run's last step
      evaluate();
    }
    save(config_.train.checkpoint_replay);
    std::printf("%s at %lld env steps; checkpoint in %s\n", g_stop ? "stopped" : "done",
                static_cast<long long>(agent_.progress().env_steps), (out_ / "checkpoint").c_str());
  }

 private:
  // Opens the CSVs for appending, first dropping the rows written after the step the run starts
  // from: a resume's checkpoint, or 0 for a fresh run, whose directory can hold the rows of an
  // attempt stopped before its first checkpoint (main() refuses one that holds a checkpoint).
  // Returns the number of evaluations kept.
  int64_t open_csv(int64_t resumed_at) {
    eval_log_ = std::make_unique<prospec::core::EvaluationLog>(out_, config_);
    int64_t dropped = 0;
    prospec::core::keep_csv_rows(out_ / "train.csv", 1, [&](int64_t steps) {
      dropped += steps > resumed_at ? 1 : 0;
      return steps <= resumed_at;
    });
    if (resumed_at == 0 && dropped > 0)
      std::fprintf(stderr,
                   "prospec_train: %s held %lld training episodes of an earlier attempt that left "
                   "no checkpoint: dropped with its evaluations, the run starts from 0\n",
                   out_.c_str(), static_cast<long long>(dropped));
    // The evaluation due at the checkpoint's step came after it (evaluations run before the
    // next episode): it runs again.
    const int64_t evaluations = eval_log_->rewind(resumed_at - 1);
    // The progress line's "last eval" goes on from the last evaluation kept, not from NaN.
    if (const auto& last = eval_log_->last_row()) last_eval_ = last->protocol.mean;
    const auto path = out_ / "train.csv";
    const bool train_exists = fs::exists(path);
    if (train_exists) widen_header(path);
    train_csv_.open(path, std::ios::app);
    if (!train_exists) train_csv_ << train_header() << '\n';
    return evaluations;
  }

  static std::string train_header() {
    std::string header =
        "episode,env_steps,return,agent_steps_per_s,critic_loss,actor_loss,alpha,entropy,q_mean,"
        "aux_loss,wall_s";
    for (const char* key : kPlannerColumns) header += std::string(",") + key;
    // Last, so that a run resumed from an older train.csv keeps its columns in place.
    header += ",grad_norm";
    for (const auto& [column, key] : kLossTermColumns) header += std::string(",") + column;
    return header;
  }

  // A run resumed from an older train.csv: its header gains the columns added since (its old
  // rows stay shorter, which CSV readers fill with blanks), so that every row has a name for
  // each of its fields.
  static void widen_header(const fs::path& path) {
    std::ifstream in(path);
    std::string first, rest, line;
    std::getline(in, first);
    const auto header = train_header();
    if (first == header || header.rfind(first + ",", 0) != 0) return;  // current, or not ours
    while (std::getline(in, line)) rest += line + '\n';
    in.close();
    std::ofstream(path, std::ios::trunc) << header << '\n' << rest;
  }

  // Acting runs with its own thread count (batch 1 is fastest on one thread).
  prospec::core::ActResult act_result(bool deterministic, bool with_planner = true) {
    torch::set_num_threads(config_.system.acting_threads);
    auto result = agent_.act(deterministic, with_planner);
    torch::set_num_threads(config_.system.learner_threads_for(false));
    return result;
  }
  std::vector<double> act(bool deterministic, bool with_planner = true) {
    return act_result(deterministic, with_planner).action;
  }

  void train_episode() {
    const bool extras = config_.replay.store_body_positions;
    auto ts = env_.reset(episode_seed(config_, agent_.progress().episodes));
    agent_.begin_episode(agent_observation(ts, extras));
    double episode_return = 0;
    std::map<std::string, double> stats;
    const auto episode_start = std::chrono::steady_clock::now();
    int64_t steps = 0;
    using prospec::core::StepProfile;
    while (!ts.last && !g_stop) {  // a signal ends the episode here; its steps are kept
      StepProfile::Phases step, part;
      step.next("step");
      part.next("step/act");
      auto result = act_result(false);
      const auto& action = result.action;
      if (result.plan) planner_stats_.record_plan(*result.plan);
      part.next("step/env_step");
      ts = env_.step(action);
      episode_return += ts.reward;
      part.next("step/observe");
      agent_.observe(action, ts.reward, ts.discount, agent_observation(ts, extras), ts.last);
      // Before the update: the same weights the plan imagined with.
      if (result.plan) planner_stats_.record_outcome(agent_);
      part.next("step/learn");
      std::map<std::string, double> s;
      try {
        s = agent_.update();
      } catch (const prospec::core::UpdateAbandoned&) {
        break;  // a stop: the update is owed to the resumed run
      }
      if (!s.empty()) stats = s;
      part.next("step/sync");
      agent_.sync();  // reproducible mode: the acting copy follows every update
      part.finish();
      step.finish();
      ++steps;
      if (profile_steps_ > 0) profile_step(!s.empty());
    }
    planner_stats_.end_episode();
    if (!ts.last) return;  // cut by a signal: no episode row
    for (const auto& [key, value] : planner_stats_.take()) stats[key] = value;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - episode_start).count();
    log_episode(episode_return, steps / std::max(seconds, 1e-9), stats);
  }

  // --profile-steps: timing starts at the first agent step with an update and, after
  // profile_steps_ of them, the table goes to stdout and <out>/step_profile.txt and the run
  // stops as on a signal (checkpoint, exit).
  void profile_step(bool updated) {
    using prospec::core::StepProfile;
    if (!StepProfile::enabled()) {
      if (updated) {
        StepProfile::take();
        StepProfile::enable(true);
      }
      return;
    }
    if (++profiled_ < profile_steps_) return;
    StepProfile::enable(false);
    char head[256];
    std::snprintf(head, sizeof head,
                  "step profile: %s from %s, %lld agent steps from %lld env steps, learner threads "
                  "%d, acting threads %d\n",
                  config_.env.task.c_str(), config_.env.observation.c_str(),
                  static_cast<long long>(profiled_),
                  static_cast<long long>(agent_.progress().env_steps),
                  config_.system.learner_threads_for(false), config_.system.acting_threads);
    const auto text = head + StepProfile::table(StepProfile::take(), profiled_, "step");
    std::printf("%s", text.c_str());
    std::ofstream(out_ / "step_profile.txt") << text;
    g_stop = 1;
  }

  void log_episode(double episode_return, double steps_per_s,
                   const std::map<std::string, double>& stats) {
    const auto p = agent_.progress();
    auto stat = [&stats](const char* key) {
      auto it = stats.find(key);
      return it == stats.end() ? std::nan("") : it->second;
    };
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    train_csv_ << p.episodes << ',' << p.env_steps << ',' << episode_return << ',' << steps_per_s
               << ',' << stat("critic_loss") << ',' << stat("actor_loss") << ',' << stat("alpha")
               << ',' << stat("entropy") << ',' << stat("q_mean") << ',' << stat("aux_loss") << ','
               << wall;
    for (const char* key : kPlannerColumns) train_csv_ << ',' << stat(key);
    // The critic and encoder gradients' norm before clipping at the episode's last update: above
    // sac.grad_clip_norm, the clip is shortening that step.
    train_csv_ << ',' << stat("grad_norm");
    for (const auto& [column, key] : kLossTermColumns) train_csv_ << ',' << stat(key);
    train_csv_ << '\n';
    train_csv_.flush();
    if (p.episodes % config_.train.log_every_episodes != 0) return;
    // The agent node's progress line (ProgressReporter), every train.log_every_episodes episodes.
    auto& context = progress_->context();
    context.episodes = static_cast<size_t>(p.episodes);
    context.last_return = episode_return;
    context.last_eval = last_eval_;
    std::printf("[%s] %s\n", config_.env.task.c_str(), progress_->line(progress_sample()).c_str());
    if (auto estimate = progress_->estimate()) {
      std::printf("[%s] %s\n", config_.env.task.c_str(), estimate->c_str());
    }
    std::fflush(stdout);
  }

  prospec::agent::ProgressContext progress_context() const {
    prospec::agent::ProgressContext c;
    c.total_env_steps = static_cast<uint64_t>(config_.train.total_env_steps);
    c.pixels = config_.pixels();
    c.device = config_.system.device;
    return c;
  }
  prospec::agent::ProgressSample progress_sample() {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    return {wall, static_cast<uint64_t>(agent_.progress().env_steps),
            static_cast<uint64_t>(agent_.learner().update_count())};
  }

  // One deterministic evaluation episode, never recorded, with the policy mean or the planner;
  // NaN when a signal cut it.
  double evaluation_episode(uint64_t seed, bool with_planner) {
    const bool extras = config_.replay.store_body_positions;
    auto ts = env_.reset(seed);
    agent_.begin_evaluation_episode(agent_observation(ts, extras));
    double total = 0;
    while (!ts.last && !g_stop) {
      ts = env_.step(act(true, with_planner));
      total += ts.reward;
      agent_.observe_evaluation(agent_observation(ts, extras));
    }
    return g_stop ? std::nan("") : total;
  }

  // The evaluation due: its episodes in the schedule's order (train.eval_episodes in the
  // protocol's mode, train.eval_with_planner, then as many in the other mode when the planner is
  // enabled), episode k of either mode on the same seed, so the difference is the planner's.
  void evaluate() {
    std::vector<double> with_planner, policy;
    while (evaluations_->evaluation_pending()) {
      const auto mode = evaluations_->next_episode();
      auto& returns = mode.with_planner ? with_planner : policy;
      const double r = evaluation_episode(
          eval_seed(config_, eval_round_, static_cast<int>(returns.size())), mode.with_planner);
      if (g_stop) return;  // cut by a signal: no row, the resumed run evaluates this step again
      returns.push_back(r);
    }
    if (with_planner.empty() && policy.empty()) return;  // train.eval_episodes = 0
    const bool planner = config_.prospec.planner_enabled;
    const bool protocol_planner = config_.evaluation_protocol_plans();
    ++eval_round_;
    prospec::core::EvaluationRow row;
    row.env_steps = agent_.progress().env_steps;
    row.episodes = config_.train.eval_episodes;
    row.policy = ReturnSummary::of(policy);
    row.planner = ReturnSummary::of(with_planner);
    row.protocol = protocol_planner ? row.planner : row.policy;
    eval_log_->append(row);
    const auto& main = row.protocol;
    const auto& other = protocol_planner ? row.policy : row.planner;
    last_eval_ = main.mean;
    std::printf("[%s] eval at %lld env steps: %.1f +- %.1f over %d episodes (%s)",
                config_.env.task.c_str(), static_cast<long long>(row.env_steps), main.mean, main.sd,
                row.episodes, protocol_planner ? "planner" : "policy mean");
    if (planner) {
      std::printf("; %s: %.1f +- %.1f", protocol_planner ? "policy mean" : "planner", other.mean,
                  other.sd);
    }
    std::printf("\n");
    std::fflush(stdout);
  }

  void save(bool with_replay) {
    agent_.save_checkpoint((out_ / "checkpoint").string(), with_replay, nullptr,
                           /*keep_previous=*/true);
  }

  // The weights at the first episode end past `due` env steps, named by the multiple.
  void keep(int64_t due) {
    agent_.save_checkpoint((out_ / "checkpoints" / std::to_string(due)).string(),
                           /*include_replay=*/false, nullptr, /*keep_previous=*/false);
  }

  int64_t profile_steps_ = 0, profiled_ = 0;
  Config config_;
  fs::path out_;
  prospec::sim::Environment env_;
  Agent agent_;
  std::ofstream train_csv_;
  std::unique_ptr<prospec::core::EvaluationLog> eval_log_;
  prospec::tools::PlannerDiagnostics planner_stats_;
  std::optional<prospec::agent::EvaluationSchedule> evaluations_;
  std::optional<prospec::agent::ProgressReporter> progress_;
  int64_t eval_round_ = 0;
  double last_eval_ = std::nan("");
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

int main(int argc, char** argv) {
  prospec::core::keep_freed_memory_in_process();
  CLI::App app{"prospec_train: headless SAC / ProSpec training on the prospec MuJoCo tasks"};
  Options o;
  app.add_option("--config", o.config_path, "YAML config (config/walker_walk.yaml, ...)");
  app.add_option("--profile", o.profiles,
                 "partial config applied after --config, e.g. config/profiles/cpu_state.yaml "
                 "(repeatable)");
  app.add_option("--set", o.overrides, "override: section.key=value (repeatable, after profiles)");
  app.add_option("--seed", o.seed, "run seed (system.seed)");
  app.add_option("--out", o.out_dir, "output directory (default runs/<task>_s<seed>)");
  app.add_option("--resume", o.resume, "checkpoint directory to resume from");
  app.add_option("--obs", o.obs, "observation override")->check(CLI::IsMember({"pixels", "state"}));
  app.add_flag("--check", o.check,
               "set the run up as it would start (config, simulator, agent; a checkpoint with "
               "--resume), print the config as YAML and exit: nothing is trained or written");
  app.add_option("--profile-steps", o.profile_steps,
                 "time each part of N agent steps from the first update on, write the table to "
                 "<out>/step_profile.txt and stop (checkpoint as on a signal)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--tasks", o.tasks,
               "print the simulator's tasks (the task table: name, action repeat) and exit");
  CLI11_PARSE(app, argc, argv);
  if (o.tasks) {
    for (const auto& entry : prospec::kTasks)
      std::printf("%.*s %d\n", static_cast<int>(entry.name.size()), entry.name.data(),
                  entry.action_repeat);
    return 0;
  }
  try {
    if (!o.resume.empty()) {
      // A checkpoint whose files do not verify gives way to the generation before it.
      std::string note;
      o.resume = prospec::core::checkpoint_to_resume(o.resume, &note);
      if (!note.empty()) std::fprintf(stderr, "prospec_train: %s\n", note.c_str());
    }
    const Config config = build_config(o);
    if (o.out_dir.empty()) {
      o.out_dir = !o.resume.empty()
                      ? fs::path(o.resume).parent_path().string()
                      : "runs/" + config.env.task + "_s" + std::to_string(config.system.seed);
    }
    // One live run per --out (a second is refused naming the first); --check writes nothing.
    std::optional<prospec::agent::RunDirLock> lock;
    if (!o.check) lock.emplace(o.out_dir);
    if (o.resume.empty()) refuse_fresh_run_over_checkpoint(o.out_dir);
    torch::set_num_threads(config.system.learner_threads_for(false));
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line as it comes, also into a file
    const auto precision = prospec::core::encoder_precision_note(config.system);
    if (!precision.empty()) std::fprintf(stderr, "prospec_train: %s\n", precision.c_str());
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    Trainer trainer(config, o.out_dir, o.profile_steps);
    g_abandon.store(&trainer.abandon_flag());
    if (!o.resume.empty()) trainer.resume(o.resume);
    if (o.check) {
      // Everything a run refuses at its start has been refused by now (scripts/prospec_grid.py
      // check runs this for each of a grid's runs before hours are spent on them).
      std::printf("%s", prospec::core::to_yaml(config).c_str());
      return 0;
    }
    trainer.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prospec_train: %s\n", prospec::core::error_text(e).c_str());
    return 1;
  }
  return 0;
}
