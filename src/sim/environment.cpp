#include "prospec/sim/environment.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>

#include "prospec/core/step_profile.h"
#include "prospec/sim/dmc_physics.h"
#include "prospec/sim/offscreen_renderer.h"
#include "prospec/sim/task.h"

namespace prospec::sim {
namespace {

constexpr int kMaxActionRepeat = 1000;
// Warnings MuJoCo raises (and then resets mjData) when the integration blew up.
constexpr int kInstabilityWarnings[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};

mjModel* load_model(const std::string& path) {
  if (!std::ifstream(path).good())
    throw std::invalid_argument("model file not found: " + path +
                                " (set EnvironmentOptions::model_dir or PROSPEC_MODEL_DIR)");
  char error[1000] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!model) throw std::invalid_argument("cannot load " + path + ": " + error);
  return model;
}

int instability_warnings(const mjData* d) {
  int n = 0;
  for (int w : kInstabilityWarnings) n += d->warning[w].number;
  return n;
}

bool all_finite(const mjtNum* values, int n) {
  return std::all_of(values, values + n, [](mjtNum v) { return std::isfinite(v); });
}

}  // namespace

std::string default_model_dir() {
  if (const char* dir = std::getenv("PROSPEC_MODEL_DIR"); dir && *dir) return dir;
  return std::string(PROSPEC_SOURCE_DIR) + "/models";
}

struct Environment::Impl {
  EnvironmentOptions options;
  core::TaskDescription spec;
  std::unique_ptr<Task> task;
  std::string model_path;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  std::unique_ptr<OffscreenRenderer> renderer;
  std::mt19937_64 rng;
  std::vector<int> probe_ids;
  int physics_steps_per_env_step = 1;
  int env_steps_per_episode = 1000;
  // Physics steps since construction (a reset counts one): sim time = ticks * timestep, which
  // never goes back, unlike mjData::time that mj_resetData zeroes.
  uint64_t ticks = 0;
  int episode = -1, step = 0;
  bool episode_over = true;
  bool last_clipped = false;
  uint64_t instabilities = 0;

  ~Impl() {
    renderer.reset();
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }

  double sim_time() const { return static_cast<double>(ticks) * model->opt.timestep; }

  void validate_action(const std::vector<double>& action) const;
  bool advance_one_env_step();  // false when the physics went unstable
  TimeStep make_time_step(double reward, bool unstable);
};

void Environment::Impl::validate_action(const std::vector<double>& action) const {
  if (episode < 0) throw std::logic_error("step() before the first reset()");
  if (episode_over) throw std::logic_error("step() after the episode ended: call reset()");
  if (action.size() != static_cast<size_t>(model->nu))
    throw std::invalid_argument("action has " + std::to_string(action.size()) + " values, task " +
                                spec.task + " needs " + std::to_string(model->nu));
  for (size_t i = 0; i < action.size(); ++i)
    if (!std::isfinite(action[i]))
      throw std::invalid_argument("action value " + std::to_string(i) + " is not finite");
}

bool Environment::Impl::advance_one_env_step() {
  const int warnings_before = instability_warnings(data);
  // dm_control's Physics.step: ends with mj_step1, so xpos, xmat, position/velocity sensors and
  // cameras describe the new state for reward, observation and image, and the solver's warm
  // start is the one dm_control has (an mj_forward here would rewrite it).
  dmc_physics_step(model, data, physics_steps_per_env_step);
  ticks += physics_steps_per_env_step;
  // As dm_control's check_invalid_state: judged once, after the whole physics step.
  if (instability_warnings(data) != warnings_before) return false;
  return all_finite(data->qpos, model->nq) && all_finite(data->qvel, model->nv);
}

TimeStep Environment::Impl::make_time_step(double reward, bool unstable) {
  TimeStep ts;
  ts.state = task->observation(model, data);
  if (renderer) {
    core::StepProfile::Scope timed("step/env_step/render");
    renderer->render(data, ts.image);
  }
  ts.reward = reward;
  ts.discount = 1;  // no DMC task here has a true terminal state
  ts.first = step == 0;
  ts.unstable = unstable;
  ts.last = unstable || step >= spec.episode_length;
  ts.terminal = false;
  ts.episode = episode;
  ts.step = step;
  ts.sim_time = sim_time();
  ts.body_positions.reserve(probe_ids.size());
  for (int id : probe_ids)
    ts.body_positions.push_back(
        {data->xpos[3 * id], data->xpos[3 * id + 1], data->xpos[3 * id + 2]});
  return ts;
}

Environment::Environment(const EnvironmentOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& e = *impl_;
  e.options = options;
  e.task = make_task(options.task);
  const int repeat =
      options.action_repeat == 0 ? e.task->default_action_repeat() : options.action_repeat;
  if (repeat < 1 || repeat > kMaxActionRepeat)
    throw std::invalid_argument("action_repeat must be in 0..1000 (0 = task default), got " +
                                std::to_string(options.action_repeat));
  if (options.episode_env_steps < 0) throw std::invalid_argument("episode_env_steps must be >= 0");
  const std::string dir = options.model_dir.empty() ? default_model_dir() : options.model_dir;
  e.model_path = dir + "/" + e.task->model_file();
  e.model = load_model(e.model_path);
  e.task->check_model(e.model);
  e.data = mj_makeData(e.model);
  if (options.render)
    e.renderer = std::make_unique<OffscreenRenderer>(
        e.model, options.image_width, options.image_height, options.camera, options.render_backend);
  e.rng.seed(options.seed);
  e.physics_steps_per_env_step = e.task->physics_steps_per_env_step();
  e.env_steps_per_episode =
      options.episode_env_steps > 0 ? options.episode_env_steps : e.task->env_steps_per_episode();

  core::TaskDescription& s = e.spec;
  s.task = options.task;
  s.action_dim = e.model->nu;
  for (int i = 0; i < e.model->nu; ++i) {
    s.action_low.push_back(e.model->actuator_ctrlrange[2 * i]);
    s.action_high.push_back(e.model->actuator_ctrlrange[2 * i + 1]);
  }
  s.image_width = options.render ? options.image_width : 0;
  s.image_height = options.render ? options.image_height : 0;
  s.action_repeat = repeat;
  s.control_timestep = e.model->opt.timestep * e.physics_steps_per_env_step * repeat;
  // Ceil: the episode covers at least the task's time limit.
  s.episode_length = (e.env_steps_per_episode + repeat - 1) / repeat;
  s.body_names = e.task->probe_bodies();
  for (const auto& name : s.body_names) {
    const int id = mj_name2id(e.model, mjOBJ_BODY, name.c_str());
    if (id < 0) throw std::invalid_argument("model has no body '" + name + "'");
    e.probe_ids.push_back(id);
  }
  mj_forward(e.model, e.data);
  s.state_dim = static_cast<int>(e.task->observation(e.model, e.data).size());
}

Environment::~Environment() = default;

const core::TaskDescription& Environment::spec() const { return impl_->spec; }

TimeStep Environment::reset(std::optional<uint64_t> seed) {
  Impl& e = *impl_;
  if (seed) e.rng.seed(*seed);
  if (e.episode >= 0) ++e.ticks;  // a reset takes one tick so stamps strictly increase
  // dm_control's reset_context: reset and forward (no actuation), the task sets the episode's
  // state, then after_reset forwards again (no actuation). The first forward matters: it is
  // where the second one's solver warm start comes from.
  mj_resetData(e.model, e.data);
  dmc_forward_without_actuation(e.model, e.data);
  e.task->initialize_episode(e.model, e.data, e.rng);
  dmc_forward_without_actuation(e.model, e.data);
  ++e.episode;
  e.step = 0;
  e.episode_over = false;
  e.last_clipped = false;
  return e.make_time_step(0.0, false);
}

TimeStep Environment::step(const std::vector<double>& action) {
  Impl& e = *impl_;
  e.validate_action(action);
  e.last_clipped = false;
  for (int i = 0; i < e.model->nu; ++i) {
    const double clipped = std::clamp(action[i], e.spec.action_low[i], e.spec.action_high[i]);
    e.last_clipped |= clipped != action[i];
    e.data->ctrl[i] = clipped;
  }
  double reward = 0;
  bool unstable = false;
  for (int r = 0; r < e.spec.action_repeat && !unstable; ++r) {
    unstable = !e.advance_one_env_step();
    if (!unstable) reward += e.task->reward(e.model, e.data);
  }
  if (unstable) {
    ++e.instabilities;
    // Leave a finite, consistent state behind (MuJoCo may not have reset it itself).
    mj_resetData(e.model, e.data);
    mj_forward(e.model, e.data);
  }
  ++e.step;
  TimeStep ts = e.make_time_step(reward, unstable);
  e.episode_over = ts.last;
  return ts;
}

uint64_t Environment::instability_count() const { return impl_->instabilities; }
bool Environment::last_action_clipped() const { return impl_->last_clipped; }

std::vector<BodyPose> Environment::body_poses() const {
  const mjModel* m = impl_->model;
  const mjData* d = impl_->data;
  std::vector<BodyPose> poses;
  for (int b = 1; b < m->nbody; ++b) {
    BodyPose p;
    p.name = mj_id2name(m, mjOBJ_BODY, b);
    for (int i = 0; i < 3; ++i) p.position[i] = d->xpos[3 * b + i];
    for (int i = 0; i < 4; ++i) p.quaternion[i] = d->xquat[4 * b + i];
    poses.push_back(std::move(p));
  }
  return poses;
}

BodyPose Environment::camera_pose() const {
  const mjModel* m = impl_->model;
  const mjData* d = impl_->data;
  const int c = impl_->options.camera;
  if (c < 0 || c >= m->ncam) throw std::logic_error("camera_pose(): no such camera");
  BodyPose p;
  const char* name = mj_id2name(m, mjOBJ_CAMERA, c);
  p.name = name ? name : "camera" + std::to_string(c);
  for (int i = 0; i < 3; ++i) p.position[i] = d->cam_xpos[3 * c + i];
  mju_mat2Quat(p.quaternion.data(), d->cam_xmat + 9 * c);
  return p;
}

std::vector<JointReading> Environment::joint_readings() const {
  const mjModel* m = impl_->model;
  const mjData* d = impl_->data;
  std::vector<JointReading> joints;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;
    joints.push_back(
        {mj_id2name(m, mjOBJ_JOINT, j), d->qpos[m->jnt_qposadr[j]], d->qvel[m->jnt_dofadr[j]]});
  }
  return joints;
}

std::vector<double> Environment::physics_state() const {
  const mjModel* m = impl_->model;
  const mjData* d = impl_->data;
  std::vector<double> state(d->qpos, d->qpos + m->nq);
  state.insert(state.end(), d->qvel, d->qvel + m->nv);
  return state;
}

void Environment::set_physics_state(const std::vector<double>& qpos_qvel) {
  const mjModel* m = impl_->model;
  mjData* d = impl_->data;
  if (qpos_qvel.size() != static_cast<size_t>(m->nq + m->nv))
    throw std::invalid_argument("physics state needs nq + nv = " + std::to_string(m->nq + m->nv) +
                                " values, got " + std::to_string(qpos_qvel.size()));
  if (!all_finite(qpos_qvel.data(), static_cast<int>(qpos_qvel.size())))
    throw std::invalid_argument("physics state has non-finite values");
  std::copy_n(qpos_qvel.begin(), m->nq, d->qpos);
  std::copy_n(qpos_qvel.begin() + m->nq, m->nv, d->qvel);
  mj_forward(m, d);
}

double Environment::current_reward() const {
  return impl_->task->reward(impl_->model, impl_->data);
}

std::vector<float> Environment::current_observation() const {
  return impl_->task->observation(impl_->model, impl_->data);
}

std::vector<uint8_t> Environment::render() {
  if (!impl_->renderer) throw std::logic_error("render() on an environment made with render=false");
  std::vector<uint8_t> rgb;
  impl_->renderer->render(impl_->data, rgb);
  return rgb;
}

const std::string& Environment::model_path() const { return impl_->model_path; }

}  // namespace prospec::sim
