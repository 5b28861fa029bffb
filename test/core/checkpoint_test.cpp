// Checkpoints: round trip, exact resume, extra files, the shape-checked module reader, and every
// bad checkpoint refused with the agent untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "prospec/core/agent.h"
#include "toy_agent_spec.h"

namespace prospec::core {
namespace {
namespace fs = std::filesystem;

// A small deterministic stand-in for a task: s' = 0.9 s + 0.1 f(a), reward -|s|, 10 steps.
struct ToyTask {
  std::vector<float> s{0.5f, -0.2f, 0.1f};
  int t = 0;
  AgentObservation observation() const { return {{}, s, {}}; }
  double step(const std::vector<double>& a) {
    s = {0.9f * s[0] + 0.1f * float(a[0]), 0.9f * s[1] + 0.1f * float(a[1]),
         0.9f * s[2] + 0.1f * float(a[0] * a[1])};
    ++t;
    return -std::abs(s[0]) - std::abs(s[1]);
  }
  bool last() const { return t % 10 == 0; }
};

Config toy_config(const std::string& task = "cartpole_swingup") {
  Config c = parse_config("");
  apply_overrides(
      c, {"env.task=" + task, "env.observation=state", "sac.batch_size=16",
          "sac.initial_random_env_steps=40", "network.hidden_dim=32", "network.state_hidden_dim=32",
          "replay.capacity=1000", "prospec.planner_enabled=false", "prospec.prediction_loss=false",
          "prospec.cycle_loss=false", "system.seed=7"});
  return c;
}

// Runs `steps` agent steps of training (act, step, observe, update, sync).
void train(Agent& agent, ToyTask& task, int steps) {
  for (int i = 0; i < steps; ++i) {
    if (task.t % 10 == 0) agent.begin_episode(task.observation());
    auto action = agent.act(false).action;
    const double reward = task.step(action);
    agent.observe(action, reward, 1.0, task.observation(), task.last());
    agent.update();
    agent.sync();
  }
}

std::vector<torch::Tensor> snapshot(Agent& agent) { return agent.learner().state_tensors(); }

bool same(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!torch::equal(a[i], b[i])) return false;
  }
  return true;
}

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("prospec_ckpt_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CheckpointTest, ResumeGivesIdenticalParameters) {
  Agent uninterrupted(toy_config(), toy_agent_spec(3));
  ToyTask task;
  train(uninterrupted, task, 60);  // 6 episodes; 40 updates after the random steps
  uninterrupted.save_checkpoint(path("at60"), /*with_replay=*/true);
  ToyTask task_at_save = task;
  train(uninterrupted, task, 40);
  const auto expected = snapshot(uninterrupted);

  Agent resumed(toy_config(), toy_agent_spec(3));
  resumed.load_checkpoint(path("at60"));
  EXPECT_EQ(resumed.progress().agent_steps, 60);
  EXPECT_EQ(resumed.learner().update_count(), 41);
  train(resumed, task_at_save, 40);
  EXPECT_TRUE(same(snapshot(resumed), expected));
  EXPECT_EQ(resumed.learner().update_count(), uninterrupted.learner().update_count());
  EXPECT_DOUBLE_EQ(resumed.learner().alpha(), uninterrupted.learner().alpha());
}

TEST_F(CheckpointTest, RoundTripRestoresEverythingAndOverwritesAtomically) {
  Agent agent(toy_config(), toy_agent_spec(3));
  ToyTask task;
  train(agent, task, 30);
  agent.save_checkpoint(path("c"), false);
  agent.save_checkpoint(path("c"), true);  // replaces the previous one
  EXPECT_TRUE(fs::exists(path("c") + "/state.pt"));
  EXPECT_TRUE(fs::exists(path("c") + "/replay.pt"));
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename(), "c") << "temporary left behind";
  }
  Agent copy(toy_config(), toy_agent_spec(3));
  copy.load_checkpoint(path("c"));
  EXPECT_TRUE(same(snapshot(copy), snapshot(agent)));
  EXPECT_EQ(copy.learner().replay().total_steps_added(),
            agent.learner().replay().total_steps_added());
  EXPECT_EQ(read_checkpoint_config(path("c")).system.seed, 7u);
}

// Each bad checkpoint: CheckpointError, and the agent's state is exactly what it was.
class BadCheckpointTest : public CheckpointTest {
 protected:
  void expect_refused(const std::string& dir, const std::string& message_part) {
    Agent agent(toy_config(), toy_agent_spec(3));
    ToyTask task;
    train(agent, task, 30);
    const auto before = snapshot(agent);
    const auto steps = agent.progress().agent_steps;
    try {
      agent.load_checkpoint(dir);
      FAIL() << "loaded a bad checkpoint";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos) << e.what();
    }
    EXPECT_TRUE(same(snapshot(agent), before));
    EXPECT_EQ(agent.progress().agent_steps, steps);
    train(agent, task, 1);  // still usable
  }
  std::string good_checkpoint(const Config& config = toy_config(),
                              AgentSpec spec = toy_agent_spec(3)) {
    Agent other(config, spec);
    ToyTask task;
    train(other, task, 25);
    other.save_checkpoint(path("good"), false);
    return path("good");
  }
};

TEST_F(BadCheckpointTest, Missing) { expect_refused(path("nothing_here"), "no such checkpoint"); }

TEST_F(BadCheckpointTest, Truncated) {
  const auto dir = good_checkpoint();
  const auto file = dir + "/state.pt";
  fs::resize_file(file, fs::file_size(file) / 2);
  expect_refused(dir, "state.pt has");              // the checksum file's size
  fs::remove(dir + "/" + kCheckpointChecksumFile);  // as written before checksums existed
  expect_refused(dir, "truncated or corrupt");      // the archive reader's own check
}

TEST_F(BadCheckpointTest, RandomBytes) {
  const auto dir = good_checkpoint();
  std::mt19937 rng(1);
  std::ofstream out(dir + "/state.pt", std::ios::binary | std::ios::trunc);
  for (int i = 0; i < 100000; ++i) out.put(static_cast<char>(rng() & 0xff));
  out.close();
  expect_refused(dir, "state.pt has");
  fs::remove(dir + "/" + kCheckpointChecksumFile);
  expect_refused(dir, "truncated or corrupt");
}

// Bytes overwritten in the middle of a file, its size unchanged: the archive reader does not
// see it (before checksums, a damaged replay loaded without a word); the CRC-32 does.
void overwrite_middle(const std::string& file, size_t count) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(fs::file_size(file) / 2));
  for (size_t i = 0; i < count; ++i) f.put(static_cast<char>(0xA5));
}

TEST_F(BadCheckpointTest, CorruptReplayIsRefusedNamingTheFile) {
  Agent other(toy_config(), toy_agent_spec(3));
  ToyTask task;
  train(other, task, 25);
  other.save_checkpoint(path("good"), /*with_replay=*/true);
  const auto replay = path("good") + "/" + kCheckpointReplayFile;
  const auto size = fs::file_size(replay);
  overwrite_middle(replay, 512);
  ASSERT_EQ(fs::file_size(replay), size);
  expect_refused(path("good"), "replay.pt is corrupt");
  try {
    verify_checkpoint_files(path("good"));
    FAIL() << "verified a corrupt replay";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("replay.pt is corrupt"), std::string::npos) << e.what();
  }
}

TEST_F(CheckpointTest, KeepsThePreviousGenerationAndResumesFromItWhenTheNewestIsCorrupt) {
  Agent agent(toy_config(), toy_agent_spec(3));
  ToyTask task;
  train(agent, task, 25);
  agent.save_checkpoint(path("auto"), true, nullptr, /*keep_previous=*/true);
  EXPECT_FALSE(fs::exists(previous_generation(path("auto"))));  // nothing to keep yet
  const auto first = snapshot(agent);
  train(agent, task, 5);
  agent.save_checkpoint(path("auto"), true, nullptr, /*keep_previous=*/true);
  ASSERT_TRUE(fs::exists(previous_generation(path("auto")) + "/state.pt"));
  train(agent, task, 5);
  agent.save_checkpoint(path("auto"), true, nullptr, /*keep_previous=*/true);  // 3rd: 2 kept
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"auto", "auto.previous"}));
  std::string note;
  EXPECT_EQ(checkpoint_to_resume(path("auto"), &note), path("auto"));
  EXPECT_TRUE(note.empty()) << note;

  overwrite_middle(path("auto") + "/" + kCheckpointReplayFile, 64);
  EXPECT_EQ(checkpoint_to_resume(path("auto"), &note), previous_generation(path("auto")));
  EXPECT_NE(note.find("replay.pt is corrupt"), std::string::npos) << note;
  EXPECT_NE(note.find("auto.previous"), std::string::npos) << note;
  Agent resumed(toy_config(), toy_agent_spec(3));
  resumed.load_checkpoint(checkpoint_to_resume(path("auto")));
  EXPECT_EQ(resumed.progress().agent_steps, 30);  // the second save's

  // The next save after resuming from the fallback: the corrupt newest is dropped, not made
  // the fallback, so the good generation stays until a verified one replaces it.
  resumed.save_checkpoint(path("auto"), true, nullptr, /*keep_previous=*/true);
  Agent fallback(toy_config(), toy_agent_spec(3));
  fallback.load_checkpoint(previous_generation(path("auto")));
  EXPECT_EQ(fallback.progress().agent_steps, 30);
  EXPECT_TRUE(same(snapshot(fallback), snapshot(resumed)));
  overwrite_middle(path("auto") + "/" + kCheckpointReplayFile, 64);

  overwrite_middle(previous_generation(path("auto")) + "/state.pt", 64);
  try {
    checkpoint_to_resume(path("auto"));
    FAIL() << "both generations are corrupt";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("replay.pt is corrupt"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(same(first, snapshot(resumed)));
}

TEST(SaveArchiveTest, AWriteErrorIsOneCheckpointErrorNotAnAbort) {
  // /dev/full takes the open and fails every write with ENOSPC, as a full disk does; libtorch's
  // own file writer threw again from its destructor there and the process aborted.
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "skipped: this system has no /dev/full";
  torch::serialize::OutputArchive archive;
  archive.write("x", torch::ones({1 << 20}));
  try {
    save_archive(archive, "/dev/full");
    FAIL() << "a write to /dev/full succeeded";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '/dev/full'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists("/dev/full")) << "the device must not be removed as a partial file";
}

// A checkpoint written onto a filesystem that fills up mid-save (an 8 MB tmpfs): one
// CheckpointError, no temporary left, the previous checkpoint intact and still the one to resume
// from.
TEST_F(CheckpointTest, AFullDiskFailsTheSaveAndKeepsThePreviousCheckpoint) {
  const fs::path mount_point = dir_ / "small";
  fs::create_directories(mount_point);
  const std::string command =
      "mount -t tmpfs -o size=8m tmpfs '" + mount_point.string() + "' 2>/dev/null";
  if (std::system(command.c_str()) != 0) {
    GTEST_SKIP() << "skipped: cannot mount an 8 MB tmpfs here (needs root with mount rights)";
  }
  struct Unmount {
    fs::path at;
    ~Unmount() { (void)std::system(("umount '" + at.string() + "'").c_str()); }
  } unmount{mount_point};
  Config config = toy_config();
  apply_overrides(config, {"network.hidden_dim=256"});  // ~3 MB of state per checkpoint
  Agent agent(config, toy_agent_spec(3));
  ToyTask task;
  train(agent, task, 25);
  const auto dir = (mount_point / "auto").string();
  agent.save_checkpoint(dir, false, nullptr, true);  // fits
  const auto saved_steps = agent.progress().agent_steps;
  train(agent, task, 5);
  try {
    agent.save_checkpoint(
        dir, true,
        [](const std::string& tmp) {
          std::ofstream filler(tmp + "/filler.bin", std::ios::binary);
          const std::string block(1 << 20, 'x');
          for (int i = 0; i < 8 && filler; ++i) filler.write(block.data(), block.size());
        },
        true);
    FAIL() << "a save larger than the filesystem succeeded";
  } catch (const CheckpointError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("No space left on device"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(mount_point)) {
    names.push_back(entry.path().filename());
  }
  EXPECT_EQ(names, std::vector<std::string>{"auto"}) << "a temporary or a generation was left";
  Agent resumed(config, toy_agent_spec(3));
  resumed.load_checkpoint(checkpoint_to_resume(dir));
  EXPECT_EQ(resumed.progress().agent_steps, saved_steps);
  train(agent, task, 1);  // the agent goes on
}

TEST_F(BadCheckpointTest, OtherTask) {
  expect_refused(good_checkpoint(toy_config("walker_walk")), "its env.task is walker_walk");
}

TEST_F(BadCheckpointTest, OtherNetworkShape) {
  Config wide = toy_config();
  apply_overrides(wide, {"network.hidden_dim=48"});
  expect_refused(good_checkpoint(wide), "its network.hidden_dim is 48, this agent's 32");
}

TEST_F(BadCheckpointTest, OtherProSpecNetworks) {
  Config other = toy_config();
  apply_overrides(other, {"prospec.dynamics_hidden=64"});
  expect_refused(good_checkpoint(other), "its prospec.dynamics_hidden is 64");
}

TEST_F(CheckpointTest, KeysThatDoNotDefineTheStateMayDiffer) {
  Config other = toy_config();
  apply_overrides(other, {"sac.batch_size=8", "prospec.planner_candidates=5"});
  Agent saved(other, toy_agent_spec(3));
  ToyTask task;
  train(saved, task, 25);
  saved.save_checkpoint(path("c"), false);
  Agent agent(toy_config(), toy_agent_spec(3));
  agent.load_checkpoint(path("c"));
  EXPECT_TRUE(same(snapshot(agent), snapshot(saved)));
}

TEST_F(CheckpointTest, ExtraFilesAreWrittenIntoTheDirectoryBeforeItIsRenamed) {
  Agent agent(toy_config(), toy_agent_spec(3));
  ToyTask task;
  train(agent, task, 25);
  agent.save_checkpoint(path("c"), false, [&](const std::string& tmp) {
    EXPECT_NE(tmp, path("c"));
    EXPECT_TRUE(fs::exists(tmp + "/state.pt"));  // the state is written first
    std::ofstream(tmp + "/extra.txt") << "mine";
  });
  std::ifstream extra(path("c") + "/extra.txt");
  std::string text;
  extra >> text;
  EXPECT_EQ(text, "mine");

  // A failing writer leaves the previous checkpoint as it was and no temporary behind.
  train(agent, task, 5);
  EXPECT_THROW(agent.save_checkpoint(path("c"), false,
                                     [](const std::string&) { throw std::runtime_error("full"); }),
               std::runtime_error);
  EXPECT_TRUE(fs::exists(path("c") + "/extra.txt"));
  EXPECT_EQ(read_checkpoint_config(path("c")).system.seed, 7u);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename(), "c") << "temporary left behind";
  }
  Agent reloaded(toy_config(), toy_agent_spec(3));
  reloaded.load_checkpoint(path("c"));
  EXPECT_EQ(reloaded.progress().agent_steps, 25);
}

// The module reader checks every tensor before it copies any.
TEST(ModuleReaderTest, RefusesOtherShapesAndMissingTensorsLeavingTheModuleUnchanged) {
  torch::nn::Sequential saved(torch::nn::Linear(4, 3), torch::nn::ReLU(), torch::nn::Linear(3, 2));
  torch::nn::Sequential other(torch::nn::Linear(4, 3), torch::nn::ReLU(), torch::nn::Linear(3, 5));
  torch::serialize::OutputArchive out;
  write_module(out, "net", *saved);
  std::stringstream bytes;
  out.save_to(bytes);
  torch::serialize::InputArchive in;
  in.load_from(bytes);

  std::vector<torch::Tensor> before;
  for (const auto& p : other->parameters()) before.push_back(p.detach().clone());
  try {
    read_module(in, "net", *other);
    FAIL() << "read a module of another shape";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("net.2.weight"), std::string::npos) << e.what();
  }
  const auto after = other->parameters();
  for (size_t i = 0; i < before.size(); ++i) EXPECT_TRUE(torch::equal(after[i], before[i])) << i;
  EXPECT_THROW(read_module(in, "nope", *other), CheckpointError);

  torch::nn::Sequential same_shape(torch::nn::Linear(4, 3), torch::nn::ReLU(),
                                   torch::nn::Linear(3, 2));
  read_module(in, "net", *same_shape);
  for (size_t i = 0; i < saved->parameters().size(); ++i) {
    EXPECT_TRUE(torch::equal(same_shape->parameters()[i], saved->parameters()[i])) << i;
  }
}

TEST_F(BadCheckpointTest, MissingStateFileInDirectory) {
  fs::create_directories(path("empty"));
  expect_refused(path("empty"), "state.pt is missing");
}

}  // namespace
}  // namespace prospec::core
