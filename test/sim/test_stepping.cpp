// Environment's trajectories against a reference stepped here, with the raw MuJoCo API, the
// way dm_control's Physics does it (dm_control/mujoco/engine.py, rl/control.py):
//   reset: mj_resetData, mj_forward without actuation, set the state, mj_forward without
//          actuation again (Physics.reset_context);
//   env step: ctrl = action, then per physics step mj_step2 + mj_step1 (Euler: each step
//          finishes with the position/velocity stage of the next one; RK4: mj_step + a final
//          mj_step1, as mj_step2 alone would integrate with Euler).
// Equality is bitwise: the constraint solver's warm start (qacc_warmstart) is part of the
// state, so any extra mj_forward in the Environment shows up here within a few hundred steps.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "prospec/sim/environment.h"
#include "prospec/sim/task.h"

namespace prospec::sim {
namespace {

class Reference {
 public:
  explicit Reference(const std::string& path) {
    char error[1000] = "";
    m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    if (m_) d_ = mj_makeData(m_);
  }
  ~Reference() {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }
  Reference(const Reference&) = delete;
  Reference& operator=(const Reference&) = delete;

  bool ok() const { return d_ != nullptr; }
  mjModel* model() { return m_; }
  mjData* data() { return d_; }

  void forward_without_actuation() {
    m_->opt.disableflags |= mjDSBL_ACTUATION;
    mj_forward(m_, d_);
    m_->opt.disableflags &= ~mjDSBL_ACTUATION;
  }

  // Physics.reset(): zeroed data at qpos0, forwarded without actuation.
  void reset() {
    mj_resetData(m_, d_);
    forward_without_actuation();
  }

  void reset_to(const std::vector<double>& qpos_qvel) {
    reset();
    for (int i = 0; i < m_->nq; ++i) d_->qpos[i] = qpos_qvel[i];
    for (int i = 0; i < m_->nv; ++i) d_->qvel[i] = qpos_qvel[m_->nq + i];
    forward_without_actuation();
  }

  void physics_steps(int n) {
    for (int i = 0; i < n; ++i) {
      if (m_->opt.integrator == mjINT_RK4) {
        mj_step(m_, d_);
      } else {
        mj_step2(m_, d_);
        mj_step1(m_, d_);
      }
    }
    if (m_->opt.integrator == mjINT_RK4) mj_step1(m_, d_);
  }

  void env_step(const std::vector<double>& action, int physics_steps_per_env_step) {
    for (int i = 0; i < m_->nu; ++i) d_->ctrl[i] = action[i];
    physics_steps(physics_steps_per_env_step);
  }

  double uniform(std::mt19937_64& rng, double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  double joint_lower(int j) const { return m_->jnt_range[2 * j]; }
  double joint_upper(int j) const { return m_->jnt_range[2 * j + 1]; }

  std::vector<double> state() const {
    std::vector<double> s(d_->qpos, d_->qpos + m_->nq);
    s.insert(s.end(), d_->qvel, d_->qvel + m_->nv);
    return s;
  }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

// A fixed, seed-independent action sequence inside the bounds [-1, 1]; `frequency` in radians
// per agent step.
std::vector<double> action_at(int step, int dim, double frequency) {
  std::vector<double> a(dim);
  for (int j = 0; j < dim; ++j) a[j] = std::sin(frequency * step + 1.3 * j) * 0.9;
  return a;
}

constexpr uint64_t kSeed = 5;

// How the reference starts the episode the Environment started with reset(kSeed): either from
// the Environment's state (tasks whose episode start only sets qpos / qvel once), or by
// redoing the task's initialize_episode from dm_control's facts with the same random stream
// (which also pins the order of the draws).
using ReferenceReset = std::function<void(Reference&, const std::vector<double>& env_state)>;

void from_env_state(Reference& ref, const std::vector<double>& env_state) {
  ref.reset_to(env_state);
}

// Steps the Environment and the reference side by side over `env_steps` env steps and expects
// bitwise equal physics states, observations and rewards after the reset and every agent step.
void expect_same_trajectory(const std::string& task_name, int action_repeat, int env_steps,
                            int physics_steps_per_env_step, const ReferenceReset& reset,
                            double frequency = 0.37) {
  EnvironmentOptions o;
  o.task = task_name;
  o.render = false;
  o.action_repeat = action_repeat;
  Environment env(o);
  const auto task = make_task(task_name);
  Reference ref(env.model_path());
  ASSERT_TRUE(ref.ok());

  env.reset(kSeed);
  reset(ref, env.physics_state());
  ASSERT_EQ(env.physics_state(), ref.state()) << task_name << " after reset";
  ASSERT_EQ(env.current_observation(), task->observation(ref.model(), ref.data()));
  for (int step = 0; step * action_repeat < env_steps; ++step) {
    const auto action = action_at(step, env.spec().action_dim, frequency);
    const TimeStep ts = env.step(action);
    double reward = 0;
    for (int r = 0; r < action_repeat; ++r) {
      ref.env_step(action, physics_steps_per_env_step);
      reward += task->reward(ref.model(), ref.data());
    }
    ASSERT_EQ(env.physics_state(), ref.state()) << task_name << " agent step " << step;
    ASSERT_EQ(ts.state, task->observation(ref.model(), ref.data())) << task_name << " " << step;
    ASSERT_EQ(ts.reward, reward) << task_name << " agent step " << step;
  }
}

TEST(Stepping, WalkerMatchesDmControlStepBitwise) {
  // Euler with contacts, 10 physics steps per env step: 300 env steps = 3000 physics steps.
  expect_same_trajectory("walker_walk", 2, 300, 10, from_env_state);
  expect_same_trajectory("walker_run", 1, 300, 10, from_env_state);
}

TEST(Stepping, CartpoleMatchesDmControlStepBitwise) {
  expect_same_trajectory("cartpole_swingup", 1, 300, 1,
                         from_env_state);  // RK4, one physics step per env step
  expect_same_trajectory("cartpole_swingup", 8, 304, 1, from_env_state);
  // Slow pushes drive the cart into its slider limits: the limit constraint goes through the
  // solver, whose warm start an extra mj_forward would move.
  expect_same_trajectory("cartpole_swingup", 1, 600, 1, from_env_state, 0.01);
}

// Finger spin (dm_control finger.py, Spin): hinge damping .03, then joint angles in joint order
// (proximal, distal ~ U(range), the free hinge ~ U(-pi, pi)), each draw forwarded, until no
// contact. Euler, 2 physics steps per env step; the touch sensors are acceleration-stage, so
// the observation also checks that nothing recomputes them after the step.
TEST(Stepping, FingerSpinMatchesDmControlBitwise) {
  expect_same_trajectory("finger_spin", 2, 300, 2, [](Reference& ref, const std::vector<double>&) {
    std::mt19937_64 rng(kSeed);
    mjModel* m = ref.model();
    mjData* d = ref.data();
    ref.reset();
    m->dof_damping[2] = 0.03;  // dof 2 = hinge
    do {
      d->qpos[0] = ref.uniform(rng, ref.joint_lower(0), ref.joint_upper(0));
      d->qpos[1] = ref.uniform(rng, ref.joint_lower(1), ref.joint_upper(1));
      d->qpos[2] = ref.uniform(rng, -M_PI, M_PI);
      ref.forward_without_actuation();
    } while (d->ncon > 0);
    ref.forward_without_actuation();
  });
}

// Reacher easy (reacher.py): target radius .05, shoulder ~ U(-pi, pi), wrist ~ U(range), then
// target angle ~ U(0, 2 pi) and radius ~ U(.05, .2) at (r sin, r cos). One step per env step.
TEST(Stepping, ReacherEasyMatchesDmControlBitwise) {
  expect_same_trajectory("reacher_easy", 4, 300, 1, [](Reference& ref, const std::vector<double>&) {
    std::mt19937_64 rng(kSeed);
    mjModel* m = ref.model();
    mjData* d = ref.data();
    ref.reset();
    const int target = mj_name2id(m, mjOBJ_GEOM, "target");
    m->geom_size[3 * target] = 0.05;
    d->qpos[0] = ref.uniform(rng, -M_PI, M_PI);
    d->qpos[1] = ref.uniform(rng, ref.joint_lower(1), ref.joint_upper(1));
    const double angle = ref.uniform(rng, 0, 2 * M_PI);
    const double radius = ref.uniform(rng, 0.05, 0.20);
    m->geom_pos[3 * target] = radius * std::sin(angle);
    m->geom_pos[3 * target + 1] = radius * std::cos(angle);
    ref.forward_without_actuation();
  });
}

// Cheetah run (cheetah.py): the six limited leg joints ~ U(range) in order, 200 physics steps
// with zero control, time = 0. Euler with contacts, one physics step per env step.
TEST(Stepping, CheetahRunMatchesDmControlBitwise) {
  expect_same_trajectory("cheetah_run", 4, 300, 1, [](Reference& ref, const std::vector<double>&) {
    std::mt19937_64 rng(kSeed);
    mjData* d = ref.data();
    ref.reset();
    for (int j = 3; j < 9; ++j)
      d->qpos[j] = ref.uniform(rng, ref.joint_lower(j), ref.joint_upper(j));
    ref.physics_steps(200);
    d->time = 0;
    ref.forward_without_actuation();
  });
}

// Ball in cup catch (ball_in_cup.py): ball_x ~ U(-.2, .2), ball_z ~ U(.2, .5), forwarded, until
// no contact. Euler, 10 physics steps per env step; the string (a tendon limit) goes through
// the solver.
TEST(Stepping, BallInCupCatchMatchesDmControlBitwise) {
  expect_same_trajectory("ball_in_cup_catch", 4, 300, 10,
                         [](Reference& ref, const std::vector<double>&) {
                           std::mt19937_64 rng(kSeed);
                           mjData* d = ref.data();
                           ref.reset();
                           do {
                             d->qpos[2] = ref.uniform(rng, -0.2, 0.2);
                             d->qpos[3] = ref.uniform(rng, 0.2, 0.5);
                             ref.forward_without_actuation();
                           } while (d->ncon > 0);
                           ref.forward_without_actuation();
                         });
}

}  // namespace
}  // namespace prospec::sim
