// run_dir_lock: a second run into a live run's directory is refused in one line naming the
// holder; the lock dies with its holder however it ends (SIGKILL included).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include "prospec/agent/run_dir_lock.h"

namespace prospec::agent {
namespace {
namespace fs = std::filesystem;

fs::path fresh_root(const std::string& name) {
  auto root = fs::temp_directory_path() / ("prospec_run_dir_lock_" + name);
  fs::remove_all(root);
  return root;
}

std::string refusal(const fs::path& run_dir) {
  try {
    RunDirLock second(run_dir);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(RunDirLock, TheLockSitsBesideTheRunDir) {
  EXPECT_EQ(RunDirLock::lock_path("runs/a"), fs::path("runs/a.lock"));
  EXPECT_EQ(RunDirLock::lock_path("runs/a/"), fs::path("runs/a.lock"));
  EXPECT_EQ(RunDirLock::lock_path("runs/./a"), fs::path("runs/a.lock"));
}

TEST(RunDirLock, ASecondRunIsRefusedNamingTheHolderUntilTheFirstEnds) {
  const auto run = fresh_root("second") / "deep" / "run";
  {
    RunDirLock first(run);
    EXPECT_TRUE(fs::exists(RunDirLock::lock_path(run)));
    const auto text = refusal(run);
    EXPECT_NE(text.find("in use by a live run"), std::string::npos) << text;
    EXPECT_NE(text.find("pid " + std::to_string(getpid())), std::string::npos) << text;
    EXPECT_EQ(text.find('\n'), std::string::npos) << "one line: " << text;
    EXPECT_FALSE(fs::exists(run)) << "the refusal creates nothing";
  }
  EXPECT_EQ(refusal(run), "") << "free once the first has ended";
}

TEST(RunDirLock, AKilledHoldersLockIsFree) {
  const auto run = fresh_root("killed") / "run";
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunDirLock held(run);
    char byte = 1;
    [[maybe_unused]] auto n = write(ready[1], &byte, 1);
    for (;;) pause();
  }
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1);
  const auto text = refusal(run);
  EXPECT_NE(text.find("pid " + std::to_string(child)), std::string::npos) << text;
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_EQ(refusal(run), "") << "a SIGKILLed holder leaves no lock behind";
  close(ready[0]);
  close(ready[1]);
}

}  // namespace
}  // namespace prospec::agent
