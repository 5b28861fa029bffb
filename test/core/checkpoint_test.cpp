// Checkpoints: round trip, exact resume, extra files, the shape-checked module reader, and every
// bad checkpoint refused with the agent untouched.
#include <gtest/gtest.h>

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
  expect_refused(dir, "truncated or corrupt");
}

TEST_F(BadCheckpointTest, RandomBytes) {
  const auto dir = good_checkpoint();
  std::mt19937 rng(1);
  std::ofstream out(dir + "/state.pt", std::ios::binary | std::ios::trunc);
  for (int i = 0; i < 100000; ++i) out.put(static_cast<char>(rng() & 0xff));
  out.close();
  expect_refused(dir, "truncated or corrupt");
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
