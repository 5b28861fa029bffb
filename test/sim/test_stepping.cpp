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
#include <memory>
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

  void reset_to(const std::vector<double>& qpos_qvel) {
    mj_resetData(m_, d_);
    forward_without_actuation();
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

// Steps the Environment and the reference side by side over `env_steps` env steps and expects
// bitwise equal physics states and observations after every agent step.
void expect_same_trajectory(const std::string& task_name, int action_repeat, int env_steps,
                            int physics_steps_per_env_step, double frequency = 0.37) {
  EnvironmentOptions o;
  o.task = task_name;
  o.render = false;
  o.action_repeat = action_repeat;
  Environment env(o);
  const auto task = make_task(task_name);
  Reference ref(env.model_path());
  ASSERT_TRUE(ref.ok());

  env.reset(5);
  ref.reset_to(env.physics_state());
  ASSERT_EQ(env.physics_state(), ref.state());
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
  expect_same_trajectory("walker_walk", 2, 300, 10);
  expect_same_trajectory("walker_run", 1, 300, 10);
}

TEST(Stepping, CartpoleMatchesDmControlStepBitwise) {
  expect_same_trajectory("cartpole_swingup", 1, 300, 1);  // RK4, one physics step per env step
  expect_same_trajectory("cartpole_swingup", 8, 304, 1);
  // Slow pushes drive the cart into its slider limits: the limit constraint goes through the
  // solver, whose warm start an extra mj_forward would move.
  expect_same_trajectory("cartpole_swingup", 1, 600, 1, 0.01);
}

}  // namespace
}  // namespace prospec::sim
