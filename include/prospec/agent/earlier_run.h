// A fresh start of the agent node in a run dir that holds an earlier run (train.launch's default
// run_dir is one per task, observation and seed, so relaunching without resume:=latest lands in
// it): the earlier run's eval.csv and training_stats.csv would be appended to and its autosave
// replaced at the first save, so the run dir is moved aside whole, first. No torch.
#pragma once

#include <chrono>
#include <filesystem>

namespace prospec::agent {

// Whether `run_dir` holds a run's files: its evaluations, its statistics or an autosave.
bool holds_earlier_run(const std::filesystem::path& run_dir);

// When `run_dir` holds a run, renames it to `<run_dir>.earlier-<UTC time of now>` (-2, -3, ...
// when that is taken) and returns the new path; else changes nothing and returns an empty path.
// Throws std::runtime_error (one line) when the rename fails: nothing was moved.
std::filesystem::path set_aside_earlier_run(const std::filesystem::path& run_dir,
                                            std::chrono::system_clock::time_point now);

}  // namespace prospec::agent
