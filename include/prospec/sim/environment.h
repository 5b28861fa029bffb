// A DeepMind-Control-style task (walker stand/walk/run, cartpole swingup, finger spin, reacher
// easy, cheetah run, ball_in_cup catch; make_task / task_names in task.h) on MuJoCo, with
// optional pixel rendering (OSMesa or EGL: offscreen_renderer.h). No ROS, no torch: the ROS node
// and the headless trainer both drive this class. Not thread-safe: use one Environment from one
// thread at a time (several Environments in one process are fine; each has its own GL context).
// Instability: when MuJoCo flags bad qpos/qvel/qacc (it then resets mjData itself) or the state
// turns non-finite, the agent step ends the episode with last = unstable = true (not terminal,
// reward of the completed env steps only), the state is reset to the model's default so the
// observation is finite, and instability_count() goes up.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "prospec/core/task_description.h"
#include "prospec/sim/render_backend.h"

namespace prospec::sim {

struct EnvironmentOptions {
  std::string task = "walker_walk";  // one of task_names() (task.h)
  // 0 = the task's benchmark default (PlaNet / CURL: walker and finger 2, cartpole 8, reacher,
  // cheetah and ball_in_cup 4).
  int action_repeat = 0;
  bool render = true;  // false: state only (no GL context at all)
  // The GL library that renders (render_backend.h). OSMesa by default: the figures in
  // docs/RESULTS.md were rendered with it; EGL gives the same pixels (test_sim_render_backends).
  RenderBackend render_backend = RenderBackend::kOsmesa;
  int image_width = 84, image_height = 84;
  int camera = 0;
  uint64_t seed = 0;
  // Time limit in env steps; 0: the task's (DMC: 1000). Longer when something outside the
  // simulator ends the episodes (the observation assembler's time limit and reset service).
  int episode_env_steps = 0;
  // Directory holding the tasks' MJCF files (walker.xml, cartpole.xml, ...). Empty:
  // $PROSPEC_MODEL_DIR if set, else the source tree's models/ (PROSPEC_SOURCE_DIR, known at compile
  // time).
  std::string model_dir;
};

struct TimeStep {
  std::vector<float> state;         // proprioceptive, DMC layout
  std::vector<uint8_t> image;       // H*W*3 rgb8, row-major, top row first; empty if !render
  double reward = 0, discount = 1;  // reward summed over the action repeat
  bool first = false, last = false, terminal = false;  // time limit: last && !terminal
  bool unstable = false;                               // episode ended because MuJoCo went unstable
  int episode = 0, step = 0;                           // step = agent step within the episode
  double sim_time = 0;                                 // monotonic across resets
  std::vector<std::array<double, 3>> body_positions;   // world xyz of each body in spec.body_names
};

// Pose of one MuJoCo body in the world frame (for tf).
struct BodyPose {
  std::string name;
  std::array<double, 3> position{};
  std::array<double, 4> quaternion{1, 0, 0, 0};  // w x y z (MuJoCo order)
};

// One MuJoCo joint with a single degree of freedom (hinge or slide), for joint_states.
struct JointReading {
  std::string name;
  double position = 0, velocity = 0;
};

class Environment {
 public:
  // Throws std::invalid_argument on an unknown task, bad sizes or a missing/invalid model file,
  // std::runtime_error when the GL context cannot be created.
  explicit Environment(const EnvironmentOptions& options);
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  // What the environment tells an agent about its task (image sizes 0 when !render,
  // body_names name TimeStep::body_positions): the one task type of every layer.
  const core::TaskDescription& spec() const;

  // Starts a new episode. With a seed, the random stream restarts from it (std::mt19937_64,
  // seeded with EnvironmentOptions::seed at construction; draws through the standard library's
  // uniform_real_distribution / normal_distribution, so runs repeat exactly with the same
  // libstdc++); without, it continues. Sim time keeps running: a reset takes one physics
  // timestep, so stamps strictly increase across episodes.
  TimeStep reset(std::optional<uint64_t> seed = std::nullopt);

  // Throws std::invalid_argument (and changes nothing) on wrong length or non-finite values;
  // values outside the bounds are clipped. After `last`, step() throws std::logic_error until
  // reset(). Before the first reset() it also throws std::logic_error.
  TimeStep step(const std::vector<double>& action);

  // Episodes ended because MuJoCo went unstable, over the life of this object.
  uint64_t instability_count() const;

  // True when the last step() clipped at least one action value into the bounds.
  bool last_action_clipped() const;

  // World poses of every body except the world body, and every 1-dof joint, of the current state.
  std::vector<BodyPose> body_poses() const;
  std::vector<JointReading> joint_readings() const;
  // World pose of the rendering camera (options.camera), named as in the MJCF ("side" for the
  // walker). MuJoCo's camera frame: x right, y up, looking along -z.
  BodyPose camera_pose() const;

  // Physics state for tests: qpos then qvel. set_physics_state() runs mj_forward and throws
  // std::invalid_argument on a wrong length.
  std::vector<double> physics_state() const;
  void set_physics_state(const std::vector<double>& qpos_qvel);

  // Reward and observation of the current physics state (as the last step would report them).
  double current_reward() const;
  std::vector<float> current_observation() const;

  // Renders the current state (throws std::logic_error when !render).
  std::vector<uint8_t> render();

  // Absolute path of the MJCF file this environment loaded.
  const std::string& model_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The MJCF directory used when EnvironmentOptions::model_dir is empty.
std::string default_model_dir();

}  // namespace prospec::sim
