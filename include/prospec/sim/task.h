// What makes a MuJoCo model a task: episode initialisation, reward, observation and timing.
// One Task class per DMC domain (WalkerTask, CartpoleTask, FingerSpinTask, ReacherTask,
// CheetahRunTask, BallInCupTask); Environment owns the physics.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

namespace prospec::sim {

class Task {
 public:
  virtual ~Task() = default;
  virtual std::string name() const = 0;        // e.g. walker_walk
  virtual std::string model_file() const = 0;  // file name inside the model directory
  int default_action_repeat() const;           // the task table's (task_table.h), by name()
  virtual int physics_steps_per_env_step() const = 0;
  virtual int env_steps_per_episode() const { return 1000; }
  // Bodies whose world positions go into TimeStep::body_positions; the first is the task's
  // main moving body (the agent's probe follows it unless told otherwise).
  virtual std::vector<std::string> probe_bodies() const = 0;
  // dm_control's Task.initialize_episode: called after mj_resetData and a forward pass without
  // actuation; the Environment runs another one afterwards (dmc_physics.h). The model is not
  // const because some DMC tasks move or resize a target per episode (reacher) or change a
  // model constant at every episode start (finger spin's hinge damping).
  virtual void initialize_episode(mjModel* model, mjData* data, std::mt19937_64& rng) const = 0;
  // Both read the state as dm_control leaves it after a step (mj_step1 last: positions,
  // velocities and their sensors current; acceleration sensors from the last mj_step2).
  virtual double reward(const mjModel* model, const mjData* data) const = 0;
  virtual std::vector<float> observation(const mjModel* model, const mjData* data) const = 0;
  // Throws std::invalid_argument when the model is not the one this task expects.
  virtual void check_model(const mjModel* model) const = 0;
};

// Every task name make_task knows, in the order the documentation lists them.
const std::vector<std::string>& task_names();

// Throws std::invalid_argument naming the known tasks when `name` is not one of them.
std::unique_ptr<Task> make_task(const std::string& name);

// The id of a named model element; throws std::invalid_argument naming `model_name` (e.g.
// "finger") when the model lacks it. For the tasks' check_model and lookups.
int require_model_id(const mjModel* model, mjtObj type, const char* name,
                     const std::string& model_name);

}  // namespace prospec::sim
