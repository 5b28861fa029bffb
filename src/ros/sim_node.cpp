#include "prospec/ros/sim_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64.h>
#include <std_msgs/UInt64.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "prospec/ros/action_checks.h"
#include "prospec/ros/checked_param.h"
#include "prospec/ros/name_list_param.h"
#include "prospec/ros/sim_conversions.h"
#include "prospec/ros/task_description_conversions.h"
#include "prospec/sim/task.h"

namespace prospec::ros_bridge {
namespace {

constexpr double kLogThrottleSeconds = 1.0;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<double> to_double(const std::vector<float>& values) {
  return {values.begin(), values.end()};
}

}  // namespace

SimNodeOptions read_sim_node_options(const ros::NodeHandle& pnh) {
  SimNodeOptions o;
  sim::EnvironmentOptions& e = o.environment;
  pnh.param<std::string>("task", e.task, e.task);
  e.action_repeat = checked_param(pnh, "action_repeat", 0, 0);
  pnh.param("render", e.render, e.render);
  std::string backend;
  pnh.param<std::string>("render_backend", backend, sim::render_backend_name(e.render_backend));
  try {
    e.render_backend = sim::parse_render_backend(backend);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("parameter ~render_backend: ") + error.what());
  }
  e.image_width = checked_param(pnh, "image_width", e.image_width, 1);
  e.image_height = checked_param(pnh, "image_height", e.image_height, 1);
  e.camera = checked_param(pnh, "camera", e.camera, 0);
  e.seed = static_cast<uint64_t>(checked_param(pnh, "seed", 0, 0));
  e.episode_env_steps = checked_param(pnh, "episode_env_steps", 0, 0);
  pnh.param<std::string>("model_dir", e.model_dir, sim::default_model_dir());
  // Default robot_description: the URDF next to the task's MJCF (walker.xml -> walker.urdf)
  // when there is one; models without one (cartpole and the other DMC tasks for now) get their
  // tf from MuJoCo's bodies directly (publish_body_tf). make_task throws on an unknown task.
  const std::string model_file = sim::make_task(e.task)->model_file();
  const std::string urdf =
      e.model_dir + "/" + model_file.substr(0, model_file.rfind('.')) + ".urdf";
  pnh.param<std::string>("urdf", o.urdf_path, std::ifstream(urdf).good() ? urdf : "");
  pnh.param("lock_step", o.lock_step, o.lock_step);
  pnh.param("real_time_factor", o.real_time_factor, o.real_time_factor);
  if (!(o.real_time_factor > 0))
    throw std::invalid_argument("parameter ~real_time_factor must be > 0");
  pnh.param("publish_clock", o.publish_clock, o.publish_clock);
  pnh.param("publish_tf", o.publish_tf, o.publish_tf);
  pnh.param("publish_body_tf", o.publish_body_tf, o.publish_body_tf);
  pnh.param<std::string>("world_frame", o.world_frame, o.world_frame);
  const ros::NodeHandle ns;  // the node's namespace: "prospec" is the agent next to it
  o.allowed_action_publishers =
      read_name_list_param(pnh, "allowed_action_publishers", ns)
          .value_or(std::vector<std::string>{ns.resolveName("prospec", false)});
  pnh.param("republish_after", o.republish_after, o.republish_after);
  if (!(o.republish_after >= 0))
    throw std::invalid_argument("parameter ~republish_after must be >= 0 (0 = never), got " +
                                std::to_string(o.republish_after));
  pnh.param("standard_topics", o.standard_topics, o.standard_topics);
  return o;
}

MujocoSimNode::MujocoSimNode(ros::NodeHandle nh, ros::NodeHandle private_nh, SimNodeOptions options)
    : options_(std::move(options)),
      nh_(nh),
      private_nh_(private_nh),
      env_(options_.environment),
      action_filter_(options_.allowed_action_publishers),
      diagnostics_(nh, private_nh) {
  if (!options_.urdf_path.empty()) {
    urdf_ = sim::UrdfKinematics::from_file(options_.urdf_path);  // throws with urdfdom's reason
    nh_.setParam("robot_description", read_file(options_.urdf_path));
  }
  latest_action_.assign(env_.spec().action_dim, 0.0f);
  if (options_.environment.render) camera_frame_ = env_.camera_pose().name;
  observation_pub_ = private_nh_.advertise<prospec::Observation>("observation", 10, true);
  instability_pub_ = private_nh_.advertise<std_msgs::UInt64>("instabilities", 1, true);
  if (options_.publish_clock) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  if (options_.publish_tf)
    joint_state_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  action_sub_ = private_nh_.subscribe("action", 10, &MujocoSimNode::on_action, this,
                                      ros::TransportHints().tcpNoDelay());
  reset_srv_ = private_nh_.advertiseService("reset", &MujocoSimNode::on_reset, this);
  describe_srv_ = private_nh_.advertiseService("describe", &MujocoSimNode::on_describe, this);
  diagnostics_.set_task(options_.environment.task, "simulator",
                        [this](auto& status) { on_diagnostics(status); });
  interval_start_ = ros::WallTime::now();
  diagnostics_timer_ = nh_.createWallTimer(
      ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_.update(); });
  if (options_.standard_topics) {
    reward_pub_ = private_nh_.advertise<std_msgs::Float64>("reward", 10);
    if (options_.environment.render)
      image_pub_ = image_transport::ImageTransport(private_nh_).advertise("image", 2);
    if (!options_.lock_step) {
      command_sub_ = private_nh_.subscribe("command", 10, &MujocoSimNode::on_command, this,
                                           ros::TransportHints().tcpNoDelay());
      reset_trigger_srv_ =
          private_nh_.advertiseService("reset_trigger", &MujocoSimNode::on_reset_trigger, this);
    }
  }
}

void MujocoSimNode::start() {
  publish_instability_count();
  reset_and_publish(std::nullopt);
  const auto& spec = env_.spec();
  ROS_INFO("mujoco_sim: %s, %s, %dx%d images, action repeat %d, %.3f s per agent step",
           spec.task.c_str(), options_.lock_step ? "lock-step" : "free-running", spec.image_width,
           spec.image_height, spec.action_repeat, spec.control_timestep);
  ROS_INFO("mujoco_sim: actions taken from %s (~allowed_action_publishers)",
           action_filter_.allowed_list().c_str());
  if (!options_.lock_step) {
    timer_ =
        nh_.createWallTimer(ros::WallDuration(spec.control_timestep / options_.real_time_factor),
                            &MujocoSimNode::on_timer, this);
  } else if (options_.republish_after > 0) {
    republish_timer_ = nh_.createWallTimer(ros::WallDuration(options_.republish_after / 4),
                                           &MujocoSimNode::on_republish_timer, this);
  }
}

bool MujocoSimNode::take_action(const std::vector<float>& values, const std::string& what,
                                const std::string& publisher) {
  if (!action_filter_.allows(publisher)) {
    const std::string line =  // counted whether or not the throttle prints it
        action_filter_.refuse(what, publisher,
                              private_nh_.resolveName("allowed_action_publishers"));
    ROS_WARN_THROTTLE(kLogThrottleSeconds, "mujoco_sim: %s", line.c_str());
    return false;
  }
  const std::string problem = action_problem(values, env_.spec());
  if (!problem.empty()) {
    ROS_ERROR_THROTTLE(kLogThrottleSeconds, "mujoco_sim: refused %s: %s", what.c_str(),
                       problem.c_str());
    return false;
  }
  if (action_out_of_bounds(values, env_.spec()))
    ROS_WARN_THROTTLE(kLogThrottleSeconds, "mujoco_sim: %s outside the bounds: clipped",
                      what.c_str());
  return true;
}

void MujocoSimNode::on_command(const ros::MessageEvent<std_msgs::Float64MultiArray const>& event) {
  const auto& data = event.getConstMessage()->data;
  std::vector<float> values(data.begin(), data.end());
  if (!take_action(values, "command", event.getPublisherName())) return;
  latest_action_ = std::move(values);
}

bool MujocoSimNode::on_reset_trigger(std_srvs::Trigger::Request&,
                                     std_srvs::Trigger::Response& res) {
  res.message = reset_for_service(std::nullopt);
  res.success = true;
  return true;
}

void MujocoSimNode::on_action(const ros::MessageEvent<prospec::Action const>& event) {
  const prospec::Action::ConstPtr action = event.getConstMessage();
  if (!take_action(action->values, "action for seq " + std::to_string(action->seq),
                   event.getPublisherName())) {
    return;
  }
  if (!options_.lock_step) {
    latest_action_ = action->values;
    return;
  }
  const ActionVerdict verdict = gate_.check(action->seq);
  if (verdict == ActionVerdict::kAfterLast || verdict == ActionVerdict::kDuplicate) {
    ROS_DEBUG("mujoco_sim: action for seq %lu not stepped: %s",
              static_cast<unsigned long>(action->seq), to_string(verdict));
    return;  // nothing to do: the next observation is already out
  }
  if (verdict != ActionVerdict::kAccept) {
    ROS_ERROR_THROTTLE(kLogThrottleSeconds,
                       "mujoco_sim: ignored action for seq %lu (latest observation %lu): %s",
                       static_cast<unsigned long>(action->seq),
                       static_cast<unsigned long>(gate_.latest_seq()), to_string(verdict));
    return;
  }
  gate_.consume();
  step_and_publish(action->values);
}

void MujocoSimNode::on_timer(const ros::WallTimerEvent&) { step_and_publish(latest_action_); }

// Lock-step recovery: the latest observation, still unanswered after republish_after seconds,
// goes out again with its seq (an agent that answered it already answers it again, the same).
void MujocoSimNode::on_republish_timer(const ros::WallTimerEvent&) {
  if (!gate_.waiting_for_action() || !latest_observation_ ||
      (ros::WallTime::now() - latest_published_).toSec() < options_.republish_after) {
    return;
  }
  if (agent_busy()) {
    ROS_DEBUG_THROTTLE(10.0,
                       "mujoco_sim: observation %lu unanswered for %.3g s, the agent is busy with "
                       "it (updating): publishing it again",
                       static_cast<unsigned long>(latest_observation_->seq),
                       options_.republish_after);
  } else {
    ROS_WARN_THROTTLE(
        10.0, "mujoco_sim: no valid answer to observation %lu for %.3g s: publishing it again",
        static_cast<unsigned long>(latest_observation_->seq), options_.republish_after);
  }
  observation_pub_.publish(latest_observation_);
  latest_published_ = ros::WallTime::now();
  ++republished_;
  ++interval_republished_;
}

// The agent's word that it is handling the observation (its ~busy_until, a wall time, lies
// ahead); an agent that says nothing (another implementation, or ended) is never busy.
bool MujocoSimNode::agent_busy() const {
  const auto& agents = options_.allowed_action_publishers;
  if (agents.empty() || agents.front() == "*") return false;
  double until = 0;
  if (!ros::param::getCached(agents.front() + "/busy_until", until)) return false;
  return until > ros::WallTime::now().toSec();
}

bool MujocoSimNode::on_reset(prospec::ResetEpisode::Request& req,
                             prospec::ResetEpisode::Response& res) {
  res.message = reset_for_service(req.use_seed ? std::optional<uint64_t>(req.seed) : std::nullopt);
  res.success = true;
  res.seq = next_seq_ - 1;
  return true;
}

std::string MujocoSimNode::reset_for_service(std::optional<uint64_t> seed) {
  reset_and_publish(seed);
  return "reset: first observation of the new episode has seq " + std::to_string(next_seq_ - 1);
}

bool MujocoSimNode::on_describe(prospec::DescribeTask::Request&,
                                prospec::DescribeTask::Response& res) {
  fill_describe_response(env_.spec(), options_.lock_step, res);
  return true;
}

void MujocoSimNode::step_and_publish(const std::vector<float>& values) {
  sim::TimeStep ts = env_.step(to_double(values));  // validated and in an episode: no throw
  const bool ended = ts.last;
  if (ts.unstable) {
    ROS_WARN(
        "mujoco_sim: MuJoCo went unstable in episode %d at step %d; episode ended "
        "(%lu so far)",
        ts.episode, ts.step, static_cast<unsigned long>(env_.instability_count()));
    publish_instability_count();
  }
  publish(std::move(ts));
  if (ended) reset_and_publish(std::nullopt);
}

void MujocoSimNode::reset_and_publish(std::optional<uint64_t> seed) { publish(env_.reset(seed)); }

void MujocoSimNode::publish(sim::TimeStep&& ts) {
  const ros::Time stamp(ts.sim_time);
  latest_sim_time_ = ts.sim_time;
  ++interval_steps_;
  if (options_.publish_clock) {
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);
  }
  if (reward_pub_ && !ts.first) {  // before joint_states: the step's reward comes first
    std_msgs::Float64 reward;
    reward.data = ts.reward;
    reward_pub_.publish(reward);
  }
  if (options_.publish_tf) publish_transforms(stamp);
  const uint64_t seq = next_seq_++;
  gate_.observation_published(seq, ts.last);
  // Kept (shared, never changed): republishing it sends the same message again.
  latest_observation_ =
      to_observation_msg(std::move(ts), seq, env_.spec(), options_.world_frame, camera_frame_);
  latest_published_ = ros::WallTime::now();
  observation_pub_.publish(latest_observation_);
  if (image_pub_ && image_pub_.getNumSubscribers() > 0)
    image_pub_.publish(latest_observation_->image);
}

void MujocoSimNode::publish_transforms(const ros::Time& stamp) {
  std::vector<geometry_msgs::TransformStamped> transforms;
  std::set<std::string> bodies;
  auto add = [&](const std::string& name, const std::array<double, 3>& p,
                 const std::array<double, 4>& q) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = options_.world_frame;
    t.child_frame_id = name;
    t.transform.translation.x = p[0];
    t.transform.translation.y = p[1];
    t.transform.translation.z = p[2];
    t.transform.rotation.w = q[0];
    t.transform.rotation.x = q[1];
    t.transform.rotation.y = q[2];
    t.transform.rotation.z = q[3];
    transforms.push_back(t);
  };
  if (options_.publish_body_tf) {
    for (const auto& body : env_.body_poses()) {
      add(body.name, body.position, body.quaternion);
      bodies.insert(body.name);
    }
  }
  if (options_.environment.render) {  // the frame of the observation's image
    const sim::BodyPose camera = env_.camera_pose();
    add(camera.name, camera.position, camera.quaternion);
  }
  sensor_msgs::JointState joints;
  joints.header.stamp = stamp;
  std::map<std::string, double> positions;
  for (const auto& j : env_.joint_readings()) {
    joints.name.push_back(j.name);
    joints.position.push_back(j.position);
    joints.velocity.push_back(j.velocity);
    positions[j.name] = j.position;
  }
  if (urdf_ && options_.publish_body_tf)  // the URDF's dummy links have no MuJoCo body
    for (const auto& link : urdf_->link_poses(positions))
      if (!bodies.count(link.name)) add(link.name, link.position, link.quaternion);
  if (!transforms.empty()) tf_broadcaster_.sendTransform(transforms);
  joint_state_pub_.publish(joints);
}

void MujocoSimNode::on_diagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const auto now = ros::WallTime::now();
  SimInterval in;
  in.wall_seconds = (now - interval_start_).toSec();
  in.sim_seconds = latest_sim_time_ - interval_sim_start_;
  in.steps = interval_steps_;
  in.total_instabilities = env_.instability_count();
  in.instabilities = in.total_instabilities - interval_instabilities_start_;
  in.republished = interval_republished_;
  in.total_republished = republished_;
  in.lock_step = options_.lock_step;
  in.real_time_factor = options_.real_time_factor;
  const SimHealth h = assess_sim_health(in);
  status.summary(
      h.warn ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK,
      h.message);
  for (const auto& [name, value] : h.values) status.add(name, value);
  interval_start_ = now;
  interval_sim_start_ = latest_sim_time_;
  interval_steps_ = interval_republished_ = 0;
  interval_instabilities_start_ = in.total_instabilities;
}

void MujocoSimNode::publish_instability_count() {
  std_msgs::UInt64 count;
  count.data = env_.instability_count();
  instability_pub_.publish(count);
}

}  // namespace prospec::ros_bridge
