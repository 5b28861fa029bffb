#include "prospec/ros/agent_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "prospec/Action.h"
#include "prospec/DescribeTask.h"
#include "prospec/agent/checkpoint_writer.h"
#include "prospec/agent/earlier_run.h"
#include "prospec/core/checkpoint.h"
#include "prospec/core/error_text.h"
#include "prospec/core/task_description.h"
#include "prospec/ros/task_description_conversions.h"

namespace prospec::ros_bridge {
namespace {

core::TaskDescription describe_task(ros::NodeHandle& nh, const std::string& service,
                                    double timeout) {
  auto client = nh.serviceClient<prospec::DescribeTask>(service);
  ROS_INFO("prospec_agent: waiting for the simulator's %s service",
           nh.resolveName(service).c_str());
  if (!client.waitForExistence(ros::Duration(timeout))) {
    throw std::runtime_error("no simulator: service " + nh.resolveName(service) +
                             " did not appear within " + std::to_string(timeout) + " s");
  }
  prospec::DescribeTask srv;
  if (!client.call(srv)) throw std::runtime_error("the describe service call failed");
  return to_task_description(srv.response);
}

// The node that provides `service` (resolved), from the master's system state; "" if unknown.
std::string service_provider(const std::string& service) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, true)) return "";
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeArray || payload.size() < 3) return "";
  XmlRpc::XmlRpcValue& services = payload[2];
  for (int i = 0; i < services.size(); ++i) {
    if (services[i].size() < 2 || static_cast<std::string>(services[i][0]) != service) continue;
    XmlRpc::XmlRpcValue& providers = services[i][1];
    if (providers.size() > 0) return static_cast<std::string>(providers[0]);
  }
  return "";
}

std::vector<std::string> observation_publishers(const std::string& simulator,
                                                std::vector<std::string> extra) {
  if (!simulator.empty()) extra.insert(extra.begin(), simulator);
  return extra;
}

// Two simulators feed one agent only if they run the same task the same way.
void check_same_task(const core::TaskDescription& first, const core::TaskDescription& other,
                     const std::string& name) {
  if (other.task != first.task || other.action_dim != first.action_dim ||
      other.state_dim != first.state_dim || other.action_repeat != first.action_repeat ||
      other.image_width != first.image_width || other.image_height != first.image_height ||
      other.body_names != first.body_names) {
    throw std::runtime_error(
        "simulator " + name + " runs " + other.task + " (action repeat " +
        std::to_string(other.action_repeat) + ", " + std::to_string(other.image_width) + "x" +
        std::to_string(other.image_height) + "), unlike the first simulator's " + first.task +
        " (action repeat " + std::to_string(first.action_repeat) + ", " +
        std::to_string(first.image_width) + "x" + std::to_string(first.image_height) + ")");
  }
}

// resume:=latest: the newest autosave whose files verify, else the generation before it (said
// in one line); a run dir with neither starts fresh. A corrupt autosave with no usable previous
// one is refused (CheckpointError), not silently replaced by a fresh start.
std::string resolve_resume(const std::string& resume, const std::string& run_dir) {
  if (resume != "latest") return resume;
  const auto autosave = agent::autosave_dir(run_dir).string();
  const auto previous = core::previous_generation(autosave);
  if (!std::filesystem::exists(std::filesystem::path(autosave) / core::kCheckpointStateFile) &&
      !std::filesystem::exists(std::filesystem::path(previous) / core::kCheckpointStateFile)) {
    ROS_INFO("prospec_agent: resume:=latest but %s holds no autosave: starting fresh",
             autosave.c_str());
    return "";
  }
  std::string note;
  const auto chosen = core::checkpoint_to_resume(autosave, &note);
  if (!note.empty()) ROS_WARN("prospec_agent: resume:=latest: %s", note.c_str());
  return chosen;
}

}  // namespace

AgentNode::AgentNode(ros::NodeHandle nh, ros::NodeHandle private_nh, AgentNodeOptions options)
    : options_(std::move(options)),
      nh_(nh),
      private_nh_(private_nh),
      service_nh_(private_nh),
      diagnostics_(nh, private_nh) {
  service_nh_.setCallbackQueue(&service_queue_);
  if (options_.simulators.empty()) {
    streams_.push_back(std::make_unique<Stream>());
  } else {
    for (const auto& name : options_.simulators) {
      streams_.push_back(std::make_unique<Stream>());
      streams_.back()->name = name;
    }
  }
  for (size_t i = 0; i < streams_.size(); ++i) {
    const auto& name = streams_[i]->name;
    const std::string service = name.empty() ? options_.describe_service : name + "/describe";
    auto task = describe_task(nh_, service, options_.describe_timeout);
    if (i == 0) task_ = task;
    check_same_task(task_, task, name);
    const std::string simulator = service_provider(nh_.resolveName(service));
    if (simulator.empty()) {
      ROS_WARN("prospec_agent: cannot tell which node provides %s: observations only from %s",
               nh_.resolveName(service).c_str(),
               PublisherFilter(options_.allowed_observation_publishers).allowed_list().c_str());
    }
    streams_[i]->filter =
        PublisherFilter(observation_publishers(simulator, options_.allowed_observation_publishers));
    ROS_INFO("prospec_agent: %sobservations taken from %s (the simulator%s)",
             streams_.size() > 1 ? ("stream " + std::to_string(i) + ": ").c_str() : "",
             streams_[i]->filter.allowed_list().c_str(),
             options_.allowed_observation_publishers.empty()
                 ? "; more: ~allowed_observation_publishers"
                 : " and ~allowed_observation_publishers");
  }
  // One live run per run dir, taken before anything in it is read or moved.
  run_dir_lock_.emplace(options_.runtime.run_dir);
  const auto resume = resolve_resume(options_.resume, options_.runtime.run_dir);
  if (resume.empty()) {
    const auto earlier =
        agent::set_aside_earlier_run(options_.runtime.run_dir, std::chrono::system_clock::now());
    if (!earlier.empty()) {
      const auto autosave = agent::autosave_dir(earlier);
      const std::string how_on = std::filesystem::exists(autosave)
                                     ? " (resume:=" + autosave.string() + " goes on with it)"
                                     : "";
      ROS_INFO("prospec_agent: a fresh run: the earlier run in %s moved to %s whole%s",
               options_.runtime.run_dir.c_str(), earlier.c_str(), how_on.c_str());
    }
  }
  runtime_ =
      std::make_unique<agent::AgentRuntime>(options_.config, task_, options_.runtime, resume);
  if (!resume.empty()) {
    ROS_INFO("prospec_agent: resumed from %s at %lu agent steps, %lu updates", resume.c_str(),
             static_cast<unsigned long>(runtime_->agent_steps()),
             static_cast<unsigned long>(runtime_->updates()));
  }
  const auto p = runtime_->planner_params();
  ROS_INFO(
      "prospec_agent: %s from %s, %s learner, planner %s (k=%d, t=%d), %zu simulator%s, "
      "run dir %s",
      task_.task.c_str(), options_.config.env.observation.c_str(),
      options_.runtime.mode == agent::LearnerMode::kReproducible ? "reproducible" : "async",
      p.enabled ? "on" : "off", p.k, p.t, streams_.size(), streams_.size() > 1 ? "s" : "",
      runtime_->run_dir().c_str());
  for (auto& stream : streams_) {
    stream->action_pub = nh_.advertise<prospec::Action>(
        stream->name.empty() ? "action" : stream->name + "/action", 10);
  }
  marker_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("imagined_trajectories", 2);
  realised_pub_ =
      private_nh_.advertise<visualization_msgs::MarkerArray>("realised_trajectories", 2);
  stats_pub_ = private_nh_.advertise<prospec::TrainingStats>("training_stats", 10);
  camera_pub_ = image_transport::ImageTransport(private_nh_).advertise("camera", 2);
  save_srv_ = service_nh_.advertiseService("save_checkpoint", &AgentNode::on_save, this);
  load_srv_ = service_nh_.advertiseService("load_checkpoint", &AgentNode::on_load, this);
  set_planner_srv_ =
      service_nh_.advertiseService("set_planner_params", &AgentNode::on_set_planner, this);
  get_planner_srv_ =
      service_nh_.advertiseService("get_planner_params", &AgentNode::on_get_planner, this);
  pause_srv_ = service_nh_.advertiseService("pause_learning", &AgentNode::on_pause_learning, this);
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<prospec::AgentConfig>>(
      reconfigure_mutex_, service_nh_);
  prospec::AgentConfig ceiling = prospec::AgentConfig::__getMax__();
  // The service's ceilings, as the runtime checks them.
  const auto max = runtime_->planner_ceiling();
  ceiling.planner_k = max.k;
  ceiling.planner_t = max.t;
  reconfigure_->setConfigMax(ceiling);
  show_live_settings();
  reconfigure_->setCallback(
      [this](prospec::AgentConfig& config, uint32_t level) { on_reconfigure(config, level); });
  diagnostics_.set_task(task_.task, "agent", [this](auto& status) { on_diagnostics(status); });
  stats_timer_ = service_nh_.createWallTimer(ros::WallDuration(options_.stats_period),
                                             &AgentNode::on_stats_timer, this);
  progress_timer_ = service_nh_.createWallTimer(ros::WallDuration(options_.progress_period),
                                                &AgentNode::on_progress_timer, this);
  agent::ProgressContext progress;
  progress.total_env_steps = static_cast<uint64_t>(options_.config.train.total_env_steps);
  progress.pixels = options_.config.pixels();
  progress.device = options_.config.system.device;
  next_progress_episodes_ = static_cast<size_t>(options_.config.train.log_every_episodes);
  progress_ = std::make_unique<agent::ProgressReporter>(
      progress,
      agent::ProgressSample{ros::WallTime::now().toSec(),
                            runtime_->agent_steps() * task_.action_repeat, runtime_->updates()});
  // A message published before the simulator's subscription is connected is lost, and a
  // lock-step simulator would then wait for it forever: wait for the connections first.
  const auto deadline = ros::WallTime::now() + ros::WallDuration(options_.describe_timeout);
  for (auto& stream : streams_) {
    while (ros::ok() && stream->action_pub.getNumSubscribers() == 0 &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.01).sleep();
    }
    if (stream->action_pub.getNumSubscribers() == 0) {
      ROS_WARN("prospec_agent: nobody subscribes to %s yet", stream->action_pub.getTopic().c_str());
    }
  }
  resend_timer_ = service_nh_.createWallTimer(ros::WallDuration(options_.resend_after),
                                              &AgentNode::on_resend_timer, this);
  private_nh_.setParam("busy_until", 0.0);
  busy_timer_ =
      service_nh_.createWallTimer(ros::WallDuration(0.5), &AgentNode::on_busy_timer, this);
  rounds_ = std::make_unique<agent::ObservationRounds<prospec::Observation::ConstPtr>>(
      static_cast<int>(streams_.size()), options_.runtime.mode == agent::LearnerMode::kReproducible,
      options_.stream_timeout, kMaxPending);
  // Subscribed last: the simulators' latched observations may arrive at once.
  for (size_t i = 0; i < streams_.size(); ++i) connect_stream(*streams_[i], static_cast<int>(i));
}

void AgentNode::connect_stream(Stream& stream, int index) {
  const std::string topic = stream.name.empty() ? "observation" : stream.name + "/observation";
  using Event = const ros::MessageEvent<prospec::Observation const>&;
  const boost::function<void(Event)> callback = [this, index](Event event) {
    on_observation(event, index);
  };
  stream.sub = nh_.subscribe<Event>(topic, 100, callback, ros::VoidConstPtr(),
                                    ros::TransportHints().tcpNoDelay());
}

AgentNode::~AgentNode() {
  for (auto& stream : streams_) stream->sub.shutdown();
  if (runtime_) runtime_->shutdown();
}

void AgentNode::spin(const std::function<bool()>& stop_requested) {
  // Two service threads: a long load or save does not hold up get_planner_params.
  ros::AsyncSpinner service_spinner(2, &service_queue_);
  service_spinner.start();
  // ros::spin()'s loop (observations: this is the acting thread), which also ends on a stop
  // request or when training is done. Not ros::requestShutdown(): roscpp's shutdown also shuts
  // rosconsole down, and every line after it (these below, an autosave's error) went nowhere.
  // Between callbacks it checks whether a round waiting for a silent stream has waited long
  // enough.
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  while (ros::ok() && !finished_ && !(stop_requested && stop_requested())) {
    queue->callAvailable(ros::WallDuration(0.1));
    if (!finished_) act_when_ready();
  }
  service_spinner.stop();
  for (auto& stream : streams_) stream->sub.shutdown();
  const bool autosave = options_.runtime.save_on_shutdown;
  ROS_INFO("prospec_agent: shutting down%s", autosave ? " (autosaving)" : "");
  runtime_->shutdown();
  const std::string saved =
      autosave ? ", autosaved to " + agent::autosave_dir(runtime_->run_dir()).string() : "";
  ROS_INFO("prospec_agent: stopped at %lu agent steps%s",
           static_cast<unsigned long>(runtime_->agent_steps()), saved.c_str());
}

void AgentNode::report_notes(const agent::Decision& d) {
  // One throttle per kind (each macro call site throttles on its own), so a burst of one kind
  // does not hide another.
  for (const auto& note : d.notes) {
    const char* text = note.text.c_str();
    switch (note.kind) {
      case agent::NoteKind::kRefused:
        ROS_WARN_THROTTLE(2.0, "prospec_agent: %s", text);
        break;
      case agent::NoteKind::kDropped:
        ROS_WARN_THROTTLE(2.0, "prospec_agent: %s", text);
        break;
      case agent::NoteKind::kStream:
        ROS_WARN_THROTTLE(2.0, "prospec_agent: %s", text);
        break;
      case agent::NoteKind::kAutosave:
        ROS_WARN_THROTTLE(2.0, "prospec_agent: %s", text);
        break;
      case agent::NoteKind::kLearner:
        ROS_WARN_THROTTLE(2.0, "prospec_agent: %s", text);
        break;
    }
  }
}

void AgentNode::answer(int stream, const prospec::Observation& msg,
                       const std::vector<double>& action) {
  auto& s = *streams_[stream];
  prospec::Action out;
  out.header.stamp = msg.header.stamp;
  out.seq = msg.seq;
  out.values.assign(action.begin(), action.end());
  s.action_pub.publish(out);
  std::lock_guard<std::mutex> lock(answer_mutex_);
  s.last_answer = out;
  s.last_answer_time = ros::WallTime::now();
  s.resent = false;
}

// Lock-step safety net: if no observation at all came from a simulator for resend_after seconds
// after its answer (the answer was lost, e.g. the simulator restarted its subscription), send
// it once more.
void AgentNode::on_resend_timer(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(answer_mutex_);
  for (auto& stream : streams_) {
    auto& s = *stream;
    if (!s.last_answer || s.resent ||
        (ros::WallTime::now() - s.last_answer_time).toSec() < options_.resend_after) {
      continue;
    }
    ROS_WARN("prospec_agent: no observation for %.1f s after answering seq %lu%s: sending it again",
             options_.resend_after, static_cast<unsigned long>(s.last_answer->seq),
             s.name.empty() ? "" : (" of " + s.name).c_str());
    s.action_pub.publish(*s.last_answer);
    s.resent = true;
  }
}

void AgentNode::neutral_answer(int stream, const prospec::Observation& msg) {
  answer(stream, msg, core::neutral_action(task_));
}

void AgentNode::on_observation(const ros::MessageEvent<prospec::Observation const>& event,
                               int stream) {
  const prospec::Observation::ConstPtr msg = event.getConstMessage();
  const std::string& publisher = event.getPublisherName();
  auto& s = *streams_[stream];
  if (!s.filter.allows(publisher)) {  // before anything: it changes nothing
    const std::string line =          // counted whether or not the throttle prints it
        s.filter.refuse("observation " + std::to_string(msg->seq), publisher,
                        private_nh_.resolveName("allowed_observation_publishers"));
    ROS_WARN_THROTTLE(2.0, "prospec_agent: %s", line.c_str());
    return;
  }
  last_observation_.store(ros::WallTime::now().toSec());
  {
    // Something came after the last answer: it was not lost (answering may take long while
    // the learner catches up, which is no reason to resend).
    std::lock_guard<std::mutex> lock(answer_mutex_);
    s.resent = true;
    if (s.last_answer && s.last_answer->seq == msg->seq) {
      // The simulator published the observation answered last again (our answer was late or
      // lost): the same answer again, at once and outside any round, so that a re-send never
      // takes the place of the stream's next observation in a round. The runtime would give
      // the same answer (it remembers what was answered last) and change nothing.
      ROS_DEBUG("prospec_agent: observation %lu came again: the same answer again",
                static_cast<unsigned long>(msg->seq));
      s.action_pub.publish(*s.last_answer);
      return;
    }
  }
  const auto offered = rounds_->offer(stream, msg->seq, msg, ros::WallTime::now().toSec());
  if (offered.rejoined) {
    ROS_INFO("prospec_agent: simulator %s is back (observation %lu): it rejoins the rounds",
             s.name.c_str(), static_cast<unsigned long>(msg->seq));
  }
  if (offered.dropped > 0) {
    ROS_WARN_THROTTLE(2.0,
                      "prospec_agent: %zu observations of %s wait for their round: "
                      "dropping the oldest",
                      offered.dropped, s.name.c_str());
  }
  act_when_ready();
}

void AgentNode::act_when_ready() {
  while (!finished_ && act_on_round()) {
  }
}

bool AgentNode::act_on_round() {
  auto round = rounds_->next_round(ros::WallTime::now().toSec());
  if (!round) return false;
  for (int i : round->left) {
    runtime_->stream_left(i);
    ROS_WARN(
        "prospec_agent: no observation from simulator %s for %.1f s: the other "
        "simulators go on without it until it publishes again",
        streams_[i]->name.c_str(), options_.stream_timeout);
  }
  act_on(round->streams);
  return true;
}

void AgentNode::act_on(const std::vector<int>& streams) {
  std::vector<agent::AgentInput> inputs;
  std::vector<prospec::Observation::ConstPtr> messages;
  for (int i : streams) {
    auto msg = rounds_->take(i, ros::WallTime::now().toSec());
    agent::AgentInput input;
    if (auto problem = to_agent_input(*msg, input)) {
      if (options_.config.pixels()) {
        // Unusable as data, but a lock-step simulator waits for an answer: the runtime breaks
        // the episode segment and answers with a neutral action.
        auto d = runtime_->refuse(msg->seq, *problem, i);
        report_notes(d);
        if (d.answer) answer(i, *msg, d.action);
        continue;
      }
      input.image.clear();  // state mode: the image is not used
    }
    input.stream = i;
    inputs.push_back(std::move(input));
    messages.push_back(msg);
  }
  if (inputs.empty()) return;
  std::vector<agent::Decision> decisions;
  struct Busy {  // the simulator's resend warning waits while this round is under way
    std::atomic<double>& since;
    ~Busy() { since.store(0); }
  } busy{busy_since_};
  busy_since_.store(ros::WallTime::now().toSec());
  try {
    decisions = runtime_->on_observations(inputs);
  } catch (const std::exception& e) {
    ROS_DEBUG("prospec_agent: observation %lu failed: %s",
              static_cast<unsigned long>(messages.front()->seq), core::error_detail(e).c_str());
    ROS_ERROR_THROTTLE(2.0, "prospec_agent: observation %lu failed: %s",
                       static_cast<unsigned long>(messages.front()->seq),
                       core::error_text(e).c_str());
    for (size_t j = 0; j < inputs.size(); ++j) neutral_answer(inputs[j].stream, *messages[j]);
    return;
  }
  for (size_t j = 0; j < decisions.size(); ++j) {
    const auto& d = decisions[j];
    const auto& msg = *messages[j];
    if (d.repeated) {
      // The simulator had no answer in time and published it again: answered again, the same.
      ROS_DEBUG("prospec_agent: observation %lu came again: the same answer again",
                static_cast<unsigned long>(msg.seq));
      if (d.answer) answer(d.stream, msg, d.action);
      continue;
    }
    report_notes(d);
    if (d.answer) answer(d.stream, msg, d.action);
    if (d.stream != 0) continue;
    // Stream 0's camera image on its own topic, for rviz's Image display.
    if (!msg.image.data.empty() && camera_pub_.getNumSubscribers() > 0) {
      camera_pub_.publish(msg.image);
    }
    if (!d.candidates.empty() && ++planner_actions_ % options_.markers_every == 0 &&
        marker_pub_.getNumSubscribers() > 0) {
      marker_pub_.publish(to_marker_array(d.candidates, msg.header.stamp, options_.markers));
    }
    if (!d.realised.empty() && ++realised_tracks_ % options_.markers_every == 0 &&
        realised_pub_.getNumSubscribers() > 0) {
      realised_pub_.publish(
          to_realised_marker_array(d.realised, msg.header.stamp, options_.markers));
    }
  }
  progress_if_due();
  finish_if_done(runtime_->agent_steps() * task_.action_repeat);
}

// prospec_train's progress line: every train.log_every_episodes training episodes (acting thread).
void AgentNode::progress_if_due() {
  const size_t episodes = runtime_->training_episodes();
  if (episodes < next_progress_episodes_) return;
  const auto every = static_cast<size_t>(options_.config.train.log_every_episodes);
  next_progress_episodes_ = (episodes / every + 1) * every;
  print_progress();
}

void AgentNode::print_progress() {
  std::lock_guard<std::mutex> lock(progress_mutex_);
  print_progress_locked();
}

void AgentNode::print_progress_locked() {
  const auto returns = runtime_->episode_returns();
  auto& context = progress_->context();
  context.episodes = returns.size();
  context.last_return = returns.empty() ? NAN : returns.back();
  context.last_eval = runtime_->last_evaluation_return();
  context.activity = runtime_->activity();
  const double wall = ros::WallTime::now().toSec();
  const agent::ProgressSample now{wall, runtime_->agent_steps() * task_.action_repeat,
                                  runtime_->updates()};
  ROS_INFO("prospec_agent: %s", progress_->line(now).c_str());
  if (auto estimate = progress_->estimate()) ROS_INFO("prospec_agent: %s", estimate->c_str());
  last_progress_wall_ = wall;
}

// prospec_train's end: at train.total_env_steps the final evaluation, then the checkpoint.
void AgentNode::finish_if_done(uint64_t env_steps) {
  if (finished_ || !options_.exit_when_done ||
      env_steps < static_cast<uint64_t>(options_.config.train.total_env_steps)) {
    return;
  }
  runtime_->finish_run();  // idempotent; again after a checkpoint load has cleared it
  if (!final_evaluation_requested_) {
    final_evaluation_requested_ = true;
    ROS_INFO(
        "prospec_agent: training done at %lu env steps; the final evaluation, then the "
        "final checkpoint",
        static_cast<unsigned long>(env_steps));
  }
  if (!runtime_->final_evaluation_done()) return;
  finished_ = true;
  const auto final_dir = (std::filesystem::path(runtime_->run_dir()) / "final").string();
  auto saved = runtime_->save_checkpoint(final_dir, false);
  ROS_INFO("prospec_agent: final evaluation done; final checkpoint: %s", saved.message.c_str());
  // finished_ ends spin() after this callback.
}

bool AgentNode::on_save(prospec::SaveCheckpoint::Request& req,
                        prospec::SaveCheckpoint::Response& res) {
  auto r = runtime_->save_checkpoint(req.path, req.include_replay);
  res.success = r.success;
  res.message = r.message;
  res.path = r.success ? r.path : "";
  if (r.success) {
    ROS_INFO("prospec_agent: %s to %s", r.message.c_str(), r.path.c_str());
  } else {
    ROS_DEBUG("prospec_agent: save_checkpoint: %s", r.detail.c_str());
    ROS_WARN("prospec_agent: save_checkpoint: %s", r.message.c_str());
  }
  return true;
}

bool AgentNode::on_load(prospec::LoadCheckpoint::Request& req,
                        prospec::LoadCheckpoint::Response& res) {
  auto r = runtime_->load_checkpoint(req.path);
  res.success = r.success;
  res.message = r.message;
  res.agent_steps = r.agent_steps;
  if (r.success) {
    ROS_INFO("prospec_agent: %s from %s", r.message.c_str(), req.path.c_str());
  } else {
    ROS_DEBUG("prospec_agent: load_checkpoint: %s", r.detail.c_str());
    ROS_WARN("prospec_agent: load_checkpoint: %s", r.message.c_str());
  }
  return true;
}

bool AgentNode::on_set_planner(prospec::SetPlannerParams::Request& req,
                               prospec::SetPlannerParams::Response& res) {
  auto r = runtime_->set_planner_params(req.k, req.t);
  res.success = r.success;
  res.message = r.message;
  res.k = r.params.k;
  res.t = r.params.t;
  if (r.success) {
    ROS_INFO("prospec_agent: planner %s", r.message.c_str());
    show_live_settings();
  } else {
    ROS_WARN("prospec_agent: set_planner_params %s", r.message.c_str());
  }
  return true;
}

void AgentNode::on_reconfigure(prospec::AgentConfig& config, uint32_t) {
  if (config.learning_paused != runtime_->learning_paused()) {
    runtime_->pause_learning(config.learning_paused);
    ROS_INFO("prospec_agent: learning %s (reconfigure)",
             config.learning_paused ? "paused" : "resumed");
  }
  if (config.planner_acting != runtime_->planning()) {
    const std::string refused = runtime_->set_planning(config.planner_acting);
    if (refused.empty()) {
      ROS_INFO("prospec_agent: training steps act with %s (reconfigure)",
               config.planner_acting ? "the planner" : "the policy alone");
    } else {
      ROS_WARN("prospec_agent: reconfigure %s", refused.c_str());
    }
    config.planner_acting = runtime_->planning();
  }
  if (config.eval_every_env_steps != runtime_->evaluation_every()) {
    const std::string refused = runtime_->set_evaluation_every(config.eval_every_env_steps);
    if (refused.empty()) {
      ROS_INFO("prospec_agent: evaluations every %d env steps from now on (reconfigure)",
               config.eval_every_env_steps);
    } else {
      ROS_WARN("prospec_agent: reconfigure %s", refused.c_str());
    }
    config.eval_every_env_steps = static_cast<int>(runtime_->evaluation_every());
  }
  const auto now = runtime_->planner_params();
  if (config.planner_k == now.k && config.planner_t == now.t) return;  // nothing to change
  const auto r = runtime_->set_planner_params(config.planner_k, config.planner_t);
  if (r.success) {
    ROS_INFO("prospec_agent: planner %s (reconfigure)", r.message.c_str());
  } else {
    ROS_WARN("prospec_agent: reconfigure %s", r.message.c_str());
  }
  config.planner_k = r.params.k;  // what holds now: a refused change shows the values kept
  config.planner_t = r.params.t;
}

void AgentNode::show_live_settings() {
  const auto p = runtime_->planner_params();
  prospec::AgentConfig config = prospec::AgentConfig::__getDefault__();
  config.planner_k = p.k;
  config.planner_t = p.t;
  config.learning_paused = runtime_->learning_paused();
  config.planner_acting = runtime_->planning();
  config.eval_every_env_steps = static_cast<int>(runtime_->evaluation_every());
  reconfigure_->updateConfig(config);
}

bool AgentNode::on_pause_learning(std_srvs::SetBool::Request& req,
                                  std_srvs::SetBool::Response& res) {
  runtime_->pause_learning(req.data);
  res.success = true;
  res.message = req.data ? "learning paused: acting goes on, no updates"
                         : "learning resumed: the updates owed run first";
  ROS_INFO("prospec_agent: %s", res.message.c_str());
  show_live_settings();
  return true;
}

bool AgentNode::on_get_planner(prospec::GetPlannerParams::Request&,
                               prospec::GetPlannerParams::Response& res) {
  const auto p = runtime_->planner_params();
  res.k = p.k;
  res.t = p.t;
  res.enabled = p.enabled;
  return true;
}

void AgentNode::on_busy_timer(const ros::WallTimerEvent&) {
  // Only after a second inside one round: normal answers take milliseconds, and a param write
  // is a call to the master.
  const double since = busy_since_.load(), now = ros::WallTime::now().toSec();
  const bool busy = since > 0 && now - since > 1.0;
  if (busy) {
    private_nh_.setParam("busy_until", now + 1.5);
  } else if (said_busy_) {
    private_nh_.setParam("busy_until", 0.0);
  }
  said_busy_ = busy;
}

void AgentNode::on_stats_timer(const ros::WallTimerEvent&) {
  auto record = runtime_->report(true);
  stats_pub_.publish(to_stats_message(record, ros::Time(record.sim_time)));
  {
    std::lock_guard<std::mutex> lock(health_mutex_);
    last_stats_ = record;
  }
  diagnostics_.update();  // at most every ~diagnostic_period s (the updater's own)
}

void AgentNode::on_diagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  agent::AgentHealthInputs in;
  {
    std::lock_guard<std::mutex> lock(health_mutex_);
    in.stats = last_stats_;
  }
  const double last = last_observation_.load();
  if (last > 0) in.since_observation = ros::WallTime::now().toSec() - last;
  in.learner_error = runtime_->learner_error();
  in.paused = runtime_->learning_paused();
  in.evaluating = runtime_->evaluating();
  in.random_env_steps = static_cast<double>(options_.config.sac.initial_random_env_steps);
  in.done = options_.config.train.total_env_steps > 0 &&
            in.stats.env_steps >= static_cast<uint64_t>(options_.config.train.total_env_steps);
  const agent::Health h = agent::assess_agent_health(in, options_.health);
  using diagnostic_msgs::DiagnosticStatus;
  const auto level = h.level == agent::HealthLevel::kError  ? DiagnosticStatus::ERROR
                     : h.level == agent::HealthLevel::kWarn ? DiagnosticStatus::WARN
                                                            : DiagnosticStatus::OK;
  status.summary(level, h.message);
  for (const auto& [name, value] : h.values) status.add(name, value);
}

// Between the episodes' lines, one when none came in the last progress_period s: a slow or
// stalled run (a long pixel episode, a silent simulator) says how it stands.
void AgentNode::on_progress_timer(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(progress_mutex_);
  if (ros::WallTime::now().toSec() - last_progress_wall_ < options_.progress_period) return;
  print_progress_locked();
}

}  // namespace prospec::ros_bridge
