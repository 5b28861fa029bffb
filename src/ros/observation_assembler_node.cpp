#include "prospec/ros/observation_assembler_node.h"

#include <std_srvs/Trigger.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "prospec/Observation.h"
#include "prospec/agent/image_conversion.h"
#include "prospec/ros/action_checks.h"
#include "prospec/ros/checked_param.h"
#include "prospec/ros/name_list_param.h"
#include "prospec/ros/task_description_conversions.h"

namespace prospec::ros_bridge {
namespace {

constexpr double kThrottle = 2.0;  // s between repeats of one kind of error line

std::vector<std::string> string_list(const ros::NodeHandle& nh, const std::string& name) {
  std::vector<std::string> out;
  if (nh.hasParam(name) && !nh.getParam(name, out))
    throw std::invalid_argument("parameter ~" + name + " must be a list of strings");
  return out;
}

// ~name as a list of action_dim numbers, or one number for every dimension.
std::vector<double> bound_list(const ros::NodeHandle& nh, const std::string& name, int dim,
                               double fallback) {
  std::vector<double> values;
  double one = fallback;
  if (nh.getParam(name, values)) {
    if (static_cast<int>(values.size()) != dim)
      throw std::invalid_argument("parameter ~" + name + " has " + std::to_string(values.size()) +
                                  " values, ~action_dim is " + std::to_string(dim));
    return values;
  }
  if (nh.hasParam(name) && !nh.getParam(name, one))
    throw std::invalid_argument("parameter ~" + name + " must be a number or a list of numbers");
  return std::vector<double>(dim, one);
}

double wall_now() { return ros::WallTime::now().toSec(); }

}  // namespace

int joint_state_dim(const std::vector<std::string>& names, const std::vector<std::string>& angles,
                    bool velocities) {
  int dim = 0;
  for (const auto& n : names)
    dim += std::find(angles.begin(), angles.end(), n) != angles.end() ? 2 : 1;
  return dim + (velocities ? static_cast<int>(names.size()) : 0);
}

std::optional<std::string> joint_state_vector(const sensor_msgs::JointState& msg,
                                              const std::vector<std::string>& names,
                                              const std::vector<std::string>& angles,
                                              bool velocities, std::vector<float>* out) {
  std::vector<size_t> index;
  for (const auto& n : names) {
    const auto it = std::find(msg.name.begin(), msg.name.end(), n);
    if (it == msg.name.end()) return "joint_states has no joint '" + n + "'";
    index.push_back(static_cast<size_t>(it - msg.name.begin()));
  }
  std::vector<float> v;
  for (size_t k = 0; k < names.size(); ++k) {
    if (index[k] >= msg.position.size())
      return "joint_states has no position for '" + names[k] + "'";
    const double p = msg.position[index[k]];
    if (std::find(angles.begin(), angles.end(), names[k]) != angles.end()) {
      v.push_back(static_cast<float>(std::cos(p)));
      v.push_back(static_cast<float>(std::sin(p)));
    } else {
      v.push_back(static_cast<float>(p));
    }
  }
  if (velocities) {
    for (size_t k = 0; k < names.size(); ++k) {
      if (index[k] >= msg.velocity.size())
        return "joint_states has no velocity for '" + names[k] + "'";
      v.push_back(static_cast<float>(msg.velocity[index[k]]));
    }
  }
  *out = std::move(v);
  return std::nullopt;
}

AssemblerNodeOptions read_assembler_node_options(const ros::NodeHandle& pnh) {
  AssemblerNodeOptions o;
  core::TaskDescription& t = o.task;
  agent::AssemblerOptions& a = o.assembler;
  pnh.param<std::string>("task", t.task, "");
  if (t.task.empty())
    throw std::invalid_argument("parameter ~task is required (the agent's env.task)");
  pnh.param<std::string>("image_topic", o.image_topic, "");
  pnh.param<std::string>("state_topic", o.state_topic, "");
  pnh.param<std::string>("reward_topic", o.reward_topic, "");
  pnh.param<std::string>("episode_end_topic", o.episode_end_topic, "");
  if (o.image_topic.empty() && o.state_topic.empty())
    throw std::invalid_argument(
        "parameters ~image_topic and ~state_topic are both empty: nothing to observe");
  if (!o.image_topic.empty()) {
    t.image_width = checked_param(pnh, "image_width", 84, 1);
    t.image_height = checked_param(pnh, "image_height", 84, 1);
  }
  std::string type;
  pnh.param<std::string>("state_type", type, "joint_state");
  if (type != "joint_state" && type != "float64_multi_array")
    throw std::invalid_argument(
        "parameter ~state_type must be joint_state or float64_multi_array, got '" + type + "'");
  o.joint_state = type == "joint_state";
  if (!o.state_topic.empty()) {
    if (o.joint_state) {
      o.joint_names = string_list(pnh, "joint_names");
      o.angle_joints = string_list(pnh, "angle_joints");
      pnh.param("joint_velocities", o.joint_velocities, o.joint_velocities);
      if (o.joint_names.empty())
        throw std::invalid_argument(
            "parameter ~joint_names is required with ~state_type joint_state");
      for (const auto& n : o.angle_joints)
        if (std::find(o.joint_names.begin(), o.joint_names.end(), n) == o.joint_names.end())
          throw std::invalid_argument("parameter ~angle_joints names '" + n +
                                      "', not in ~joint_names");
      t.state_dim = joint_state_dim(o.joint_names, o.angle_joints, o.joint_velocities);
    } else {
      t.state_dim = checked_param(pnh, "state_dim", 0, 1);
    }
  }
  t.action_dim = checked_param(pnh, "action_dim", 0, 1);
  t.action_low = bound_list(pnh, "action_low", t.action_dim, -1.0);
  t.action_high = bound_list(pnh, "action_high", t.action_dim, 1.0);
  for (int i = 0; i < t.action_dim; ++i)
    if (!(t.action_low[i] < t.action_high[i]))
      throw std::invalid_argument(
          "parameter ~action_low must lie below ~action_high in every dimension");
  t.action_repeat = checked_param(pnh, "action_repeat", 1, 1);
  t.control_timestep = checked_param(pnh, "control_timestep", 0.0, 0.0);
  if (!(t.control_timestep > 0))
    throw std::invalid_argument("parameter ~control_timestep (s per agent step) is required, > 0");
  a.episode_steps = checked_param(pnh, "episode_steps", 0, 0);
  // One observation per control step by default, whatever rate the sensors publish at.
  a.sample_period = checked_param(pnh, "sample_period", t.control_timestep, 0.0);
  t.episode_length = a.episode_steps;
  a.state_dim = t.state_dim;
  a.image_bytes = t.image_width * t.image_height * 3;
  a.reward_expected = !o.reward_topic.empty();
  a.reward_timeout = checked_param(pnh, "reward_timeout", a.reward_timeout, 0.0);
  a.max_sample_age = checked_param(pnh, "max_sample_age", a.max_sample_age, 0.0);
  pnh.param<std::string>("reset_service", o.reset_service, "");
  a.reset_between_episodes = !o.reset_service.empty();
  a.reset_settle = checked_param(pnh, "reset_settle", a.reset_settle, 0.0);
  o.reset_timeout = checked_param(pnh, "reset_timeout", o.reset_timeout, 0.0);
  pnh.param<std::string>("command_topic", o.command_topic, "");
  pnh.param<std::string>("trajectory_topic", o.trajectory_topic, "");
  o.command_joint_names = string_list(pnh, "command_joint_names");
  if (!o.trajectory_topic.empty() && static_cast<int>(o.command_joint_names.size()) != t.action_dim)
    throw std::invalid_argument(
        "parameter ~command_joint_names must name ~action_dim joints for ~trajectory_topic");
  o.trajectory_time_from_start =
      checked_param(pnh, "trajectory_time_from_start", o.trajectory_time_from_start, 0.0);
  o.sync_tolerance = checked_param(pnh, "sync_tolerance", o.sync_tolerance, 0.0);
  o.sync_min_interval = checked_param(pnh, "sync_min_interval", o.sync_min_interval, 0.0);
  o.input_timeout = checked_param(pnh, "input_timeout", o.input_timeout, 0.0);
  const ros::NodeHandle ns;
  o.allowed_action_publishers =
      read_name_list_param(pnh, "allowed_action_publishers", ns)
          .value_or(std::vector<std::string>{ns.resolveName("prospec", false)});
  return o;
}

ObservationAssemblerNode::ObservationAssemblerNode(ros::NodeHandle nh, ros::NodeHandle private_nh,
                                                   AssemblerNodeOptions options)
    : options_(std::move(options)),
      nh_(nh),
      private_nh_(private_nh),
      assembler_(options_.assembler),
      action_filter_(options_.allowed_action_publishers) {
  const auto& o = options_;
  for (const auto* topic : {&o.image_topic, &o.state_topic, &o.reward_topic})
    if (!topic->empty()) inputs_.push_back({nh_.resolveName(*topic), ros::WallTime::now()});
  size_t next = 0;
  if (!o.image_topic.empty()) image_input_ = &inputs_[next++];
  if (!o.state_topic.empty()) state_input_ = &inputs_[next++];
  if (!o.reward_topic.empty()) reward_input_ = &inputs_[next++];

  observation_pub_ = private_nh_.advertise<prospec::Observation>("observation", 10);
  if (!o.command_topic.empty())
    command_pub_ = nh_.advertise<std_msgs::Float64MultiArray>(o.command_topic, 10);
  if (!o.trajectory_topic.empty())
    trajectory_pub_ = nh_.advertise<trajectory_msgs::JointTrajectory>(o.trajectory_topic, 10);
  describe_srv_ =
      private_nh_.advertiseService("describe", &ObservationAssemblerNode::on_describe, this);
  action_sub_ = private_nh_.subscribe("action", 10, &ObservationAssemblerNode::on_action, this,
                                      ros::TransportHints().tcpNoDelay());

  const auto hints = ros::TransportHints().tcpNoDelay();
  if (!o.image_topic.empty() && !o.state_topic.empty() && o.joint_state) {
    image_filter_ = std::make_unique<message_filters::Subscriber<sensor_msgs::Image>>(
        nh_, o.image_topic, 5, hints);
    joints_filter_ = std::make_unique<message_filters::Subscriber<sensor_msgs::JointState>>(
        nh_, o.state_topic, 20, hints);
    sync_ = std::make_unique<message_filters::Synchronizer<SyncPolicy>>(
        SyncPolicy(10), *image_filter_, *joints_filter_);
    sync_->setMaxIntervalDuration(ros::Duration(o.sync_tolerance));
    // Without a bound on the interval between two messages of a topic the policy may hold a
    // pair until the next message proves it the best (one step of latency; equal stamps go at
    // once).
    if (o.sync_min_interval > 0)
      sync_->setInterMessageLowerBound(ros::Duration(o.sync_min_interval));
    sync_->registerCallback(&ObservationAssemblerNode::on_image_and_joints, this);
    // The synchroniser sees only pairs: each input still counts as heard when it delivers.
    image_filter_->registerCallback([this](const sensor_msgs::ImageConstPtr&) {
      std::lock_guard<std::mutex> l(mutex_);
      heard(*image_input_);
    });
    joints_filter_->registerCallback([this](const sensor_msgs::JointStateConstPtr&) {
      std::lock_guard<std::mutex> l(mutex_);
      heard(*state_input_);
    });
  } else {
    if (!o.image_topic.empty())
      image_sub_ =
          nh_.subscribe(o.image_topic, 5, &ObservationAssemblerNode::on_image, this, hints);
    if (!o.state_topic.empty()) {
      state_sub_ =
          o.joint_state
              ? nh_.subscribe(o.state_topic, 20, &ObservationAssemblerNode::on_joints, this, hints)
              : nh_.subscribe(o.state_topic, 20, &ObservationAssemblerNode::on_array, this, hints);
    }
  }
  if (!o.reward_topic.empty())
    reward_sub_ =
        nh_.subscribe(o.reward_topic, 50, &ObservationAssemblerNode::on_reward, this, hints);
  if (!o.episode_end_topic.empty())
    end_sub_ = nh_.subscribe(o.episode_end_topic, 10, &ObservationAssemblerNode::on_episode_end,
                             this, hints);
  const double period = std::max(0.01, std::min(0.25, o.assembler.reward_timeout / 4));
  timer_ =
      nh_.createWallTimer(ros::WallDuration(period), &ObservationAssemblerNode::on_timer, this);
  ROS_INFO(
      "observation_assembler: task %s, %s%s%s, %d actions, rewards from %s, episodes of %s%s",
      o.task.task.c_str(),
      o.image_topic.empty() ? "" : ("camera " + nh_.resolveName(o.image_topic)).c_str(),
      !o.image_topic.empty() && !o.state_topic.empty() ? " + " : "",
      o.state_topic.empty() ? "" : ("state " + nh_.resolveName(o.state_topic)).c_str(),
      o.task.action_dim,
      o.reward_topic.empty() ? "nowhere (all 0)" : nh_.resolveName(o.reward_topic).c_str(),
      o.assembler.episode_steps > 0
          ? (std::to_string(o.assembler.episode_steps) + " actions").c_str()
          : "unlimited length",
      o.reset_service.empty() ? "" : (", reset by " + nh_.resolveName(o.reset_service)).c_str());
}

ObservationAssemblerNode::~ObservationAssemblerNode() {
  timer_.stop();
  if (reset_thread_.joinable()) reset_thread_.join();
}

void ObservationAssemblerNode::heard(Input& input) {
  input.last = ros::WallTime::now();
  if (input.said_silent) ROS_INFO("observation_assembler: %s delivers again", input.topic.c_str());
  input.said_silent = false;
}

std::string ObservationAssemblerNode::add_image(const sensor_msgs::Image& image,
                                                agent::AssemblerSample* sample) {
  const agent::ImageView view{static_cast<int>(image.width),
                              static_cast<int>(image.height),
                              image.encoding,
                              image.step,
                              image.data.data(),
                              image.data.size()};
  return agent::convert_image(view, options_.task.image_width, options_.task.image_height,
                              &sample->image);
}

void ObservationAssemblerNode::offer(agent::AssemblerSample sample, const ros::Time& stamp) {
  sample.stamp = stamp.isZero() ? 0.0 : stamp.toSec();
  sample.age = stamp.isZero() ? 0.0 : (ros::Time::now() - stamp).toSec();
  const double now = wall_now();
  if (!assembler_.taking_samples(now)) {
    ROS_DEBUG("observation_assembler: sample dropped while the robot is reset");
    return;
  }
  const std::string why = assembler_.add_sample(std::move(sample), now);
  if (!why.empty()) {
    ROS_WARN_THROTTLE(kThrottle, "observation_assembler: %s", why.c_str());
    return;
  }
  publish_ready();
}

void ObservationAssemblerNode::on_image_and_joints(const sensor_msgs::ImageConstPtr& image,
                                                   const sensor_msgs::JointStateConstPtr& joints) {
  agent::AssemblerSample sample;
  std::string why = add_image(*image, &sample);
  if (why.empty()) {
    if (auto bad = joint_state_vector(*joints, options_.joint_names, options_.angle_joints,
                                      options_.joint_velocities, &sample.state))
      why = *bad;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!why.empty()) {
    ROS_ERROR_THROTTLE(kThrottle, "observation_assembler: sample dropped: %s", why.c_str());
    return;
  }
  offer(std::move(sample), image->header.stamp);
}

void ObservationAssemblerNode::on_image(const sensor_msgs::ImageConstPtr& image) {
  agent::AssemblerSample sample;
  const std::string why = add_image(*image, &sample);
  std::lock_guard<std::mutex> lock(mutex_);
  heard(*image_input_);
  if (!why.empty()) {
    ROS_ERROR_THROTTLE(kThrottle, "observation_assembler: image dropped: %s", why.c_str());
    return;
  }
  if (state_input_) {  // a Float64MultiArray state: the latest, if it is fresh
    if (!latest_array_ ||
        (ros::WallTime::now() - latest_array_->second).toSec() > options_.sync_tolerance) {
      ROS_WARN_THROTTLE(kThrottle,
                        "observation_assembler: image dropped: no state on %s within %.3f s "
                        "(~sync_tolerance)",
                        state_input_->topic.c_str(), options_.sync_tolerance);
      return;
    }
    sample.state = latest_array_->first;
  }
  offer(std::move(sample), image->header.stamp);
}

void ObservationAssemblerNode::on_joints(const sensor_msgs::JointStateConstPtr& joints) {
  agent::AssemblerSample sample;
  const auto why = joint_state_vector(*joints, options_.joint_names, options_.angle_joints,
                                      options_.joint_velocities, &sample.state);
  std::lock_guard<std::mutex> lock(mutex_);
  heard(*state_input_);
  if (why) {
    ROS_ERROR_THROTTLE(kThrottle, "observation_assembler: joint state dropped: %s", why->c_str());
    return;
  }
  offer(std::move(sample), joints->header.stamp);
}

void ObservationAssemblerNode::on_array(const std_msgs::Float64MultiArrayConstPtr& array) {
  std::vector<float> state(array->data.begin(), array->data.end());
  std::lock_guard<std::mutex> lock(mutex_);
  heard(*state_input_);
  if (image_input_) {
    latest_array_.emplace(std::move(state), ros::WallTime::now());
    return;
  }
  agent::AssemblerSample sample;
  sample.state = std::move(state);
  offer(std::move(sample), ros::Time());
}

void ObservationAssemblerNode::on_reward(const std_msgs::Float64ConstPtr& reward) {
  std::lock_guard<std::mutex> lock(mutex_);
  heard(*reward_input_);
  const std::string why = assembler_.add_reward(reward->data);
  if (!why.empty()) {
    ROS_ERROR_THROTTLE(kThrottle, "observation_assembler: reward on %s refused: %s",
                       reward_input_->topic.c_str(), why.c_str());
    return;
  }
  publish_ready();
}

void ObservationAssemblerNode::on_episode_end(const std_msgs::BoolConstPtr& end) {
  std::lock_guard<std::mutex> lock(mutex_);
  assembler_.end_episode(end->data);
}

void ObservationAssemblerNode::publish_ready() {
  while (auto o = assembler_.take(wall_now())) {
    if (o->reward_missing) {
      ROS_WARN_THROTTLE(kThrottle,
                        "observation_assembler: no reward on %s for observation %lu within %.2f s "
                        "(~reward_timeout): reward 0",
                        reward_input_->topic.c_str(), static_cast<unsigned long>(o->seq),
                        options_.assembler.reward_timeout);
    }
    prospec::Observation msg;
    msg.header.stamp = o->stamp > 0 ? ros::Time(o->stamp) : ros::Time::now();
    msg.seq = o->seq;
    msg.episode = o->episode;
    msg.step = o->step;
    msg.first = o->first;
    msg.last = o->last;
    msg.terminal = o->terminal;
    msg.reward = o->reward;
    msg.discount = o->discount;
    msg.state = std::move(o->state);
    if (!o->image.empty()) {
      msg.image.header.stamp = msg.header.stamp;
      msg.image.width = static_cast<uint32_t>(options_.task.image_width);
      msg.image.height = static_cast<uint32_t>(options_.task.image_height);
      msg.image.encoding = "rgb8";
      msg.image.step = msg.image.width * 3;
      msg.image.data = std::move(o->image);
    }
    observation_pub_.publish(msg);
  }
  if (assembler_.reset_due()) {
    assembler_.reset_started();
    if (reset_thread_.joinable()) reset_thread_.join();  // the previous reset returned already
    reset_thread_ = std::thread([this] { reset_robot(); });
  }
}

// Blocking service call, on its own thread so that callbacks go on (and drop samples).
void ObservationAssemblerNode::reset_robot() {
  const std::string service = nh_.resolveName(options_.reset_service);
  std_srvs::Trigger trigger;
  bool ok = ros::service::waitForService(service, ros::Duration(options_.reset_timeout)) &&
            ros::service::call(service, trigger);
  if (!ok) {
    ROS_ERROR(
        "observation_assembler: reset service %s did not answer within %.1f s: the next "
        "episode starts without a reset",
        service.c_str(), options_.reset_timeout);
  } else if (!trigger.response.success) {
    ROS_ERROR("observation_assembler: reset service %s failed: %s", service.c_str(),
              trigger.response.message.c_str());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  assembler_.reset_done(wall_now());
}

void ObservationAssemblerNode::on_action(const ros::MessageEvent<prospec::Action const>& event) {
  const auto action = event.getConstMessage();
  if (!action_filter_.allows(event.getPublisherName())) {
    const std::string line = action_filter_.refuse(
        "action for seq " + std::to_string(action->seq), event.getPublisherName(),
        private_nh_.resolveName("allowed_action_publishers"));
    ROS_WARN_THROTTLE(kThrottle, "observation_assembler: %s", line.c_str());
    return;
  }
  const auto& t = options_.task;
  const std::string problem = action_problem(action->values, t);
  if (!problem.empty()) {
    ROS_ERROR_THROTTLE(kThrottle, "observation_assembler: refused action for seq %lu: %s",
                       static_cast<unsigned long>(action->seq), problem.c_str());
    return;
  }
  const bool clipped = action_out_of_bounds(action->values, t);
  std::vector<double> values(action->values.size());
  for (int i = 0; i < t.action_dim; ++i)
    values[i] = std::clamp<double>(action->values[i], t.action_low[i], t.action_high[i]);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!assembler_.accept_action(action->seq)) {
      ROS_DEBUG(
          "observation_assembler: action for seq %lu not sent (stale, unknown or after the "
          "episode's last observation)",
          static_cast<unsigned long>(action->seq));
      return;
    }
  }
  if (clipped)
    ROS_WARN_THROTTLE(kThrottle,
                      "observation_assembler: action for seq %lu outside the bounds: clipped",
                      static_cast<unsigned long>(action->seq));
  if (command_pub_) {
    std_msgs::Float64MultiArray command;
    command.data = values;
    command_pub_.publish(command);
  }
  if (trajectory_pub_) {
    trajectory_msgs::JointTrajectory trajectory;
    trajectory.header.stamp = ros::Time::now();
    trajectory.joint_names = options_.command_joint_names;
    trajectory.points.resize(1);
    trajectory.points[0].positions = values;
    trajectory.points[0].time_from_start = ros::Duration(options_.trajectory_time_from_start);
    trajectory_pub_.publish(trajectory);
  }
}

bool ObservationAssemblerNode::on_describe(prospec::DescribeTask::Request&,
                                           prospec::DescribeTask::Response& res) {
  fill_describe_response(options_.task, /*lock_step=*/false, res);
  return true;
}

void ObservationAssemblerNode::on_timer(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  publish_ready();  // a sample whose reward did not come in time
  const auto now = ros::WallTime::now();
  for (auto& input : inputs_) {
    if (!input.said_silent && options_.input_timeout > 0 &&
        (now - input.last).toSec() > options_.input_timeout) {
      ROS_ERROR("observation_assembler: no message on %s for %.1f s (~input_timeout)",
                input.topic.c_str(), options_.input_timeout);
      input.said_silent = true;
    }
  }
}

}  // namespace prospec::ros_bridge
