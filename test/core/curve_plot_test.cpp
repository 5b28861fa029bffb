// CurvePlot: gnuplot draws a PNG beside the CSV, complete or not at all.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "prospec/core/curve_plot.h"

namespace prospec::core {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("prospec_curve_plot_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string head(const fs::path& path, size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(n, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(n));
  return bytes.substr(0, static_cast<size_t>(in.gcount()));
}

void write_csv(const fs::path& path) {
  std::ofstream(path) << "env_steps,mean_return,std_return,min_return,max_return,episodes,"
                         "policy_mean_return,policy_std_return,planner_mean_return,"
                         "planner_std_return\n"
                         "0,50,1,49,51,2,50,1,nan,nan\n"
                         "5000,250,1,249,251,2,250,1,nan,nan\n";
}

TEST(CurvePlot, DrawsAPngBesideTheCsv) {
  if (!CurvePlot::available()) GTEST_SKIP() << "gnuplot is not installed";
  // A quote in the path and the title: gnuplot's strings must carry them.
  const auto dir = fresh_dir("it's here");
  write_csv(dir / "eval.csv");
  CurvePlot plot(dir / "eval.csv", dir / "eval.png", "walker's walk", /*planner_curve=*/false,
                 /*env_steps_max=*/10000);
  ASSERT_TRUE(plot.draw());
  plot.wait();
  EXPECT_EQ(head(dir / "eval.png", 8), "\x89PNG\r\n\x1a\n");
  EXPECT_FALSE(fs::exists(dir / "eval.png.tmp"));
  plot.erase();
  EXPECT_FALSE(fs::exists(dir / "eval.png"));
}

// A run's first plot has one point, the evaluation at 0 env steps: drawn, and gnuplot says
// nothing on the terminal (it inherits the node's stderr).
TEST(CurvePlot, OneEvaluationDrawsWithoutAWordOnTheTerminal) {
  if (!CurvePlot::available()) GTEST_SKIP() << "gnuplot is not installed";
  const auto dir = fresh_dir("one_point");
  std::ofstream(dir / "eval.csv") << "env_steps,mean_return,std_return,min_return,max_return,"
                                     "episodes,policy_mean_return,policy_std_return,"
                                     "planner_mean_return,planner_std_return\n"
                                     "0,20.4,1,19,21,2,20.4,1,21.0,1\n";
  CurvePlot plot(dir / "eval.csv", dir / "eval.png", "first", /*planner_curve=*/true, 100000);
  testing::internal::CaptureStderr();
  const bool started = plot.draw();
  plot.wait();
  const auto said = testing::internal::GetCapturedStderr();
  ASSERT_TRUE(started);
  EXPECT_EQ(said, "");
  EXPECT_EQ(head(dir / "eval.png", 8), "\x89PNG\r\n\x1a\n");
}

TEST(CurvePlot, AFailedDrawingLeavesNoPicture) {
  if (!CurvePlot::available()) GTEST_SKIP() << "gnuplot is not installed";
  const auto dir = fresh_dir("no_csv");
  CurvePlot plot(dir / "missing.csv", dir / "eval.png", "nothing to draw", false, 1000);
  plot.draw();  // gnuplot starts and fails: it has no data
  plot.wait();
  EXPECT_FALSE(fs::exists(dir / "eval.png"));
  EXPECT_FALSE(fs::exists(dir / "eval.png.tmp"));
}

TEST(CurvePlot, AnUnwritableScriptDrawsNothing) {
  const auto dir = fresh_dir("gone") / "missing";
  CurvePlot plot(dir / "eval.csv", dir / "eval.png", "t", false, 1000);
  EXPECT_FALSE(plot.draw());
}

}  // namespace
}  // namespace prospec::core
