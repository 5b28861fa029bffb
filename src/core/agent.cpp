#include "prospec/core/agent.h"

#include <sstream>

#include "prospec/core/config_field.h"
#include "prospec/core/error_text.h"
#include "prospec/core/updates_due.h"

namespace prospec::core {
namespace {

void write_string(torch::serialize::OutputArchive& archive, const char* key,
                  const std::string& value) {
  archive.write(key, c10::IValue(value));
}

std::string read_string(torch::serialize::InputArchive& archive, const char* key) {
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isString()) {
    throw CheckpointError(std::string("checkpoint: missing '") + key + "'");
  }
  return value.toStringRef();
}

torch::serialize::InputArchive open_archive(const std::string& dir, const std::string& file) {
  const auto path = existing_checkpoint_file(dir, file);
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const std::exception& e) {
    throw CheckpointError("checkpoint '" + dir + "': " + file +
                          " cannot be read (truncated or corrupt)");
  }
  return archive;
}

Config stored_config(torch::serialize::InputArchive& archive, const std::string& dir) {
  c10::IValue version;
  if (!archive.try_read("format_version", version) || !version.isInt() ||
      version.toInt() != kCheckpointFormatVersion) {
    throw CheckpointError("checkpoint '" + dir + "': not a prospec checkpoint of format version " +
                          std::to_string(kCheckpointFormatVersion));
  }
  try {
    return parse_config(read_string(archive, "config"));
  } catch (const ConfigError& e) {
    throw CheckpointError("checkpoint '" + dir + "': its config is invalid: " + e.what());
  }
}

// The checkpoint must be for the same problem and networks: every key a checkpoint fixes.
void check_compatible(const Config& stored, const Config& mine, const std::string& dir) {
  for (const auto& field : config_fields()) {
    if (field.checkpoint != CheckpointRule::kMustMatch) continue;
    const auto theirs = field.get(stored), ours = field.get(mine);
    if (theirs != ours) {
      throw CheckpointError("checkpoint '" + dir + "' does not match this agent: its " +
                            field.dotted_key() + " is " + config_value_text(theirs) +
                            ", this agent's " + config_value_text(ours));
    }
  }
}

}  // namespace

Agent::Agent(const Config& config, const AgentSpec& spec)
    : config_(config),
      spec_(spec),
      learner_(std::make_unique<Learner>(config, spec)),
      acting_(std::make_unique<ActingModel>(config, spec)) {
  learner_->set_abandon_flag(&abandon_);
  acting_->sync_from(*learner_);
}

Agent::StreamObservation& Agent::stream_state(int stream) {
  if (stream < 0 || stream >= ReplayBuffer::kMaxStreams) {
    throw std::invalid_argument("Agent: stream " + std::to_string(stream) + " is outside [0, " +
                                std::to_string(ReplayBuffer::kMaxStreams) + ")");
  }
  if (static_cast<size_t>(stream) >= streams_.size()) streams_.resize(stream + 1);
  auto& s = streams_[stream];
  if (config_.pixels() && !s.frames) {
    s.frames = std::make_unique<FrameStack>(config_.env.frame_stack, config_.env.render_size,
                                            config_.env.render_size);
  }
  return s;
}

void Agent::remember(const AgentObservation& obs, bool first, int stream) {
  auto& s = stream_state(stream);
  if (s.frames) {
    first ? s.frames->reset(obs.image) : s.frames->push(obs.image);
  } else {
    if (obs.state.size() != static_cast<size_t>(spec_.state_dim)) {
      throw std::invalid_argument("Agent: state has " + std::to_string(obs.state.size()) +
                                  " values, expected " + std::to_string(spec_.state_dim));
    }
    s.state = torch::tensor(obs.state, torch::kFloat32);
  }
}

void Agent::begin_episode(const AgentObservation& obs, int stream) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  stream_state(stream);                       // validates the stream first
  learner_->replay().add_first(obs, stream);  // validates the observation first
  remember(obs, true, stream);
}

void Agent::begin_evaluation_episode(const AgentObservation& obs, int stream) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  remember(obs, true, stream);
}

void Agent::observe_evaluation(const AgentObservation& next, int stream) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  remember(next, false, stream);
}

torch::Tensor Agent::current_observation(int stream) {
  auto& s = stream_state(stream);
  if (s.frames) {
    if (s.frames->empty()) throw std::logic_error("Agent::act before begin_episode()");
    return s.frames->stacked();
  }
  if (!s.state.defined()) throw std::logic_error("Agent::act before begin_episode()");
  return s.state;
}

ActResult Agent::act(bool deterministic, bool with_planner, int stream) {
  return std::move(act({ActRequest{stream, deterministic, with_planner}}).front());
}

std::vector<ActResult> Agent::act(const std::vector<ActRequest>& requests) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  std::vector<torch::Tensor> observations;
  for (size_t i = 0; i < requests.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (requests[j].stream == requests[i].stream) {
        throw std::invalid_argument("Agent::act: stream " + std::to_string(requests[i].stream) +
                                    " asked twice");
      }
    }
    observations.push_back(current_observation(requests[i].stream));  // validates first
  }
  std::vector<ActResult> results(requests.size());
  const bool exploring = progress_.agent_steps < config_.initial_random_agent_steps();
  // Collecting data by the policy's own draw until prospec.planner_start_env_steps.
  const bool planning_started = progress_.env_steps >= config_.prospec.planner_start_env_steps;
  auto plans = [&](const ActRequest& r) {
    return r.with_planner && (r.deterministic || planning_started);
  };
  std::vector<bool> done(requests.size(), false);
  for (size_t i = 0; i < requests.size(); ++i) {
    if (requests[i].deterministic || !exploring) continue;
    results[i].action = acting_->random_action();
    done[i] = true;
  }
  // One batch per mode, in the order the modes first appear.
  for (size_t i = 0; i < requests.size(); ++i) {
    if (done[i]) continue;
    std::vector<size_t> group;
    for (size_t j = i; j < requests.size(); ++j) {
      if (!done[j] && requests[j].deterministic == requests[i].deterministic &&
          plans(requests[j]) == plans(requests[i])) {
        group.push_back(j);
      }
    }
    std::vector<torch::Tensor> batch;
    for (size_t j : group) batch.push_back(observations[j]);
    auto acted =
        acting_->act_batch(torch::stack(batch), requests[i].deterministic, plans(requests[i]));
    for (size_t g = 0; g < group.size(); ++g) {
      results[group[g]] = std::move(acted[g]);
      done[group[g]] = true;
    }
  }
  return results;
}

void Agent::observe(const std::vector<double>& action, double reward, double discount,
                    const AgentObservation& next, bool last, int stream) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  stream_state(stream);  // validates the stream first
  std::vector<float> a(action.begin(), action.end());
  learner_->replay().add(a, reward, discount, next, last, stream);  // validates first
  remember(next, false, stream);
  ++progress_.agent_steps;
  progress_.env_steps += config_.env.action_repeat;
  if (last) ++progress_.episodes;
}

bool Agent::ready_to_update() const {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  return progress_.agent_steps >= config_.first_update_agent_steps();
}

std::map<std::string, double> Agent::update() {
  if (!ready_to_update()) return {};
  const auto p = progress();
  // The updates due after the transitions stored (updates_due.h, as agent::LearnerSchedule
  // counts them): updates_per_step
  // per call, and one more after a resume from a checkpoint written when an update had been
  // abandoned (a stop); at most 2 x updates_per_step per call, so a resume with a larger
  // updates_per_step catches up gradually.
  const int64_t per_step = config_.sac.updates_per_step;
  const int64_t due = updates_due(p.agent_steps, config_.first_update_agent_steps(), per_step);
  std::map<std::string, double> stats;
  for (int64_t i = 0; i < 2 * per_step && learner_->update_count() < due; ++i) {
    stats = learner_->update(p.env_steps);
  }
  return stats;
}

torch::Tensor Agent::latent_now(int stream) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  return acting_->encode(current_observation(stream)).squeeze(0);
}

torch::Tensor Agent::imagine(const torch::Tensor& z0, const torch::Tensor& actions) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  return acting_->imagine(z0, actions);
}

void Agent::sync() {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  acting_->sync_from(*learner_);
}

TrainingProgress Agent::progress() const {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  return progress_;
}

void Agent::save_checkpoint(const std::string& dir, bool with_replay,
                            const std::function<void(const std::string&)>& write_extra,
                            bool keep_previous) const {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  write_checkpoint_atomically(
      dir,
      [&](const std::string& tmp) {
        torch::serialize::OutputArchive archive;
        archive.write("format_version", c10::IValue(int64_t{kCheckpointFormatVersion}));
        write_string(archive, "config", to_yaml(config_));
        torch::serialize::OutputArchive learner, acting;
        learner_->save(learner);
        acting_->save(acting);
        archive.write("learner", learner);
        archive.write("acting", acting);
        archive.write("progress", torch::tensor({progress_.agent_steps, progress_.env_steps,
                                                 progress_.episodes},
                                                torch::kInt64));
        save_archive(archive, tmp + "/" + kCheckpointStateFile);
        if (with_replay) {
          torch::serialize::OutputArchive replay;
          learner_->replay().save(replay);
          save_archive(replay, tmp + "/" + kCheckpointReplayFile);
        }
        if (write_extra) write_extra(tmp);
      },
      keep_previous);
}

void Agent::load_checkpoint(const std::string& dir) {
  existing_checkpoint_file(dir, kCheckpointStateFile);  // "no such checkpoint" before the rest
  verify_checkpoint_files(dir);                         // every file as it was written
  auto archive = open_archive(dir, kCheckpointStateFile);
  check_compatible(stored_config(archive, dir), config_, dir);
  auto learner = std::make_unique<Learner>(config_, spec_);
  auto acting = std::make_unique<ActingModel>(config_, spec_);
  TrainingProgress progress;
  try {
    torch::serialize::InputArchive learner_archive, acting_archive;
    if (!archive.try_read("learner", learner_archive) ||
        !archive.try_read("acting", acting_archive)) {
      throw CheckpointError("checkpoint: learner or acting state missing");
    }
    learner->load(learner_archive);
    acting->load(acting_archive);
    torch::Tensor counters;
    archive.read("progress", counters);
    if (counters.numel() != 3) throw CheckpointError("checkpoint: bad progress");
    progress = {counters[0].item<int64_t>(), counters[1].item<int64_t>(),
                counters[2].item<int64_t>()};
    if (checkpoint_file_exists(dir, kCheckpointReplayFile)) {
      auto replay = open_archive(dir, kCheckpointReplayFile);
      learner->replay().load(replay);
    }
    acting->sync_from(*learner);
  } catch (const CheckpointError& e) {
    // The readers of checkpoint.h do not know the directory: name it; others already do.
    const std::string what = e.what(), prefix = "checkpoint: ";
    if (what.rfind(prefix, 0) != 0) throw;
    throw CheckpointError("checkpoint '" + dir +
                          "' cannot be loaded: " + what.substr(prefix.size()));
  } catch (const std::exception& e) {
    throw CheckpointError("checkpoint '" + dir + "' cannot be loaded: " + error_text(e));
  }
  learner->set_abandon_flag(&abandon_);
  std::lock_guard<std::mutex> lock(acting_mutex_);
  learner_.swap(learner);
  acting_.swap(acting);
  progress_ = progress;
  // The frame stacks belong to the episodes in progress, not to the checkpoint: each stream
  // starts a new episode with begin_episode().
  streams_.clear();
}

Config read_checkpoint_config(const std::string& dir) {
  auto archive = open_archive(dir, kCheckpointStateFile);
  return stored_config(archive, dir);
}

}  // namespace prospec::core
