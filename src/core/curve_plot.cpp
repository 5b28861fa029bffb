#include "prospec/core/curve_plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

extern char** environ;

namespace prospec::core {
namespace {

// gnuplot's single-quoted string: a quote inside is written twice, nothing else is special.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string script_text(const std::filesystem::path& csv, const std::filesystem::path& tmp_png,
                        const std::string& title, bool planner_curve, int64_t env_steps_max) {
  std::ostringstream s;
  // Columns of eval.csv (EvaluationLog): 1 env_steps, 7 policy_mean_return, 9 planner_mean_return.
  s << "set terminal pngcairo noenhanced size 900,560\n"
    << "set output " << quoted(tmp_png.string()) << "\n"
    << "set datafile separator ','\n"
    << "set title " << quoted(title) << "\n"
    << "set xlabel 'env steps'\nset ylabel 'evaluation return'\n"
    // The run's length, or further when the last evaluation falls past it (a run ends at the
    // episode boundary after train.total_env_steps, and its final evaluation comes then). Set
    // from the data's own maximum (stats), not by autoscale: autoscale warns on the terminal
    // ("empty x range") while there is one evaluation, at 0 env steps.
    << "stats " << quoted(csv.string()) << " using 1 skip 1 nooutput\n"
    << "set xrange [0:(STATS_max > " << std::max<int64_t>(env_steps_max, 1)
    << " ? STATS_max : " << std::max<int64_t>(env_steps_max, 1) << ")]\n"
    << "set yrange [0:1000]\nset grid\nset key left top\n"
    << "plot " << quoted(csv.string())
    << " using 1:7 skip 1 with linespoints lw 2 pt 7 title 'policy mean (the paper''s protocol)'";
  if (planner_curve) s << ", '' using 1:9 skip 1 with linespoints lw 2 pt 7 title 'planner acting'";
  s << "\n";
  return s.str();
}

}  // namespace

CurvePlot::CurvePlot(std::filesystem::path csv, std::filesystem::path png, std::string title,
                     bool planner_curve, int64_t env_steps_max)
    : csv_(std::move(csv)),
      png_(std::move(png)),
      script_(std::filesystem::path(png_).replace_extension(".gp")),
      title_(std::move(title)),
      planner_curve_(planner_curve),
      env_steps_max_(env_steps_max) {}

CurvePlot::~CurvePlot() { wait(); }

bool CurvePlot::available() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && ::access((std::filesystem::path(dir) / "gnuplot").c_str(), X_OK) == 0)
      return true;
  }
  return false;
}

void CurvePlot::wait() {
  if (drawing_.joinable()) drawing_.join();
}

void CurvePlot::erase() {
  wait();
  std::error_code ignored;
  std::filesystem::remove(png_, ignored);
}

bool CurvePlot::draw() {
  wait();
  static const bool have_gnuplot = [] {
    const bool found = available();
    if (!found)
      std::fprintf(stderr,
                   "prospec: gnuplot is not installed: no eval.png (eval.csv has it all)\n");
    return found;
  }();
  if (!have_gnuplot) return false;
  // gnuplot draws into a temporary file, renamed once complete: a reader never sees half a PNG.
  const std::filesystem::path tmp = png_.string() + ".tmp";
  {
    std::ofstream script(script_, std::ios::trunc);
    script << script_text(csv_, tmp, title_, planner_curve_, env_steps_max_);
    if (!script) {
      std::fprintf(stderr, "prospec: cannot write %s: no eval.png this time\n", script_.c_str());
      return false;
    }
  }
  drawing_ = std::thread([script = script_.string(), tmp, png = png_] {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    char arg0[] = "gnuplot";
    std::string arg1 = script;
    char* argv[] = {arg0, arg1.data(), nullptr};
    pid_t pid = 0;
    const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    if (spawned != 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "prospec: gnuplot could not draw %s (%s): eval.csv is unaffected\n",
                   png.c_str(), spawned != 0 ? std::strerror(spawned) : "it failed");
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      return;
    }
    std::error_code error;
    std::filesystem::rename(tmp, png, error);
    if (error)
      std::fprintf(stderr, "prospec: cannot move %s into place: %s\n", tmp.c_str(),
                   error.message().c_str());
  });
  return true;
}

}  // namespace prospec::core
