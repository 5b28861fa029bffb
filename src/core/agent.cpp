#include "prospec/core/agent.h"

#include <sstream>

#include "prospec/core/config_field.h"
#include "prospec/core/error_text.h"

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
  if (config.pixels()) {
    frames_ = std::make_unique<FrameStack>(config.env.frame_stack, config.env.render_size,
                                           config.env.render_size);
  }
  acting_->sync_from(*learner_);
}

void Agent::remember(const AgentObservation& obs, bool first) {
  if (frames_) {
    first ? frames_->reset(obs.image) : frames_->push(obs.image);
  } else {
    if (obs.state.size() != static_cast<size_t>(spec_.state_dim)) {
      throw std::invalid_argument("Agent: state has " + std::to_string(obs.state.size()) +
                                  " values, expected " + std::to_string(spec_.state_dim));
    }
    state_ = torch::tensor(obs.state, torch::kFloat32);
  }
}

void Agent::begin_episode(const AgentObservation& obs) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  learner_->replay().add_first(obs);  // validates first
  remember(obs, true);
}

void Agent::begin_evaluation_episode(const AgentObservation& obs) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  remember(obs, true);
}

void Agent::observe_evaluation(const AgentObservation& next) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  remember(next, false);
}

torch::Tensor Agent::current_observation() const {
  if (frames_) {
    if (frames_->empty()) throw std::logic_error("Agent::act before begin_episode()");
    return frames_->stacked();
  }
  if (!state_.defined()) throw std::logic_error("Agent::act before begin_episode()");
  return state_;
}

ActResult Agent::act(bool deterministic, bool with_planner) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  auto obs = current_observation();
  if (!deterministic && progress_.agent_steps < config_.initial_random_agent_steps()) {
    ActResult random;
    random.action = acting_->random_action();
    return random;
  }
  return acting_->act(obs, deterministic, with_planner);
}

void Agent::observe(const std::vector<double>& action, double reward, double discount,
                    const AgentObservation& next, bool last) {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  std::vector<float> a(action.begin(), action.end());
  learner_->replay().add(a, reward, discount, next, last);  // validates first
  remember(next, false);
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
  const int64_t env_steps = progress().env_steps;
  std::map<std::string, double> stats;
  for (int i = 0; i < config_.sac.updates_per_step; ++i) stats = learner_->update(env_steps);
  return stats;
}

torch::Tensor Agent::latent_now() {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  return acting_->encode(current_observation()).squeeze(0);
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
                            const std::function<void(const std::string&)>& write_extra) const {
  std::lock_guard<std::mutex> lock(acting_mutex_);
  write_checkpoint_atomically(dir, [&](const std::string& tmp) {
    torch::serialize::OutputArchive archive;
    archive.write("format_version", c10::IValue(int64_t{kCheckpointFormatVersion}));
    write_string(archive, "config", to_yaml(config_));
    torch::serialize::OutputArchive learner, acting;
    learner_->save(learner);
    acting_->save(acting);
    archive.write("learner", learner);
    archive.write("acting", acting);
    archive.write("progress",
                  torch::tensor({progress_.agent_steps, progress_.env_steps, progress_.episodes},
                                torch::kInt64));
    archive.save_to(tmp + "/" + kCheckpointStateFile);
    if (with_replay) {
      torch::serialize::OutputArchive replay;
      learner_->replay().save(replay);
      replay.save_to(tmp + "/" + kCheckpointReplayFile);
    }
    if (write_extra) write_extra(tmp);
  });
}

void Agent::load_checkpoint(const std::string& dir) {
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
  std::lock_guard<std::mutex> lock(acting_mutex_);
  learner_.swap(learner);
  acting_.swap(acting);
  progress_ = progress;
  // The frame stack belongs to the episode in progress, not to the checkpoint: a new episode
  // starts with begin_episode().
  if (frames_)
    frames_ = std::make_unique<FrameStack>(config_.env.frame_stack, config_.env.render_size,
                                           config_.env.render_size);
  state_ = torch::Tensor();
}

Config read_checkpoint_config(const std::string& dir) {
  auto archive = open_archive(dir, kCheckpointStateFile);
  return stored_config(archive, dir);
}

}  // namespace prospec::core
