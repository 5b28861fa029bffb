// The agent runtime driven in lock-step by sim::Environment (walker_walk, state observations,
// the tiny test/agent/small_state.yaml config): reproducibility, checkpoints, planner
// parameters, bad and out-of-order observations, simulator restarts, evaluation episodes, the
// asynchronous mode, and several simulators (streams) feeding one agent. Episodes are cut to
// `episode_steps` agent steps by the driver (a time limit, as the simulator would report it) so
// that several fit in a short test.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "prospec/agent/agent_runtime.h"
#include "prospec/core/checkpoint.h"
#include "prospec/core/config.h"
#include "prospec/sim/environment.h"

namespace prospec::agent {
namespace {

namespace fs = std::filesystem;

core::Config small_config(uint64_t seed) {
  auto config =
      core::load_config_file(std::string(PROSPEC_SOURCE_DIR) + "/test/agent/small_state.yaml");
  config.system.seed = seed;
  return config;
}

// The simulator's description of its task is the runtime's (one type: core::TaskDescription).
core::TaskDescription describe(const sim::Environment& env) { return env.spec(); }

std::string fresh_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("prospec_agent_test_" + name);
  fs::remove_all(dir);
  return dir.string();
}

RuntimeOptions options_in(const std::string& dir) {
  RuntimeOptions o;
  o.run_dir = dir;
  o.save_on_shutdown = false;
  o.probe_batch = 16;
  return o;
}

// Plays the environment against the runtime like the lock-step simulator node does.
class LockStepDriver {
 public:
  // `stream`: which of the agent's streams it plays; `seed`: the environment's first reset.
  LockStepDriver(sim::Environment& env, int episode_steps, int stream = 0, uint64_t seed = 11)
      : env_(env), episode_steps_(episode_steps), stream_(stream), seed_(seed) {}

  AgentInput next_input() {
    if (!started_ || pending_.last) {
      pending_ = env_.reset(started_ ? std::nullopt : std::optional<uint64_t>(seed_));
      started_ = true;
    }
    AgentInput in;
    in.stream = stream_;
    in.seq = seq_++;
    in.episode = pending_.episode;
    in.step = pending_.step;
    in.first = pending_.first;
    in.last = pending_.last || pending_.step >= episode_steps_;
    pending_.last = in.last;
    in.terminal = pending_.terminal;
    in.reward = pending_.reward;
    in.discount = pending_.discount;
    in.state = pending_.state;
    for (const auto& p : pending_.body_positions) in.body_positions.push_back(p);
    return in;
  }

  void answer(const Decision& d) {
    if (!pending_.last) pending_ = env_.step(d.action);
  }

  // Runs n observations; returns every action taken, flattened.
  std::vector<double> run(AgentRuntime& agent, int n) {
    std::vector<double> actions;
    for (int i = 0; i < n; ++i) {
      auto d = agent.on_observation(next_input());
      EXPECT_TRUE(d.answer) << d.note();
      actions.insert(actions.end(), d.action.begin(), d.action.end());
      answer(d);
    }
    return actions;
  }

  uint64_t seq() const { return seq_; }

 private:
  sim::Environment& env_;
  int episode_steps_;
  int stream_;
  uint64_t seed_;
  sim::TimeStep pending_;
  bool started_ = false;
  uint64_t seq_ = 0;
};

sim::EnvironmentOptions state_env() {
  sim::EnvironmentOptions o;
  o.task = "walker_walk";
  o.render = false;
  return o;
}

struct RunRecord {
  std::vector<double> actions, returns;
  uint64_t updates = 0;
};

RunRecord reproducible_run(uint64_t seed, const std::string& dir, int steps) {
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(seed), describe(env), options_in(dir));
  LockStepDriver driver(env, 40);
  RunRecord r;
  r.actions = driver.run(agent, steps);
  r.returns = agent.episode_returns();
  agent.settle();
  r.updates = agent.updates();
  return r;
}

TEST(AgentRuntime, ReproducibleModeGivesTheSameRunForTheSameSeed) {
  const int steps = 150;  // 20 random steps, then 130 updates and planner actions
  auto a = reproducible_run(7, fresh_dir("repro_a"), steps);
  auto b = reproducible_run(7, fresh_dir("repro_b"), steps);
  auto c = reproducible_run(8, fresh_dir("repro_c"), steps);
  ASSERT_GE(a.returns.size(), 3u);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.returns, b.returns);
  EXPECT_EQ(a.updates, b.updates);
  EXPECT_NE(a.actions, c.actions);  // the seed matters: the test can fail
  // Updates due: one per agent step from the 20th on (steps 20..146 of the training episodes).
  EXPECT_GT(a.updates, 100u);
}

TEST(AgentRuntime, CheckpointRoundTripAndBadFiles) {
  const auto dir = fresh_dir("ckpt");
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(3), describe(env), options_in(dir));
  LockStepDriver driver(env, 40);
  driver.run(agent, 60);
  const auto steps = agent.agent_steps();
  auto saved = agent.save_checkpoint("", true);
  ASSERT_TRUE(saved.success) << saved.message;
  // Read after the save: it waits for the update still running after the last answer.
  const auto updates = agent.updates();
  EXPECT_EQ(saved.path, (fs::path(dir) / "checkpoint").string());
  EXPECT_TRUE(fs::exists(fs::path(saved.path) / "state.pt"));
  EXPECT_TRUE(fs::exists(fs::path(saved.path) / "replay.pt"));
  EXPECT_TRUE(fs::exists(fs::path(saved.path) / "probe.pt"));

  driver.run(agent, 30);
  EXPECT_GT(agent.agent_steps(), steps);

  auto bad = agent.load_checkpoint(dir + "/does_not_exist");
  EXPECT_FALSE(bad.success);
  EXPECT_FALSE(bad.message.empty());
  const auto before_bad = agent.agent_steps();
  fs::create_directories(dir + "/corrupt");
  std::ofstream(dir + "/corrupt/state.pt") << "not a checkpoint";  // closed at the ';'
  bad = agent.load_checkpoint(dir + "/corrupt");
  EXPECT_FALSE(bad.success);
  EXPECT_NE(bad.message.find("nothing changed"), std::string::npos) << bad.message;
  EXPECT_EQ(agent.agent_steps(), before_bad);
  driver.run(agent, 5);  // still acting normally

  // Each a user can cause reads as one line naming the file and what is wrong: no libtorch
  // internals, no backtrace.
  auto one_line = [](const std::string& message) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.find("Exception raised from"), std::string::npos) << message;
    EXPECT_EQ(message.find("PytorchStreamReader"), std::string::npos) << message;
    EXPECT_LT(message.size(), 300u) << message;
  };
  bad = agent.load_checkpoint(dir + "/does_not_exist");
  one_line(bad.message);
  EXPECT_NE(bad.message.find(dir + "/does_not_exist"), std::string::npos) << bad.message;
  const auto steps_now = agent.agent_steps();
  auto truncated_copy = [&](const std::string& name, const std::string& file) {
    const auto copy = dir + "/" + name;
    fs::copy(saved.path, copy, fs::copy_options::recursive);
    fs::resize_file(copy + "/" + file, fs::file_size(copy + "/" + file) / 2);
    return copy;
  };
  for (const std::string file : {"state.pt", "probe.pt", "replay.pt"}) {
    const auto copy = truncated_copy("truncated_" + file, file);
    bad = agent.load_checkpoint(copy);
    EXPECT_FALSE(bad.success) << file;
    one_line(bad.message);
    EXPECT_NE(bad.message.find(file), std::string::npos) << bad.message;
    // The archive reader says "truncated or corrupt" (probe.pt, read first), the checksum file
    // "... were written (truncated or replaced)".
    EXPECT_NE(bad.message.find("truncated"), std::string::npos) << bad.message;
    EXPECT_NE(bad.message.find(copy), std::string::npos) << bad.message;
    EXPECT_FALSE(bad.detail.empty());
    EXPECT_EQ(agent.agent_steps(), steps_now);
  }
  // A truncated checkpoint is refused as a resume too, with the same one line.
  try {
    AgentRuntime broken(small_config(3), describe(env), options_in(fresh_dir("ckpt_broken")),
                        dir + "/truncated_state.pt");
    ADD_FAILURE() << "resumed from a truncated checkpoint";
  } catch (const std::exception& e) {
    one_line(e.what());
    EXPECT_NE(std::string(e.what()).find("state.pt has"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  auto unwritable = agent.save_checkpoint("/proc/prospec_no", false);
  EXPECT_FALSE(unwritable.success);
  one_line(unwritable.message);
  EXPECT_NE(unwritable.message.find("/proc/prospec_no"), std::string::npos) << unwritable.message;

  auto loaded = agent.load_checkpoint(saved.path);
  ASSERT_TRUE(loaded.success) << loaded.message;
  EXPECT_EQ(loaded.agent_steps, steps);
  EXPECT_EQ(agent.agent_steps(), steps);
  EXPECT_EQ(agent.updates(), updates);
  driver.run(agent, 20);  // the run goes on from the restored state
  EXPECT_GT(agent.updates(), updates);

  // A fresh runtime resumes from it on start.
  AgentRuntime resumed(small_config(3), describe(env), options_in(fresh_dir("ckpt_resume")),
                       saved.path);
  EXPECT_EQ(resumed.agent_steps(), steps);
  EXPECT_EQ(resumed.updates(), updates);
}

// Autosaves onto a filesystem that fills up (a 1 MB tmpfs: two generations of ~0.4 MB and the
// third being written do not fit): the failed
// autosave is said in the next answer's note, training goes on, and the autosave that fitted
// stays, as the one a resume takes. The save service on the full disk answers false, in one line.
TEST(AgentRuntime, AFullDiskFailsTheAutosaveInOneLineAndTrainingGoesOn) {
  const auto dir = fresh_dir("full_disk");
  fs::create_directories(dir);
  if (std::system(("mount -t tmpfs -o size=1m tmpfs '" + dir + "' 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "skipped: cannot mount a 1 MB tmpfs here (needs root with mount rights)";
  }
  struct Unmount {
    std::string at;
    ~Unmount() { (void)std::system(("umount '" + at + "'").c_str()); }
  } unmount{dir};
  sim::Environment env(state_env());
  auto options = options_in(dir);
  auto config = small_config(3);
  config.train.checkpoint_every_env_steps = 40;  // every 20 agent steps (action repeat 2)
  AgentRuntime agent(config, describe(env), options);
  LockStepDriver driver(env, 40);
  std::string failure;
  bool saved_once = false;
  for (int i = 0; i < 600 && failure.empty(); ++i) {
    auto d = agent.on_observation(driver.next_input());
    ASSERT_TRUE(d.answer) << d.note();
    if (d.has_note(NoteKind::kAutosave)) failure = d.note();
    driver.answer(d);
    if (failure.empty() && fs::exists(dir + "/autosave/state.pt")) saved_once = true;
  }
  ASSERT_FALSE(failure.empty()) << "the autosaves never outgrew 1 MB";
  EXPECT_NE(failure.find("autosave at"), std::string::npos) << failure;
  EXPECT_NE(failure.find("No space left on device"), std::string::npos) << failure;
  EXPECT_EQ(failure.find('\n'), std::string::npos) << failure;
  EXPECT_TRUE(saved_once);
  const auto steps = agent.agent_steps();
  driver.run(agent, 30);                       // training goes on
  EXPECT_GE(agent.agent_steps(), steps + 28);  // an episode start stores no transition
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos)
        << "a half-written checkpoint was left: " << entry.path();
  }
  EXPECT_EQ(core::checkpoint_to_resume(dir + "/autosave"), dir + "/autosave");
  auto service = agent.save_checkpoint(dir + "/manual", true);
  EXPECT_FALSE(service.success);
  EXPECT_NE(service.message.find("No space left on device"), std::string::npos) << service.message;
  EXPECT_EQ(service.message.find('\n'), std::string::npos) << service.message;
}

TEST(AgentRuntime, PlannerParametersAreCheckedAndApplyFromTheNextAction) {
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(5), describe(env), options_in(fresh_dir("planner")));
  LockStepDriver driver(env, 1000);
  driver.run(agent, 25);  // past the random steps
  auto params = agent.planner_params();
  EXPECT_TRUE(params.enabled);
  EXPECT_EQ(params.k, 3);
  EXPECT_EQ(params.t, 2);
  for (auto [k, t] : {std::pair{0, 2}, {-1, 2}, {3, -4}, {1000, 2}, {3, 1000}}) {
    auto refused = agent.set_planner_params(k, t);
    EXPECT_FALSE(refused.success) << k << " " << t;
    EXPECT_FALSE(refused.message.empty());
    EXPECT_EQ(refused.params.k, 3);
    EXPECT_EQ(refused.params.t, 2);
  }
  // t = 0 (the critic alone scores the k first actions), as prospec.planner_horizon takes it.
  ASSERT_TRUE(agent.set_planner_params(3, 0).success);
  auto zero = agent.on_observation(driver.next_input());
  ASSERT_EQ(zero.candidates.size(), 3u);
  for (const auto& c : zero.candidates) EXPECT_EQ(c.points.size(), 1u);  // t + 1
  auto ok = agent.set_planner_params(5, 4);
  ASSERT_TRUE(ok.success) << ok.message;
  EXPECT_EQ(agent.planner_params().k, 5);
  EXPECT_EQ(agent.planner_params().t, 4);
  auto d = agent.on_observation(driver.next_input());
  ASSERT_EQ(d.candidates.size(), 5u);
  int chosen = 0;
  for (const auto& c : d.candidates) {
    EXPECT_EQ(c.points.size(), 5u);  // t + 1
    chosen += c.chosen;
    for (const auto& p : c.points) {
      for (double v : p) EXPECT_TRUE(std::isfinite(v));
    }
  }
  EXPECT_EQ(chosen, 1);
  EXPECT_EQ(d.cq.size(), 5u);

  // The planner switched off: training steps act with the policy alone (no candidates), and
  // on again from the next action.
  ASSERT_EQ(agent.set_planning(false), "");
  EXPECT_FALSE(agent.planning());
  d = agent.on_observation(driver.next_input());
  EXPECT_TRUE(d.candidates.empty());
  EXPECT_TRUE(d.cq.empty());
  ASSERT_EQ(agent.set_planning(true), "");
  d = agent.on_observation(driver.next_input());
  EXPECT_EQ(d.cq.size(), 5u);

  // A run started above the live ceiling (32 by default) may be set back to what it started
  // with, and no higher.
  auto wide = small_config(5);
  wide.prospec.planner_candidates = 64;
  AgentRuntime started_wide(wide, describe(env), options_in(fresh_dir("planner_wide")));
  EXPECT_TRUE(started_wide.set_planner_params(3, 2).success);
  EXPECT_TRUE(started_wide.set_planner_params(64, 2).success);
  EXPECT_FALSE(started_wide.set_planner_params(65, 2).success);
}

TEST(AgentRuntime, BadAndOutOfOrderObservationsAreHandled) {
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(9), describe(env), options_in(fresh_dir("bad")));
  LockStepDriver driver(env, 1000);
  driver.run(agent, 30);
  const auto steps = agent.agent_steps();

  auto in = driver.next_input();
  auto wrong = in;
  wrong.state.pop_back();
  auto d = agent.on_observation(wrong);
  EXPECT_TRUE(d.answer);  // answered, so a lock-step simulator does not stall
  EXPECT_NE(d.note().find("state has"), std::string::npos) << d.note();
  EXPECT_TRUE(d.has_note(NoteKind::kRefused));
  EXPECT_EQ(agent.agent_steps(), steps);  // nothing stored

  // The refused one comes again (the simulator republishes what it had no answer to): the
  // same answer again, nothing else.
  const auto neutral = d.action;
  d = agent.on_observation(wrong);
  EXPECT_TRUE(d.answer);
  EXPECT_TRUE(d.repeated);
  EXPECT_EQ(d.action, neutral);

  // An older seq from the simulator that is not the one answered last: followed at once (a new
  // segment, no transition), never dropped: a lock-step simulator would wait for its answer.
  auto old = in;
  old.seq = 3;
  d = agent.on_observation(old);
  EXPECT_TRUE(d.answer);
  EXPECT_NE(d.note().find("re-synchronised (seq 3 after"), std::string::npos) << d.note();
  EXPECT_TRUE(d.has_note(NoteKind::kStream));
  EXPECT_EQ(agent.agent_steps(), steps);

  auto nan_reward = driver.next_input();
  nan_reward.reward = NAN;
  d = agent.on_observation(nan_reward);
  EXPECT_TRUE(d.answer);
  EXPECT_NE(d.note().find("reward"), std::string::npos);
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_EQ(d.notes[0].kind, NoteKind::kDropped);
  EXPECT_EQ(agent.agent_steps(), steps);  // the transition was dropped
  driver.answer(d);

  d = agent.on_observation(driver.next_input());  // continues the new segment
  EXPECT_TRUE(d.answer);
  EXPECT_TRUE(d.note().empty()) << d.note();
  EXPECT_EQ(agent.agent_steps(), steps + 1);
  driver.answer(d);

  // The simulator restarts: seq goes back, a new first observation without a `last` before.
  sim::Environment env2(state_env());
  LockStepDriver restarted(env2, 1000);
  d = agent.on_observation(restarted.next_input());
  EXPECT_TRUE(d.answer);
  EXPECT_NE(d.note().find("restarted"), std::string::npos) << d.note();
  EXPECT_TRUE(d.has_note(NoteKind::kStream));
  restarted.answer(d);
  restarted.run(agent, 5);
  EXPECT_EQ(agent.agent_steps(), steps + 1 + 5);

  // A well-formed observation with a bogus huge seq is taken; the simulator's next one is
  // followed at once (the issue-12 wedge: the answer to 2^63 was never stepped).
  auto bogus = restarted.next_input();
  bogus.seq = uint64_t{1} << 63;
  d = agent.on_observation(bogus);
  EXPECT_TRUE(d.answer);
  d = agent.on_observation(restarted.next_input());
  EXPECT_TRUE(d.answer);
  EXPECT_FALSE(d.repeated);
  EXPECT_NE(d.note().find("re-synchronised"), std::string::npos) << d.note();
  restarted.answer(d);
  const auto before = agent.agent_steps();
  restarted.run(agent, 4);
  EXPECT_EQ(agent.agent_steps(), before + 4);
}

TEST(AgentRuntime, AnObservationAnsweredLastGetsTheSameAnswerAndChangesNothing) {
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(4), describe(env), options_in(fresh_dir("repeat")));
  LockStepDriver driver(env, 1000);
  driver.run(agent, 30);  // past the random steps: acting is stochastic
  const auto in = driver.next_input();
  const auto first = agent.on_observation(in);
  ASSERT_TRUE(first.answer);
  EXPECT_FALSE(first.repeated);
  agent.settle();
  const auto steps = agent.agent_steps();
  const auto updates = agent.updates();
  for (int i = 0; i < 3; ++i) {
    const auto again = agent.on_observation(in);
    EXPECT_TRUE(again.answer);
    EXPECT_TRUE(again.repeated);
    EXPECT_EQ(again.seq, in.seq);
    EXPECT_EQ(again.action, first.action);  // a fresh draw would differ
    EXPECT_TRUE(again.note().empty()) << again.note();
  }
  agent.settle();
  EXPECT_EQ(agent.agent_steps(), steps);
  EXPECT_EQ(agent.updates(), updates);
  driver.answer(first);
  const auto next = agent.on_observation(driver.next_input());
  EXPECT_TRUE(next.answer);
  EXPECT_FALSE(next.repeated);
  EXPECT_TRUE(next.note().empty()) << next.note();
  EXPECT_EQ(agent.agent_steps(), steps + 1);
}

// One evaluation = the protocol's episodes with the policy mean (planner off, the paper's
// supplement), then as many with the planner: both returns reported, neither learns or stores.
TEST(AgentRuntime, EvaluationEpisodesNeitherLearnNorStore) {
  auto config = small_config(4);
  ASSERT_TRUE(config.prospec.planner_enabled);
  ASSERT_FALSE(config.train.eval_with_planner);
  config.train.eval_every_env_steps = 80;  // 40 agent steps (action repeat 2): after episode 2
  config.train.eval_episodes = 1;
  RuntimeOptions o = options_in(fresh_dir("eval"));
  sim::Environment env(state_env());
  AgentRuntime agent(config, describe(env), o);
  LockStepDriver driver(env, 20);
  int evaluation = 0, planned = 0;
  uint64_t steps_at_eval = 0, updates_at_eval = 0;
  for (int i = 0; i < 100; ++i) {
    auto d = agent.on_observation(driver.next_input());
    if (d.evaluation) {
      if (evaluation == 0) {
        steps_at_eval = agent.agent_steps();
        updates_at_eval = agent.updates();
      }
      // Steps 0..20 of the first episode act with the policy (no candidates), 21..41 plan
      // (every step but the episode's last, which executes nothing).
      if (!d.cq.empty()) {
        EXPECT_GE(evaluation, 21) << "planned in the policy-mean episode";
        ++planned;
      }
      ++evaluation;
      EXPECT_EQ(agent.agent_steps(), steps_at_eval);
      EXPECT_EQ(agent.updates(), updates_at_eval);
    }
    driver.answer(d);
  }
  EXPECT_EQ(evaluation, 42);  // two episodes of steps 0..20
  EXPECT_EQ(planned, 20);
  ASSERT_EQ(agent.evaluation_returns().size(), 2u);
  auto r = agent.report(true);
  EXPECT_TRUE(std::isfinite(r.eval_return_policy));
  EXPECT_TRUE(std::isfinite(r.eval_return_planner));
  EXPECT_EQ(r.eval_return, r.eval_return_policy);
  EXPECT_FLOAT_EQ(r.eval_return_policy, static_cast<float>(agent.evaluation_returns()[0]));
  EXPECT_FLOAT_EQ(r.eval_return_planner, static_cast<float>(agent.evaluation_returns()[1]));
  EXPECT_TRUE(fs::exists(fs::path(agent.run_dir()) / "training_stats.csv"));
}

// eval.csv's data rows, each split at its commas.
std::vector<std::vector<std::string>> eval_rows(const std::string& run_dir) {
  std::ifstream in(fs::path(run_dir) / "eval.csv");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

TEST(AgentRuntime, EvalCsvHasEachEvaluationAndFollowsALoad) {
  const auto dir = fresh_dir("eval_csv");
  RuntimeOptions o = options_in(dir);
  auto config = small_config(6);
  config.train.eval_every_env_steps = 80;
  config.train.eval_episodes = 1;
  sim::Environment env(state_env());
  AgentRuntime agent(config, describe(env), o);
  LockStepDriver driver(env, 20);
  auto run_until_rows = [&](size_t n) {
    for (int i = 0; i < 600 && eval_rows(dir).size() < n; ++i) driver.run(agent, 1);
    return eval_rows(dir).size();
  };
  ASSERT_EQ(run_until_rows(1), 1u);
  auto row = eval_rows(dir)[0];
  ASSERT_EQ(row.size(), 10u);
  // The means of the evaluation's two episodes (policy mean, then planner): the protocol's
  // figure is the policy mean's, one episode per mode.
  const auto returns = agent.evaluation_returns();
  ASSERT_EQ(returns.size(), 2u);
  EXPECT_GE(std::stoll(row[0]), 80);
  EXPECT_NEAR(std::stod(row[1]), returns[0], 1e-3);
  EXPECT_EQ(row[5], "1");
  EXPECT_NEAR(std::stod(row[6]), returns[0], 1e-3);
  EXPECT_NEAR(std::stod(row[8]), returns[1], 1e-3);
  auto saved = agent.save_checkpoint("", true);
  ASSERT_TRUE(saved.success) << saved.message;
  ASSERT_EQ(run_until_rows(2), 2u);
  EXPECT_GT(std::stoll(eval_rows(dir)[1][0]), std::stoll(row[0]));
  EXPECT_NEAR(agent.last_evaluation_return(), std::stod(eval_rows(dir)[1][1]), 1e-3);
  // Back to the checkpoint: the second evaluation is no longer this run's past, and the last
  // evaluation the progress line shows is the first one's again.
  ASSERT_TRUE(agent.load_checkpoint(saved.path).success);
  ASSERT_EQ(eval_rows(dir).size(), 1u);
  EXPECT_EQ(eval_rows(dir)[0], row);
  EXPECT_NEAR(agent.last_evaluation_return(), std::stod(row[1]), 1e-3);
}

// prospec_train's evaluation rule (EvaluationSchedule): a fresh run evaluates at 0 env steps
// with train.evaluate_at_start, and a run resumed from an autosave saved at an evaluation's step,
// before that evaluation ran, runs it (the runtime used to skip it: eval.csv lost that row). The
// weights are kept at each multiple of train.keep_checkpoint_every_env_steps.
TEST(AgentRuntime, EvaluatesAtTheStartOwesTheEvaluationItsAutosaveCameBeforeAndKeepsWeights) {
  const auto dir = fresh_dir("eval_owed");
  auto config = small_config(6);
  config.train.evaluate_at_start = true;
  config.train.eval_every_env_steps = 80;
  config.train.eval_episodes = 1;
  config.prospec.planner_enabled = false;        // one mode: one episode per evaluation
  config.train.checkpoint_every_env_steps = 80;  // the autosave at each evaluation's step
  config.train.keep_checkpoint_every_env_steps = 80;
  {
    sim::Environment env(state_env());
    AgentRuntime agent(config, describe(env), options_in(dir));
    LockStepDriver driver(env, 20);
    driver.run(agent, 21);  // the first episode (20 steps + its last): the evaluation at 0
    ASSERT_EQ(eval_rows(dir).size(), 1u);
    EXPECT_EQ(eval_rows(dir)[0][0], "0");
    EXPECT_EQ(agent.agent_steps(), 0u) << "an evaluation episode stores nothing";
    // Train until the autosave at 80 env steps (40 agent steps), then stop at once: the
    // evaluation due there has not run.
    for (int i = 0; i < 200 && agent.agent_steps() < 40; ++i) driver.run(agent, 1);
    ASSERT_EQ(agent.agent_steps(), 40u);
    ASSERT_TRUE(fs::exists(dir + "/autosave/state.pt"));
    EXPECT_TRUE(fs::exists(dir + "/checkpoints/80/state.pt"));
    EXPECT_FALSE(fs::exists(dir + "/checkpoints/80/replay.pt")) << "kept weights hold no replay";
    ASSERT_EQ(eval_rows(dir).size(), 1u);
  }
  sim::Environment env(state_env());
  AgentRuntime resumed(config, describe(env), options_in(dir), dir + "/autosave");
  // The progress line's "last eval" goes on from eval.csv's last row, not NaN.
  EXPECT_NEAR(resumed.last_evaluation_return(), std::stod(eval_rows(dir)[0][1]), 1e-3);
  LockStepDriver driver(env, 20);
  driver.run(resumed, 21);  // the resumed run's first episode is the evaluation owed
  ASSERT_EQ(eval_rows(dir).size(), 2u);
  EXPECT_EQ(eval_rows(dir)[1][0], "80");
  EXPECT_EQ(resumed.agent_steps(), 40u);
}

// The node's end with exit_when_done (prospec_train's): finish_run() makes the next episode the
// final evaluation; final_evaluation_done() once its row is in eval.csv.
TEST(AgentRuntime, FinishRunEndsWithOneFinalEvaluation) {
  const auto dir = fresh_dir("finish_run");
  auto config = small_config(6);
  config.train.eval_episodes = 1;
  config.prospec.planner_enabled = false;
  sim::Environment env(state_env());
  AgentRuntime agent(config, describe(env), options_in(dir));
  LockStepDriver driver(env, 20);
  driver.run(agent, 30);  // into the second training episode
  EXPECT_FALSE(agent.final_evaluation_done()) << "not asked for";
  agent.finish_run();
  agent.finish_run();  // idempotent: still one evaluation
  EXPECT_FALSE(agent.final_evaluation_done());
  const auto steps = agent.agent_steps();
  driver.run(agent, 12);  // the rest of the training episode (21 observations each)
  EXPECT_FALSE(agent.final_evaluation_done());
  driver.run(agent, 21);  // the final evaluation's episode
  EXPECT_TRUE(agent.final_evaluation_done());
  ASSERT_EQ(eval_rows(dir).size(), 1u);
  EXPECT_EQ(std::stoull(eval_rows(dir)[0][0]), agent.agent_steps() * 2);  // action repeat 2
  EXPECT_EQ(agent.evaluation_returns().size(), 1u);
  EXPECT_GE(agent.agent_steps(), steps);
}

TEST(AgentRuntime, AsynchronousModeLearnsAndLoadsWhileRunning) {
  const auto dir = fresh_dir("async");
  RuntimeOptions o = options_in(dir);
  o.mode = LearnerMode::kAsynchronous;
  o.sync_every_updates = 5;
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(6), describe(env), o);
  LockStepDriver driver(env, 40);
  driver.run(agent, 80);
  auto saved = agent.save_checkpoint(dir + "/mid", false);
  ASSERT_TRUE(saved.success) << saved.message;
  driver.run(agent, 40);
  EXPECT_GT(agent.updates(), 0u);
  auto loaded = agent.load_checkpoint(dir + "/mid");
  ASSERT_TRUE(loaded.success) << loaded.message;
  EXPECT_EQ(loaded.agent_steps, 80u - 2u);  // 80 observations, 2 episode starts
  driver.run(agent, 40);
  agent.shutdown();
  auto d = agent.on_observation(driver.next_input());
  EXPECT_FALSE(d.answer);
}

// The updates due for `steps` stored transitions under the small config (20 random agent steps,
// one update per step from the 20th on).
uint64_t due_updates(uint64_t steps) { return steps < 20 ? 0 : steps - 20 + 1; }

TEST(AgentRuntime, WithoutOverlapEveryAnswerComesAfterItsUpdates) {
  RuntimeOptions o = options_in(fresh_dir("no_overlap"));
  o.overlap_updates = false;
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(3), describe(env), o);
  LockStepDriver driver(env, 40);
  for (int i = 0; i < 60; ++i) {
    auto in = driver.next_input();
    auto d = agent.on_observation(in);
    ASSERT_TRUE(d.answer) << d.note();
    // No settle(): the updates ran before the answer. The episode's last observation is not
    // acted on, so its update comes with the next observation.
    if (!in.last) {
      EXPECT_EQ(agent.updates(), due_updates(agent.agent_steps())) << i;
    }
    driver.answer(d);
  }
  EXPECT_GT(agent.updates(), 30u);
}

TEST(AgentRuntime, AsynchronousUpdatesNeverPassTheCap) {
  RuntimeOptions o = options_in(fresh_dir("async_cap"));
  o.mode = LearnerMode::kAsynchronous;
  o.async_max_update_ratio = 0.5;
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(4), describe(env), o);
  LockStepDriver driver(env, 40);
  for (int i = 0; i < 100; ++i) {
    auto d = agent.on_observation(driver.next_input());
    ASSERT_TRUE(d.answer) << d.note();
    EXPECT_LE(agent.updates(), agent.agent_steps() / 2) << i;
    driver.answer(d);
  }
  // The learner has its own thread: on a loaded machine it may not have finished an update
  // while the observations were answered (seen under ctest -j2). Give it time; the cap must
  // still hold at rest.
  for (int wait = 0; wait < 3000 && agent.updates() == 0; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_GT(agent.updates(), 0u);
  EXPECT_LE(agent.updates(), agent.agent_steps() / 2);
}

// Plays `n` observations and keeps, by seq, each input and decision.
struct Played {
  std::vector<AgentInput> inputs;
  std::vector<Decision> decisions;
};

Played play(AgentRuntime& agent, LockStepDriver& driver, int n) {
  Played p;
  for (int i = 0; i < n; ++i) {
    p.inputs.push_back(driver.next_input());
    p.decisions.push_back(agent.on_observation(p.inputs.back()));
    EXPECT_TRUE(p.decisions.back().answer) << p.decisions.back().note();
    driver.answer(p.decisions.back());
  }
  return p;
}

Point3 torso(const AgentInput& in) {  // the probe's body: the simulator's first (walker torso)
  return {in.body_positions[0][0], in.body_positions[0][1], in.body_positions[0][2]};
}

TEST(AgentRuntime, RealisedTracksAreTheTruePositionsOfTheStepsThatFollowed) {
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(5), describe(env), options_in(fresh_dir("realised")));
  LockStepDriver driver(env, 40);
  const size_t t = 2;  // the small config's planner horizon
  auto played = play(agent, driver, 100);
  agent.report(false);  // the averages start here
  const auto more = play(agent, driver, 100);
  played.inputs.insert(played.inputs.end(), more.inputs.begin(), more.inputs.end());
  played.decisions.insert(played.decisions.end(), more.decisions.begin(), more.decisions.end());
  double distance_sum[2] = {0, 0};
  size_t tracks = 0;
  for (size_t n = 100; n < played.decisions.size(); ++n) {
    const auto& d = played.decisions[n];
    if (d.realised.empty()) continue;
    ASSERT_EQ(d.realised.size(), 1u);  // one plan per step: one completes per step
    const auto& track = d.realised[0];
    ASSERT_EQ(track.realised.size(), t + 1);
    for (size_t j = 0; j <= t; ++j)  // the simulator's own torso positions, steps n-t .. n
      EXPECT_EQ(track.realised[j], torso(played.inputs[n - t + j])) << n << " " << j;
    // ... beside the chosen candidate that was planned at step n - t.
    const auto& start = played.decisions[n - t];
    auto chosen = std::find_if(start.candidates.begin(), start.candidates.end(),
                               [](const CandidateTrajectory& c) { return c.chosen; });
    ASSERT_NE(chosen, start.candidates.end());
    EXPECT_EQ(track.imagined, chosen->points);
    for (size_t j = 1; j <= t; ++j) {
      const auto& a = track.imagined[j];
      const auto& b = track.realised[j];
      distance_sum[j - 1] += std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    }
    ++tracks;
  }
  // Episodes of 40 steps: the last t plans of each cannot complete, and none crosses a cut.
  EXPECT_GT(tracks, 75u);
  EXPECT_LT(tracks, 100u);
  const auto r = agent.report(false);
  EXPECT_EQ(r.imagination_checks, tracks);
  ASSERT_EQ(r.imagined_position_error.size(), t);
  for (size_t j = 0; j < t; ++j)
    EXPECT_NEAR(r.imagined_position_error[j], distance_sum[j] / tracks, 1e-4);
  ASSERT_EQ(r.model_latent_error.size(), t);
  ASSERT_EQ(r.still_latent_error.size(), t);
  EXPECT_TRUE(std::isfinite(r.model_latent_error[t - 1]));
  EXPECT_TRUE(std::isfinite(r.probe_heldout_error));
}

TEST(AgentRuntime, TheProbeLossFalls) {
  sim::Environment env(state_env());
  AgentRuntime agent(small_config(9), describe(env), options_in(fresh_dir("probe")));
  LockStepDriver driver(env, 100);
  play(agent, driver, 22);  // 20 random steps, then the first updates: an untrained probe
  agent.settle();
  const float early = agent.report(false).probe_loss;
  play(agent, driver, 300);
  agent.settle();
  const float late = agent.report(false).probe_loss;
  ASSERT_TRUE(std::isfinite(early));
  EXPECT_LT(late, 0.5f * early) << early << " -> " << late;
}

// Two simulators feeding one agent, one round of observations at a time (as the node takes
// them in reproducible mode): each stream keeps its own episodes, the updates due count both
// streams' transitions, and the same seeds give the same run.
struct StreamsRecord {
  std::vector<double> actions[2];
  std::vector<double> returns;
  uint64_t agent_steps = 0, updates = 0;
  int planned = 0;
};

StreamsRecord two_stream_run(uint64_t seed, const std::string& dir, int rounds) {
  sim::Environment env0(state_env()), env1(state_env());
  RuntimeOptions o = options_in(dir);
  o.streams = 2;
  AgentRuntime agent(small_config(seed), describe(env0), o);
  LockStepDriver d0(env0, 30, 0, 11), d1(env1, 30, 1, 12);
  StreamsRecord r;
  for (int i = 0; i < rounds; ++i) {
    auto decisions = agent.on_observations({d0.next_input(), d1.next_input()});
    EXPECT_EQ(decisions.size(), 2u);
    for (int s = 0; s < 2; ++s) {
      const auto& d = decisions[s];
      EXPECT_TRUE(d.answer) << d.note();
      EXPECT_EQ(d.stream, s);
      r.actions[s].insert(r.actions[s].end(), d.action.begin(), d.action.end());
      r.planned += d.cq.empty() ? 0 : 1;
      // Only stream 0's plans are decoded into tracks (the node draws stream 0).
      if (s == 1) {
        EXPECT_TRUE(d.candidates.empty());
      }
    }
    d0.answer(decisions[0]);
    d1.answer(decisions[1]);
  }
  agent.settle();
  r.returns = agent.episode_returns();
  r.agent_steps = agent.agent_steps();
  r.updates = agent.updates();
  return r;
}

TEST(AgentRuntime, TwoStreamsKeepTheirEpisodesAndAreReproducible) {
  const int rounds = 100;  // 31 observations an episode per stream
  auto a = two_stream_run(7, fresh_dir("streams_a"), rounds);
  auto b = two_stream_run(7, fresh_dir("streams_b"), rounds);
  EXPECT_EQ(a.actions[0], b.actions[0]);
  EXPECT_EQ(a.actions[1], b.actions[1]);
  EXPECT_EQ(a.returns, b.returns);
  EXPECT_EQ(a.updates, b.updates);
  EXPECT_NE(a.actions[0], a.actions[1]);  // two simulators, two different streams of states
  // Each stream stores a transition per observation but its episodes' first: 100 rounds of 31
  // observations per episode leave 3 whole episodes and 7 observations each.
  EXPECT_EQ(a.agent_steps, 2u * (100 - 4));
  EXPECT_EQ(a.returns.size(), 6u);  // three episodes of each stream
  // One update per agent step of either stream from the 20th agent step on.
  EXPECT_EQ(a.updates, a.agent_steps - 20 + 1);
  EXPECT_GT(a.planned, 100);
}

TEST(AgentRuntime, AStreamThatLeavesHoldsNothingAndRejoins) {
  auto config = small_config(5);
  RuntimeOptions o = options_in(fresh_dir("streams_leave"));
  o.streams = 2;
  config.train.eval_every_env_steps = 120;  // 60 agent steps of both streams: after 30 rounds
  config.train.eval_episodes = 1;
  sim::Environment env0(state_env()), env1(state_env());
  AgentRuntime agent(config, describe(env0), o);
  LockStepDriver d0(env0, 20, 0, 11), d1(env1, 20, 1, 12);
  int rounds = 0, evaluating1 = 0;
  // Both streams until stream 1 is inside an evaluation episode.
  while (rounds < 200 && evaluating1 < 5) {
    auto decisions = agent.on_observations({d0.next_input(), d1.next_input()});
    evaluating1 += decisions[1].evaluation ? 1 : 0;
    d0.answer(decisions[0]);
    d1.answer(decisions[1]);
    ++rounds;
  }
  ASSERT_EQ(evaluating1, 5) << "no evaluation episode on stream 1";
  // Stream 1's simulator dies: its evaluation episode is abandoned and stream 0 goes on alone;
  // the evaluation completes from stream 0's episodes.
  agent.stream_left(1);
  const auto steps_before = agent.agent_steps();
  for (int i = 0; i < 100; ++i) {
    auto d = agent.on_observation(d0.next_input());
    EXPECT_TRUE(d.answer) << d.note();
    d0.answer(d);
  }
  EXPECT_GT(agent.agent_steps(), steps_before);
  auto report = agent.report(false);
  EXPECT_TRUE(std::isfinite(report.eval_return_policy));
  EXPECT_TRUE(std::isfinite(report.eval_return_planner));
  // Stream 1 restarts (a new simulator: seq from 0, a new episode) and rejoins.
  sim::Environment env1b(state_env());
  LockStepDriver d1b(env1b, 20, 1, 13);
  const auto steps_rejoin = agent.agent_steps();
  for (int i = 0; i < 10; ++i) {
    auto decisions = agent.on_observations({d0.next_input(), d1b.next_input()});
    EXPECT_TRUE(decisions[0].answer && decisions[1].answer) << decisions[1].note();
    d0.answer(decisions[0]);
    d1b.answer(decisions[1]);
  }
  // Stream 1 stores again (its 9 transitions after the first observation), whatever stream 0
  // does meanwhile (it may be in an evaluation episode, which stores nothing).
  EXPECT_GE(agent.agent_steps(), steps_rejoin + 9);
}

TEST(AgentRuntime, ObservationsNamingAStreamBadlyAreRefused) {
  sim::Environment env(state_env());
  RuntimeOptions o = options_in(fresh_dir("streams_bad"));
  o.streams = 2;
  AgentRuntime agent(small_config(6), describe(env), o);
  LockStepDriver d0(env, 20, 0, 11);
  auto in = d0.next_input();
  auto outside = in;
  outside.stream = 2;
  auto decisions = agent.on_observations({outside});
  ASSERT_EQ(decisions.size(), 1u);
  EXPECT_FALSE(decisions[0].answer);
  EXPECT_NE(decisions[0].note().find("names stream 2, but the agent has 2"), std::string::npos)
      << decisions[0].note();
  decisions = agent.on_observations({in, in});
  EXPECT_FALSE(decisions[0].answer || decisions[1].answer);
  EXPECT_NE(decisions[0].note().find("stream 0 given twice"), std::string::npos);
  EXPECT_TRUE(decisions[0].has_note(NoteKind::kRefused));
  EXPECT_EQ(agent.agent_steps(), 0u);
  // Nothing was taken: the same observation is still new.
  auto d = agent.on_observation(in);
  EXPECT_TRUE(d.answer);
  EXPECT_FALSE(d.repeated);
  o.streams = 0;
  EXPECT_THROW(AgentRuntime(small_config(6), describe(env), o), std::invalid_argument);
}

}  // namespace
}  // namespace prospec::agent
