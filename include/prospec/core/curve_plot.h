// A run's learning curve as a PNG beside its eval.csv, drawn by gnuplot (a separate process, so
// the caller never waits for a drawing: evaluations are minutes apart, a drawing ~0.1 s). Writes
// the gnuplot script next to the picture (`gnuplot eval.gp` redraws it by hand). Without gnuplot
// on PATH it draws nothing and says so once. No torch.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <thread>

namespace prospec::core {

class CurvePlot {
 public:
  // `csv`: eval.csv (EvaluationLog's columns); `png`: the picture; `planner_curve`: also the
  // planner-acting return (a run with the planner enabled); `env_steps_max`: the x axis' end
  // (the run's budget, so the picture also shows how far the run has come).
  CurvePlot(std::filesystem::path csv, std::filesystem::path png, std::string title,
            bool planner_curve, int64_t env_steps_max);
  ~CurvePlot();
  CurvePlot(const CurvePlot&) = delete;
  CurvePlot& operator=(const CurvePlot&) = delete;

  // Redraws the picture from the CSV as it is now (after the previous drawing has finished).
  // False when nothing was started (no gnuplot, or the script could not be written).
  bool draw();
  // Waits for the drawing in progress, if any; the picture is then complete (or unchanged).
  void wait();
  // Removes the picture (no rows left to draw).
  void erase();
  // Whether gnuplot is on PATH.
  static bool available();

 private:
  std::filesystem::path csv_, png_, script_;
  std::string title_;
  bool planner_curve_;
  int64_t env_steps_max_;
  std::thread drawing_;
};

}  // namespace prospec::core
