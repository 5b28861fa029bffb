// EvaluationLog (eval.csv of prospec_train and the ROS agent, its rewind on a resume) and
// ReturnSummary; CurvePlot's tests are in curve_plot_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "prospec/core/evaluation_log.h"

namespace prospec::core {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("prospec_evaluation_log_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

Config no_plot() {
  Config c;
  c.train.plot_eval_curve = false;
  return c;
}

EvaluationRow row_at(int64_t env_steps, double policy_mean) {
  EvaluationRow r;
  r.env_steps = env_steps;
  r.episodes = 2;
  r.policy = ReturnSummary::of({policy_mean - 1, policy_mean + 1});
  r.planner = ReturnSummary::of({policy_mean + 10, policy_mean + 10});
  r.protocol = r.policy;
  return r;
}

TEST(ReturnSummary, MeanSpreadAndRangeOfTheEpisodes) {
  const auto s = ReturnSummary::of({1, 2, 3, 6});
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(14.0 / 4));  // (4 + 1 + 0 + 9) / n
  EXPECT_DOUBLE_EQ(s.lo, 1);
  EXPECT_DOUBLE_EQ(s.hi, 6);
  const auto none = ReturnSummary::of({});
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.sd) && std::isnan(none.lo) &&
              std::isnan(none.hi));
}

TEST(EvaluationLog, OneRowPerEvaluationUnderOneHeader) {
  const auto dir = fresh_dir("rows");
  {
    EvaluationLog log(dir, no_plot());
    log.append(row_at(0, 100));
  }
  {
    EvaluationLog again(dir, no_plot());  // appends, no second header
    again.append(row_at(5000, 200));
  }
  const auto l = lines(dir / "eval.csv");
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0],
            "env_steps,mean_return,std_return,min_return,max_return,episodes,"
            "policy_mean_return,policy_std_return,planner_mean_return,planner_std_return");
  EXPECT_EQ(l[1], "0,100,1,99,101,2,100,1,110,0");
  EXPECT_EQ(l[2], "5000,200,1,199,201,2,200,1,210,0");
  EXPECT_FALSE(fs::exists(dir / "eval.png"));  // train.plot_eval_curve false
}

TEST(EvaluationLog, RewindDropsWhatCameAfterTheCheckpoint) {
  const auto dir = fresh_dir("rewind");
  EvaluationLog log(dir, no_plot());
  for (int64_t steps : {0, 5000, 10000, 15000}) log.append(row_at(steps, steps / 100.0));
  // Back to 9999 env steps: the evaluations at 10000 and later go.
  EXPECT_EQ(log.rewind(9999), 2);
  log.append(row_at(10000, 7));
  auto l = lines(dir / "eval.csv");
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[1].substr(0, 2), "0,");
  EXPECT_EQ(l[2].substr(0, 5), "5000,");
  EXPECT_EQ(l[3].substr(0, 8), "10000,7,");
  EXPECT_EQ(log.rewind(10000), 3);  // the row at exactly 10000 stays
  EXPECT_EQ(log.rewind(-1), 0);
  EXPECT_EQ(lines(dir / "eval.csv").size(), 1u);  // the header stays
}

// A resumed run's last evaluation is the last row kept, read back from eval.csv (a fresh log
// of the same directory, as after a restart), each mode's mean and the protocol's figures.
TEST(EvaluationLog, TheLastRowKeptIsReadBackOnARewind) {
  const auto dir = fresh_dir("last_row");
  {
    EvaluationLog log(dir, no_plot());
    EXPECT_FALSE(log.last_row());
    for (int64_t steps : {0, 5000, 10000}) log.append(row_at(steps, steps / 100.0));
    ASSERT_TRUE(log.last_row());
    EXPECT_EQ(log.last_row()->env_steps, 10000);
  }
  EvaluationLog resumed(dir, no_plot());
  EXPECT_FALSE(resumed.last_row()) << "nothing is known before the rewind says where the run is";
  resumed.rewind(9999);
  const auto last = resumed.last_row();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->env_steps, 5000);
  EXPECT_EQ(last->episodes, 2);
  EXPECT_DOUBLE_EQ(last->protocol.mean, 50);
  EXPECT_DOUBLE_EQ(last->protocol.lo, 49);
  EXPECT_DOUBLE_EQ(last->protocol.hi, 51);
  EXPECT_DOUBLE_EQ(last->policy.mean, 50);
  EXPECT_DOUBLE_EQ(last->planner.mean, 60);
  EXPECT_EQ(resumed.last_env_steps(), 5000);
  resumed.rewind(-1);
  EXPECT_FALSE(resumed.last_row());
  EXPECT_FALSE(resumed.last_env_steps());
}

TEST(EvaluationLog, AnUnwritableDirectoryIsAClearError) {
  const auto dir = fresh_dir("unwritable") / "missing" / "deeper";
  try {
    EvaluationLog log(dir, no_plot());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "eval.csv").string()), std::string::npos)
        << e.what();
  }
}

TEST(EvaluationLog, TheCurveFollowsTheRows) {
  if (!CurvePlot::available()) GTEST_SKIP() << "gnuplot is not installed";
  const auto dir = fresh_dir("curve");
  Config c;
  c.env.task = "cartpole_swingup";
  {
    EvaluationLog log(dir, c);
    log.append(row_at(0, 100));
    log.append(row_at(5000, 300));
  }  // the destructor waits for the drawing
  ASSERT_TRUE(fs::exists(dir / "eval.png"));
  EXPECT_GT(fs::file_size(dir / "eval.png"), 1000u);
  std::ifstream script(dir / "eval.gp");
  std::stringstream text;
  text << script.rdbuf();
  EXPECT_NE(text.str().find("cartpole_swingup (pixels), seed 1"), std::string::npos);
  EXPECT_NE(text.str().find("planner acting"), std::string::npos);  // the planner is on
  {
    EvaluationLog log(dir, c);
    log.rewind(-1);  // nothing left to draw: no stale picture
  }
  EXPECT_FALSE(fs::exists(dir / "eval.png"));
}

}  // namespace
}  // namespace prospec::core
