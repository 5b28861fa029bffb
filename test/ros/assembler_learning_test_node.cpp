// The robot path learns: robot_example.launch (mujoco_sim free-running on its standard topics,
// the observation assembler, the agent in async mode) on cartpole_swingup from state. The
// yardstick is measured in the same run: the returns of the episodes acted at random before
// learning starts (sac.initial_random_env_steps). Passes as soon as an evaluation (policy mean)
// beats them as test/core/learning_test.cpp asks of the headless agent: by 150 and threefold.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <vector>

#include "prospec/TrainingStats.h"
#include "ros_test_helpers.h"

namespace {

TEST(AssemblerLearningTest, TheAgentLearnsCartpoleThroughTheObservationAssembler) {
  ros::NodeHandle nh;
  double random_env_steps = 4000, seconds = 600;
  ros::param::get("~random_env_steps", random_env_steps);
  ros::param::get("~seconds", seconds);
  std::mutex mutex;
  std::vector<double> random_returns;
  uint32_t last_episode = 0;
  double best_eval = NAN, last_eval = NAN;
  uint64_t env_steps = 0;
  auto sub = nh.subscribe<prospec::TrainingStats>(
      "/prospec/training_stats", 100, [&](const prospec::TrainingStats::ConstPtr& s) {
        std::lock_guard<std::mutex> lock(mutex);
        env_steps = s->env_steps;
        // An episode that finished while every action was random.
        if (s->episode != last_episode && s->env_steps <= random_env_steps &&
            std::isfinite(s->episode_return) && s->episode > 0) {
          random_returns.push_back(s->episode_return);
        }
        last_episode = s->episode;
        if (std::isfinite(s->eval_return) && s->eval_return != last_eval) {
          last_eval = s->eval_return;
          std::printf("evaluation at %lu env steps: %.1f\n",
                      static_cast<unsigned long>(s->env_steps), last_eval);
          if (!(best_eval >= last_eval)) best_eval = last_eval;
        }
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  double random_mean = 0;
  const bool learned = prospec::test::wait_for(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        if (random_returns.empty() || !std::isfinite(best_eval)) return false;
        random_mean = 0;
        for (double r : random_returns) random_mean += r;
        random_mean /= static_cast<double>(random_returns.size());
        return best_eval > random_mean + 150 && best_eval > 3 * random_mean;
      },
      seconds, 0.5);
  std::lock_guard<std::mutex> lock(mutex);
  std::printf("random episodes %zu, mean %.1f; best evaluation %.1f at %lu env steps\n",
              random_returns.size(), random_mean, best_eval, static_cast<unsigned long>(env_steps));
  ASSERT_FALSE(random_returns.empty()) << "no episode finished in the random phase";
  EXPECT_TRUE(learned) << "best evaluation " << best_eval << " against random " << random_mean;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "assembler_learning_test");
  return RUN_ALL_TESTS();
}
