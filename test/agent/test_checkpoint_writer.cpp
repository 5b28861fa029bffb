// CheckpointWriter on a real core::Agent (walker_walk from state, the tiny small_state.yaml) and
// a LearnerSchedule whose updates only count: where each save goes, what it holds (the probe's
// file inside the same checkpoint, no replay in kept weights), and that a scheduled save that
// fails neither throws nor leaves the learner paused, and says why once.
#include "prospec/agent/checkpoint_writer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "prospec/agent/imagination_probe.h"
#include "prospec/agent/learner_schedule.h"
#include "prospec/agent/probe_binding.h"
#include "prospec/agent/probe_head.h"
#include "prospec/core/agent.h"
#include "prospec/core/checkpoint.h"
#include "prospec/core/sac_learner.h"
#include "prospec/sim/environment.h"

namespace prospec::agent {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  Fixture() : env(env_options()), task(env.spec()) {
    config =
        core::load_config_file(std::string(PROSPEC_SOURCE_DIR) + "/test/agent/small_state.yaml");
    config.replay.store_body_positions = true;
    agent = std::make_unique<core::Agent>(config, core::agent_spec(task, kProbeTargetDim));
    RuntimeOptions o;
    o.probe_batch = 16;
    probe = make_imagination_probe(o, config, task, 1, *agent);
    LearnerScheduleOptions lo;
    auto count = [this] { return ++updates; };
    auto no_sync = [] {};
    learner = std::make_unique<LearnerSchedule>(lo, count, no_sync, 0);
  }
  ~Fixture() { learner->stop(); }
  static sim::EnvironmentOptions env_options() {
    sim::EnvironmentOptions o;
    o.task = "walker_walk";
    o.render = false;
    return o;
  }
  sim::Environment env;
  core::TaskDescription task;
  core::Config config;
  std::unique_ptr<core::Agent> agent;
  std::unique_ptr<ImaginationProbe> probe;
  std::atomic<int64_t> updates{0};
  std::unique_ptr<LearnerSchedule> learner;
};

fs::path fresh_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("prospec_checkpoint_writer_" + name);
  fs::remove_all(dir);
  return dir;
}

bool has_probe_file(const fs::path& dir) { return fs::exists(dir / ProbeVisualiser::kFile); }

TEST(CheckpointWriter, AutosavesKeepThePreviousOneAndHoldTheProbe) {
  Fixture f;
  const auto dir = fresh_dir("autosave");
  CheckpointWriter writer(*f.agent, f.probe.get(), *f.learner, dir, /*autosave_replay=*/true);
  writer.autosave(40);
  ASSERT_FALSE(writer.take_failure());
  ASSERT_TRUE(fs::exists(dir / "autosave" / "state.pt"));
  EXPECT_TRUE(fs::exists(dir / "autosave" / "replay.pt"));
  EXPECT_TRUE(has_probe_file(dir / "autosave"));
  EXPECT_FALSE(fs::exists(dir / "autosave.previous"));
  writer.autosave(80);
  ASSERT_FALSE(writer.take_failure());
  EXPECT_TRUE(fs::exists(dir / "autosave.previous" / "state.pt"));
  EXPECT_EQ(core::checkpoint_to_resume((dir / "autosave").string()), (dir / "autosave").string());
}

TEST(CheckpointWriter, KeptWeightsHoldNoReplayAndAWriterWithoutProbeWritesNoProbeFile) {
  Fixture f;
  const auto dir = fresh_dir("keep");
  CheckpointWriter writer(*f.agent, nullptr, *f.learner, dir, /*autosave_replay=*/true);
  writer.keep(80);
  ASSERT_FALSE(writer.take_failure());
  ASSERT_TRUE(fs::exists(dir / "checkpoints" / "80" / "state.pt"));
  EXPECT_FALSE(fs::exists(dir / "checkpoints" / "80" / "replay.pt"));
  EXPECT_FALSE(has_probe_file(dir / "checkpoints" / "80"));
  writer.save(dir / "manual", /*include_replay=*/false);
  EXPECT_TRUE(fs::exists(dir / "manual" / "state.pt"));
  EXPECT_FALSE(fs::exists(dir / "autosave")) << "a save elsewhere is not the autosave";
}

TEST(CheckpointWriter, AFailedScheduledSaveIsSaidOnceAndTheLearnerGoesOn) {
  Fixture f;
  const auto dir = fresh_dir("fails");
  fs::create_directories(dir);
  const auto blocked = dir / "a_file";
  std::ofstream(blocked) << "not a directory";
  CheckpointWriter writer(*f.agent, f.probe.get(), *f.learner, blocked, true);
  EXPECT_NO_THROW(writer.autosave(120));
  const auto failure = writer.take_failure();
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->rfind("autosave at 120 env steps failed", 0), 0u) << *failure;
  EXPECT_EQ(failure->find('\n'), std::string::npos) << *failure;
  EXPECT_FALSE(writer.take_failure()) << "said once";
  EXPECT_NO_THROW(writer.keep(160));
  const auto kept = writer.take_failure();
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->rfind("keeping the weights at 160 env steps failed", 0), 0u) << *kept;
  // Not left paused: the updates due run.
  ASSERT_GT(f.learner->updates_due(5), 0);
  f.learner->settle(5);
  EXPECT_EQ(f.learner->updates(), f.learner->updates_due(5));
  // The shutdown's save and a service's throw instead (their callers report it).
  EXPECT_ANY_THROW(writer.final_autosave());
  EXPECT_ANY_THROW(writer.save(blocked / "manual", false));
}

}  // namespace
}  // namespace prospec::agent
