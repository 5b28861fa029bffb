// earlier_run: a fresh start of the node moves a run dir that holds a run aside whole, and
// leaves one that does not (an empty or unrelated directory) where it is.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "prospec/agent/earlier_run.h"

namespace prospec::agent {
namespace {
namespace fs = std::filesystem;

fs::path fresh_root(const std::string& name) {
  auto root = fs::temp_directory_path() / ("prospec_earlier_run_" + name);
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// 2026-12-25 01:02:03 UTC.
const auto kNow = std::chrono::system_clock::from_time_t(1798160523);

TEST(EarlierRun, ARunDirWithARunMovesAsideWholeUnderTheUtcTime) {
  const auto root = fresh_root("moves");
  const auto run = root / "cartpole_swingup_pixels_seed1";
  write(run / "eval.csv", "env_steps,mean_return\n0,12.5\n");
  write(run / "autosave" / "state.pt", "weights");
  write(run / "notes.txt", "the user's own file");
  const auto moved = set_aside_earlier_run(run, kNow);
  EXPECT_EQ(moved, root / "cartpole_swingup_pixels_seed1.earlier-20261225T010203Z");
  EXPECT_FALSE(fs::exists(run)) << "the fresh run gets an empty run dir";
  EXPECT_EQ(read(moved / "eval.csv"), "env_steps,mean_return\n0,12.5\n");
  EXPECT_EQ(read(moved / "autosave" / "state.pt"), "weights");
  EXPECT_EQ(read(moved / "notes.txt"), "the user's own file");
}

TEST(EarlierRun, EachOfARunsFilesMarksOneAndATakenNameGetsANumber) {
  const auto root = fresh_root("marks");
  for (const std::string file :
       {"eval.csv", "training_stats.csv", "autosave/state.pt", "autosave.previous/state.pt"}) {
    const auto run = root / "run";
    write(run / file, "x");
    EXPECT_TRUE(holds_earlier_run(run)) << file;
    EXPECT_FALSE(set_aside_earlier_run(run, kNow).empty()) << file;
  }
  // Four moves in the same second: the name, then -2, -3, -4.
  EXPECT_TRUE(fs::exists(root / "run.earlier-20261225T010203Z" / "eval.csv"));
  EXPECT_TRUE(fs::exists(root / "run.earlier-20261225T010203Z-2" / "training_stats.csv"));
  EXPECT_TRUE(fs::exists(root / "run.earlier-20261225T010203Z-3" / "autosave" / "state.pt"));
  EXPECT_TRUE(fs::exists(root / "run.earlier-20261225T010203Z-4" / "autosave.previous"));
}

TEST(EarlierRun, NoRunMeansNothingMoves) {
  const auto root = fresh_root("stays");
  EXPECT_TRUE(set_aside_earlier_run(root / "absent", kNow).empty());
  const auto other = root / "home";
  write(other / "notes.txt", "not a run");
  write(other / "autosave" / "readme", "an autosave folder without weights");
  EXPECT_FALSE(holds_earlier_run(other));
  EXPECT_TRUE(set_aside_earlier_run(other, kNow).empty());
  EXPECT_EQ(read(other / "notes.txt"), "not a run");
  // A trailing slash names the same directory, not a child of it.
  const auto run = root / "run";
  write(run / "eval.csv", "x");
  EXPECT_EQ(set_aside_earlier_run(run.string() + "/", kNow), root / "run.earlier-20261225T010203Z");
}

}  // namespace
}  // namespace prospec::agent
