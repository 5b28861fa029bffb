// Environment behaviour: determinism, rendering, resets, bad input, time limits, instability.
#include "prospec/sim/environment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>

#include "prospec/sim/task.h"
#include "prospec/task_table.h"

namespace prospec::sim {
namespace {

// The registry makes every task of the one table (task_table.h), each under its own name and
// with the table's action repeat (the simulator node's default: walker_stand and walker_run
// repeat 4, as their configs say, where the walker class once said 2 for all three).
TEST(TaskRegistry, MakesEveryListedTaskUnderItsName) {
  ASSERT_EQ(task_names().size(), kTasks.size());
  for (const auto& entry : kTasks) {
    const std::string name(entry.name);
    const auto task = make_task(name);
    ASSERT_NE(task, nullptr) << name;
    EXPECT_EQ(task->name(), name);
    EXPECT_EQ(task->default_action_repeat(), entry.action_repeat) << name;
    EnvironmentOptions options;
    options.task = name;
    options.render = false;
    EXPECT_EQ(Environment(options).spec().action_repeat, entry.action_repeat) << name;
  }
  EXPECT_THROW(make_task("finger_turn_hard"), std::invalid_argument);
}

EnvironmentOptions state_only(const std::string& task) {
  EnvironmentOptions o;
  o.task = task;
  o.render = false;
  return o;
}

std::vector<double> random_action(std::mt19937& rng, int dim) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> a(dim);
  for (auto& v : a) v = u(rng);
  return a;
}

TEST(Environment, SpecOfEachTask) {
  // Table 14's repeats: 2 for walker_walk, 4 for walker_run (and walker_stand).
  Environment walker(state_only("walker_walk"));
  EXPECT_EQ(walker.spec().state_dim, 24);
  EXPECT_EQ(walker.spec().action_dim, 6);
  EXPECT_EQ(walker.spec().action_repeat, 2);
  EXPECT_DOUBLE_EQ(walker.spec().control_timestep, 0.05);
  EXPECT_EQ(walker.spec().episode_length, 500);
  EXPECT_EQ(walker.spec().image_width, 0);
  EXPECT_EQ(walker.spec().body_names.size(), 7u);
  Environment cartpole(state_only("cartpole_swingup"));
  EXPECT_EQ(cartpole.spec().state_dim, 5);
  EXPECT_EQ(cartpole.spec().action_dim, 1);
  EXPECT_EQ(cartpole.spec().action_repeat, 8);
  EXPECT_DOUBLE_EQ(cartpole.spec().control_timestep, 0.08);
  EXPECT_EQ(cartpole.spec().episode_length, 125);
  // DMC's control timesteps (finger and cup .02 s, reacher and cheetah one model timestep:
  // .02 s and .01 s) times the PlaNet / CURL action repeats; 1000 env steps an episode.
  struct Expected {
    const char* task;
    int state_dim, action_dim, repeat;
    double control_timestep;
    int episode_length;
  };
  for (const Expected& x :
       {Expected{"walker_run", 24, 6, 4, 0.1, 250}, Expected{"walker_stand", 24, 6, 4, 0.1, 250},
        Expected{"finger_spin", 9, 2, 2, 0.04, 500}, Expected{"reacher_easy", 6, 2, 4, 0.08, 250},
        Expected{"cheetah_run", 17, 6, 4, 0.04, 250},
        Expected{"ball_in_cup_catch", 8, 2, 4, 0.08, 250}}) {
    Environment env(state_only(x.task));
    EXPECT_EQ(env.spec().state_dim, x.state_dim) << x.task;
    EXPECT_EQ(env.spec().action_dim, x.action_dim) << x.task;
    EXPECT_EQ(env.spec().action_repeat, x.repeat) << x.task;
    EXPECT_NEAR(env.spec().control_timestep, x.control_timestep, 1e-12) << x.task;
    EXPECT_EQ(env.spec().episode_length, x.episode_length) << x.task;
  }
}

TEST(Environment, BadOptionsThrow) {
  EXPECT_THROW(Environment(state_only("walker_fly")), std::invalid_argument);
  auto o = state_only("walker_walk");
  o.action_repeat = -1;
  EXPECT_THROW(Environment{o}, std::invalid_argument);
  o = state_only("walker_walk");
  o.model_dir = "/nonexistent";
  EXPECT_THROW(Environment{o}, std::invalid_argument);
  o = EnvironmentOptions{};
  o.camera = 7;
  EXPECT_THROW(Environment{o}, std::invalid_argument);
  o = EnvironmentOptions{};
  o.image_width = 0;
  EXPECT_THROW(Environment{o}, std::invalid_argument);
}

TEST(Environment, SameSeedSameActionsSameEverything) {
  EnvironmentOptions o;
  o.image_width = o.image_height = 48;
  o.seed = 7;
  Environment a(o), b(o);
  std::mt19937 rng_a(3), rng_b(3);
  TimeStep ta = a.reset(), tb = b.reset();
  EXPECT_EQ(ta.state, tb.state);
  EXPECT_EQ(ta.image, tb.image);
  for (int i = 0; i < 40; ++i) {
    ta = a.step(random_action(rng_a, 6));
    tb = b.step(random_action(rng_b, 6));
    ASSERT_EQ(ta.reward, tb.reward) << i;
    ASSERT_EQ(ta.state, tb.state) << i;
    ASSERT_EQ(ta.image, tb.image) << i;
    ASSERT_EQ(ta.body_positions, tb.body_positions) << i;
  }
  // A reseeded reset repeats the episode start; another seed gives another start.
  EXPECT_EQ(a.reset(11).state, b.reset(11).state);
  EXPECT_NE(a.reset(12).state, b.reset(13).state);
}

// Each pixel's channel sum minus the median of its row (84 wide images, one row).
std::vector<int> offsets_from_row_median(const std::vector<uint8_t>& image, int w, int y) {
  std::vector<int> row(w);
  for (int x = 0; x < w; ++x)
    row[x] = image[(y * w + x) * 3] + image[(y * w + x) * 3 + 1] + image[(y * w + x) * 3 + 2];
  std::vector<int> sorted = row;
  std::nth_element(sorted.begin(), sorted.begin() + w / 2, sorted.end());
  for (int& v : row) v -= sorted[w / 2];
  return row;
}

// The share of pixels in rows y0..y1-1 more than 12 (4 levels a channel) off their row's
// median: the gradient sky is flat along a row except for isolated stars, the checker floor is
// not.
double share_off_row_median(const std::vector<uint8_t>& image, int w, int y0, int y1) {
  int off = 0;
  for (int y = y0; y < y1; ++y)
    for (int v : offsets_from_row_median(image, w, y)) off += std::abs(v) > 12;
  return static_cast<double>(off) / (w * (y1 - y0));
}

TEST(Environment, ImageIsNonBlankAndUpright) {
  // Cartpole's fixed camera looks level at the rails: sky above, checker floor below.
  EnvironmentOptions o;
  o.task = "cartpole_swingup";
  Environment env(o);
  const TimeStep ts = env.reset(0);
  const int w = 84, h = 84;
  ASSERT_EQ(ts.image.size(), static_cast<size_t>(w * h * 3));
  auto px = [&](int x, int y, int c) { return static_cast<int>(ts.image[(y * w + x) * 3 + c]); };
  const double top = share_off_row_median(ts.image, w, 0, 8);
  const double bottom = share_off_row_median(ts.image, w, h - 8, h);
  std::cout << "share of pixels off their row's median: top " << top << " bottom " << bottom
            << "\n";
  EXPECT_LT(top, 0.25) << "top rows should be sky (flat along a row but for stars)";
  EXPECT_GT(bottom, 0.5) << "bottom rows should be the checker floor";
  // The sky's gradient gets brighter upwards (rgb1 .4 .6 .8 at the zenith).
  EXPECT_GT(px(42, 0, 2), px(42, 30, 2));

  // Walker: non-blank, with the orange body somewhere in the picture.
  EnvironmentOptions wo;
  Environment walker(wo);
  const TimeStep wt = walker.reset(0);
  int orange = 0;
  for (size_t i = 0; i < wt.image.size(); i += 3)
    orange += wt.image[i] > wt.image[i + 2] + 40;  // red well above blue
  EXPECT_GT(orange, 50);
}

// DMC's skybox has random white marks (mark="random" markrgb="1 1 1"): at 84x84 they are
// isolated pixels brighter than the gradient around them. Without them (the plain gradient)
// no sky pixel is more than 3 off its row's median in channel sum; the texture comes from
// MuJoCo's compiler, so the stars are the same in every render and every Environment.
TEST(Environment, SkyHasDmcStarsDeterministically) {
  EnvironmentOptions o;
  o.task = "cartpole_swingup";
  Environment a(o), b(o);
  const std::vector<uint8_t> first = a.reset(0).image;
  const int w = 84, sky_rows = 30;  // the rails are at row ~40
  std::vector<int> star_columns;
  int stars = 0;
  for (int y = 0; y < sky_rows; ++y) {
    const std::vector<int> offsets = offsets_from_row_median(first, w, y);
    for (int x = 0; x < w; ++x)
      if (offsets[x] > 12) {
        ++stars;
        star_columns.push_back(x);
      }
  }
  std::sort(star_columns.begin(), star_columns.end());
  const auto distinct =
      std::unique(star_columns.begin(), star_columns.end()) - star_columns.begin();
  std::cout << "star pixels in the sky: " << stars << " in " << distinct << " columns\n";
  EXPECT_GE(stars, 20);
  EXPECT_GE(distinct, 10) << "stars should be scattered, not one streak";
  EXPECT_EQ(a.render(), first);        // the same state renders the same stars
  EXPECT_EQ(b.reset(0).image, first);  // and so does another Environment (another model load)
}

TEST(Environment, ResetDistributionsInRange) {
  Environment walker(state_only("walker_walk"));
  const double deg = M_PI / 180;
  const double lo[] = {-20 * deg, -150 * deg, -45 * deg}, hi[] = {100 * deg, 0, 45 * deg};
  double rooty_min = 10, rooty_max = -10;
  for (int i = 0; i < 200; ++i) {
    walker.reset();
    const auto s = walker.physics_state();
    EXPECT_EQ(s[0], 0);  // rootz, rootx untouched
    EXPECT_EQ(s[1], 0);
    rooty_min = std::min(rooty_min, s[2]);
    rooty_max = std::max(rooty_max, s[2]);
    EXPECT_GE(s[2], -M_PI);
    EXPECT_LE(s[2], M_PI);
    for (int j = 0; j < 6; ++j) {
      EXPECT_GE(s[3 + j], lo[j % 3]);
      EXPECT_LE(s[3 + j], hi[j % 3]);
    }
    for (int v = 9; v < 18; ++v) EXPECT_EQ(s[v], 0);
  }
  EXPECT_LT(rooty_min, -2.5);  // spread over the whole circle
  EXPECT_GT(rooty_max, 2.5);

  Environment cartpole(state_only("cartpole_swingup"));
  double mean_hinge = 0;
  for (int i = 0; i < 200; ++i) {
    cartpole.reset();
    const auto s = cartpole.physics_state();
    EXPECT_LT(std::abs(s[0]), 0.06);  // 6 sigma of 0.01 N(0, 1)
    EXPECT_LT(std::abs(s[1] - M_PI), 0.06);
    EXPECT_LT(std::abs(s[2]), 0.06);
    EXPECT_LT(std::abs(s[3]), 0.06);
    mean_hinge += s[1] / 200;
  }
  EXPECT_NEAR(mean_hinge, M_PI, 0.003);
}

TEST(Environment, BadActionsThrowAndChangeNothing) {
  Environment env(state_only("walker_walk"));
  EXPECT_THROW(env.step(std::vector<double>(6, 0)), std::logic_error);  // before reset
  env.reset(1);
  const auto before = env.physics_state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(env.step(std::vector<double>(5, 0)), std::invalid_argument);
  EXPECT_THROW(env.step(std::vector<double>(7, 0)), std::invalid_argument);
  EXPECT_THROW(env.step({0, 0, nan, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(env.step({0, 0, 0, 0, -inf, 0}), std::invalid_argument);
  EXPECT_EQ(env.physics_state(), before);
  const TimeStep ts = env.step(std::vector<double>(6, 0));
  EXPECT_EQ(ts.step, 1);  // the refused actions did not count
  EXPECT_DOUBLE_EQ(ts.sim_time, 0.05);
}

TEST(Environment, OutOfRangeActionsAreClipped) {
  Environment a(state_only("walker_walk")), b(state_only("walker_walk"));
  a.reset(2);
  b.reset(2);
  const TimeStep ta = a.step({5, -3, 1, 1, -1, 0.5});
  EXPECT_TRUE(a.last_action_clipped());
  const TimeStep tb = b.step({1, -1, 1, 1, -1, 0.5});
  EXPECT_FALSE(b.last_action_clipped());
  EXPECT_EQ(ta.state, tb.state);
  EXPECT_EQ(ta.reward, tb.reward);
}

TEST(Environment, TimeLimitIsLastButNotTerminal) {
  Environment env(state_only("cartpole_swingup"));
  TimeStep ts = env.reset(0);
  EXPECT_TRUE(ts.first);
  EXPECT_EQ(ts.step, 0);
  double reward_sum = 0;
  for (int i = 1; i <= 125; ++i) {
    ts = env.step({0.5});
    reward_sum += ts.reward;
    EXPECT_FALSE(ts.first);
    EXPECT_EQ(ts.step, i);
    EXPECT_EQ(ts.last, i == 125);
    EXPECT_FALSE(ts.terminal);
    EXPECT_EQ(ts.discount, 1.0);
    EXPECT_LE(ts.reward, 8.0);  // summed over the action repeat of 8, each <= 1
  }
  EXPECT_GT(reward_sum, 0);
  EXPECT_NEAR(ts.sim_time, 10.0, 1e-9);  // 125 * 8 * 0.01 s
  EXPECT_THROW(env.step({0}), std::logic_error);
  // Sim time keeps going across the reset (a reset takes one physics step).
  ts = env.reset();
  EXPECT_EQ(ts.episode, 1);
  EXPECT_NEAR(ts.sim_time, 10.01, 1e-9);
  ts = env.step({0});
  EXPECT_NEAR(ts.sim_time, 10.09, 1e-9);
}

TEST(Environment, InstabilityEndsTheEpisodeAndIsCounted) {
  Environment env(state_only("walker_walk"));
  env.reset(0);
  env.step(std::vector<double>(6, 0));
  auto s = env.physics_state();
  for (size_t i = 9; i < s.size(); ++i) s[i] = 1e30;  // absurd joint velocities
  env.set_physics_state(s);
  const TimeStep ts = env.step(std::vector<double>(6, 0));
  EXPECT_TRUE(ts.unstable);
  EXPECT_TRUE(ts.last);
  EXPECT_FALSE(ts.terminal);
  EXPECT_EQ(env.instability_count(), 1u);
  for (float v : ts.state) EXPECT_TRUE(std::isfinite(v));
  EXPECT_THROW(env.step(std::vector<double>(6, 0)), std::logic_error);
  EXPECT_FALSE(env.reset().unstable);
  EXPECT_FALSE(env.step(std::vector<double>(6, 0)).unstable);
  EXPECT_EQ(env.instability_count(), 1u);
}

TEST(Environment, BodyPosesAndJoints) {
  Environment env(state_only("walker_walk"));
  env.reset(0);
  env.set_physics_state(std::vector<double>(18, 0.0));
  const auto poses = env.body_poses();
  ASSERT_EQ(poses.size(), 7u);
  EXPECT_EQ(poses[0].name, "torso");
  EXPECT_NEAR(poses[0].position[2], 1.3, 1e-9);
  EXPECT_NEAR(poses[0].quaternion[0], 1.0, 1e-9);
  const auto joints = env.joint_readings();
  ASSERT_EQ(joints.size(), 9u);
  EXPECT_EQ(joints[3].name, "right_hip");
  EXPECT_THROW(env.set_physics_state({1, 2}), std::invalid_argument);
  // The side camera tracks the walker from y = -2, pitched by euler (60 0 0) degrees.
  const BodyPose camera = env.camera_pose();
  EXPECT_EQ(camera.name, "side");
  EXPECT_NEAR(camera.position[1], -2.0, 1e-6);
  EXPECT_NEAR(camera.quaternion[0], std::cos(M_PI / 6), 1e-6);  // 60 deg about x
  EXPECT_NEAR(camera.quaternion[1], std::sin(M_PI / 6), 1e-6);
}

}  // namespace
}  // namespace prospec::sim
