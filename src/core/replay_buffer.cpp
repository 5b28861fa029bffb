#include "prospec/core/replay_buffer.h"

#include <algorithm>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace prospec::core {
namespace {

torch::Tensor scalar_tensor(int64_t value) { return torch::tensor({value}, torch::kInt64); }

int64_t read_scalar(torch::serialize::InputArchive& archive, const char* key) {
  torch::Tensor t;
  archive.read(key, t);
  return t.item<int64_t>();
}

}  // namespace

ReplayBuffer::ReplayBuffer(const ReplayLayout& layout) : layout_(layout) {
  if (layout.capacity < 2) throw std::invalid_argument("ReplayBuffer: capacity must be >= 2");
  if (layout.frame_stack < 1) throw std::invalid_argument("ReplayBuffer: frame_stack must be >= 1");
  if (layout.action_dim < 1) throw std::invalid_argument("ReplayBuffer: action_dim must be >= 1");
  const int64_t n = layout.capacity;
  // torch::empty does not touch the pages: memory becomes resident as steps are written.
  if (layout.pixels) {
    frames_ = torch::empty({n, 3, layout.frame_height, layout.frame_width}, torch::kUInt8);
  } else {
    if (layout.state_dim < 1) throw std::invalid_argument("ReplayBuffer: state_dim must be >= 1");
    states_ = torch::empty({n, layout.state_dim}, torch::kFloat32);
  }
  actions_ = torch::zeros({n, layout.action_dim}, torch::kFloat32);
  rewards_ = torch::zeros({n}, torch::kFloat32);
  discounts_ = torch::zeros({n}, torch::kFloat32);
  if (layout.extras_dim > 0) extras_ = torch::zeros({n, layout.extras_dim}, torch::kFloat32);
  step_in_episode_.assign(n, 0);
  has_next_.assign(n, 0);
}

void ReplayBuffer::check_observation(const ReplayObservation& obs) const {
  std::ostringstream msg;
  if (layout_.pixels) {
    const auto expected = static_cast<size_t>(3 * layout_.frame_height * layout_.frame_width);
    if (obs.image.size() != expected) {
      msg << "ReplayBuffer: image has " << obs.image.size() << " bytes, expected " << expected;
    }
  } else if (obs.state.size() != static_cast<size_t>(layout_.state_dim)) {
    msg << "ReplayBuffer: state has " << obs.state.size() << " values, expected "
        << layout_.state_dim;
  }
  if (layout_.extras_dim > 0 && obs.extras.size() != static_cast<size_t>(layout_.extras_dim)) {
    msg << "ReplayBuffer: extras has " << obs.extras.size() << " values, expected "
        << layout_.extras_dim;
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
}

void ReplayBuffer::write_observation(int64_t global, const ReplayObservation& obs,
                                     int64_t step_in_episode) {
  const int64_t s = slot(global);
  if (layout_.pixels) {
    // HWC (as rendered) -> CHW (as the encoder takes it).
    auto hwc = torch::from_blob(const_cast<uint8_t*>(obs.image.data()),
                                {layout_.frame_height, layout_.frame_width, 3}, torch::kUInt8);
    frames_[s].copy_(hwc.permute({2, 0, 1}));
  } else {
    std::memcpy(states_[s].data_ptr<float>(), obs.state.data(), obs.state.size() * sizeof(float));
  }
  if (layout_.extras_dim > 0) {
    std::memcpy(extras_[s].data_ptr<float>(), obs.extras.data(), obs.extras.size() * sizeof(float));
  }
  step_in_episode_[s] = step_in_episode;
  has_next_[s] = 0;
  actions_[s].zero_();
  rewards_[s] = 0;
  discounts_[s] = 0;
}

void ReplayBuffer::add_first(const ReplayObservation& obs) {
  check_observation(obs);
  std::lock_guard<std::mutex> lock(mutex_);
  write_observation(total_, obs, 0);
  ++total_;
  episode_open_ = true;
}

void ReplayBuffer::add(const std::vector<float>& action, double reward, double discount,
                       const ReplayObservation& next, bool last) {
  check_observation(next);
  if (action.size() != static_cast<size_t>(layout_.action_dim)) {
    throw std::invalid_argument("ReplayBuffer: action has " + std::to_string(action.size()) +
                                " values, expected " + std::to_string(layout_.action_dim));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!episode_open_) throw std::logic_error("ReplayBuffer::add: no open episode (add_first)");
  const int64_t prev = slot(total_ - 1);
  std::memcpy(actions_[prev].data_ptr<float>(), action.data(), action.size() * sizeof(float));
  rewards_[prev] = static_cast<float>(reward);
  discounts_[prev] = static_cast<float>(discount);
  const int64_t step = step_in_episode_[prev] + 1;
  write_observation(total_, next, step);
  has_next_[prev] = 1;  // after the write: the new slot can never be `prev` (capacity >= 2)
  ++total_;
  episode_open_ = !last;
}

int64_t ReplayBuffer::oldest() const { return std::max<int64_t>(0, total_ - layout_.capacity); }

bool ReplayBuffer::sampleable(int64_t global) const {
  if (global < oldest() || global + 1 >= total_) return false;
  const int64_t s = slot(global);
  if (!has_next_[s]) return false;
  // The stack reaches back min(step, stack-1) frames: they must still be stored.
  return global - std::min(step_in_episode_[s], layout_.frame_stack - 1) >= oldest();
}

void ReplayBuffer::stack_indices(int64_t global, int64_t* out) const {
  const int64_t step = step_in_episode_[slot(global)];
  const int64_t k = layout_.frame_stack;
  for (int64_t j = 0; j < k; ++j) out[j] = global - std::min(k - 1 - j, step);
}

torch::Tensor ReplayBuffer::gather_observations(const std::vector<int64_t>& globals) const {
  const auto n = static_cast<int64_t>(globals.size());
  if (!layout_.pixels) {
    std::vector<int64_t> slots(globals.size());
    for (size_t i = 0; i < globals.size(); ++i) slots[i] = slot(globals[i]);
    return states_.index_select(0, torch::tensor(slots, torch::kInt64));
  }
  const int64_t k = layout_.frame_stack;
  std::vector<int64_t> slots(n * k);
  for (int64_t i = 0; i < n; ++i) {
    stack_indices(globals[i], &slots[i * k]);
    for (int64_t j = 0; j < k; ++j) slots[i * k + j] = slot(slots[i * k + j]);
  }
  return frames_.index_select(0, torch::tensor(slots, torch::kInt64))
      .view({n, 3 * k, layout_.frame_height, layout_.frame_width});
}

ReplayBatch ReplayBuffer::sample(int64_t batch_size, int64_t sequence_length,
                                 at::Generator& gen) const {
  if (batch_size < 1) throw std::invalid_argument("ReplayBuffer::sample: batch_size must be >= 1");
  if (sequence_length < 0) throw std::invalid_argument("ReplayBuffer::sample: negative length");
  std::lock_guard<std::mutex> lock(mutex_);
  const int64_t lo = oldest(), hi = total_ - 1;  // candidates o_0 in [lo, hi)
  if (hi <= lo) throw std::logic_error("ReplayBuffer::sample: no transition stored");
  std::vector<int64_t> starts;
  starts.reserve(batch_size);
  int64_t tries = 0;
  while (static_cast<int64_t>(starts.size()) < batch_size) {
    auto draw = torch::randint(lo, hi, {batch_size}, gen, torch::kInt64);
    auto* d = draw.data_ptr<int64_t>();
    for (int64_t i = 0; i < batch_size && static_cast<int64_t>(starts.size()) < batch_size; ++i) {
      if (sampleable(d[i])) starts.push_back(d[i]);
    }
    if (++tries > 1000 && starts.empty()) {
      throw std::logic_error("ReplayBuffer::sample: no sampleable transition");
    }
  }
  ReplayBatch batch;
  std::vector<int64_t> slots(batch_size), next(batch_size);
  for (int64_t i = 0; i < batch_size; ++i) {
    slots[i] = slot(starts[i]);
    next[i] = starts[i] + 1;
  }
  auto slot_index = torch::tensor(slots, torch::kInt64);
  batch.indices = torch::tensor(starts, torch::kInt64);
  batch.obs = gather_observations(starts);
  batch.next_obs = gather_observations(next);
  batch.action = actions_.index_select(0, slot_index);
  batch.reward = rewards_.index_select(0, slot_index).unsqueeze(1);
  batch.discount = discounts_.index_select(0, slot_index).unsqueeze(1);
  if (layout_.extras_dim > 0) batch.extras = extras_.index_select(0, slot_index);
  if (sequence_length == 0) return batch;

  // o_u for u = 1..U; once the episode (or the stored data) ends, repeat the last valid step.
  const int64_t u_len = sequence_length;
  std::vector<int64_t> future(batch_size * u_len), acting(batch_size * u_len);
  std::vector<float> valid(batch_size * u_len, 0.f);
  for (int64_t i = 0; i < batch_size; ++i) {
    int64_t last_valid = starts[i];
    for (int64_t u = 1; u <= u_len; ++u) {
      const bool ok =
          last_valid == starts[i] + u - 1 && last_valid + 1 < total_ && has_next_[slot(last_valid)];
      if (ok) last_valid = starts[i] + u;
      future[i * u_len + u - 1] = last_valid;
      acting[i * u_len + u - 1] = starts[i] + u - 1;
      valid[i * u_len + u - 1] = ok ? 1.f : 0.f;
    }
  }
  auto valid_t = torch::tensor(valid).view({batch_size, u_len});
  auto obs = gather_observations(future);
  auto obs_shape = obs.sizes().vec();
  obs_shape[0] = u_len;
  obs_shape.insert(obs_shape.begin(), batch_size);
  batch.future_obs = obs.view(obs_shape);
  std::vector<int64_t> act_slots(acting.size());
  for (size_t j = 0; j < acting.size(); ++j) act_slots[j] = slot(acting[j]);
  auto act_index = torch::tensor(act_slots, torch::kInt64);
  // Actions and rewards are zeroed where the step is not valid (they belong to nothing).
  batch.future_actions =
      actions_.index_select(0, act_index).view({batch_size, u_len, layout_.action_dim}) *
      valid_t.unsqueeze(2);
  batch.future_rewards = rewards_.index_select(0, act_index).view({batch_size, u_len}) * valid_t;
  batch.future_valid = valid_t;
  return batch;
}

int64_t ReplayBuffer::num_transitions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  int64_t n = 0;
  for (int64_t g = oldest(); g + 1 < total_; ++g) n += sampleable(g) ? 1 : 0;
  return n;
}

int64_t ReplayBuffer::num_steps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::min(total_, layout_.capacity);
}

int64_t ReplayBuffer::total_steps_added() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

int64_t ReplayBuffer::bytes_per_step() const {
  int64_t bytes =
      layout_.pixels ? 3 * layout_.frame_height * layout_.frame_width : 4 * layout_.state_dim;
  bytes += 4 * (layout_.action_dim + 2 + layout_.extras_dim);  // action, reward, discount, extras
  bytes += sizeof(int64_t) + sizeof(uint8_t);                  // step_in_episode, has_next
  return bytes;
}

void ReplayBuffer::save(torch::serialize::OutputArchive& archive) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const int64_t n = layout_.capacity;
  archive.write("layout", torch::tensor({int64_t{layout_.pixels}, layout_.frame_height,
                                         layout_.frame_width, layout_.state_dim, layout_.action_dim,
                                         layout_.extras_dim, layout_.frame_stack, n},
                                        torch::kInt64));
  archive.write("total", scalar_tensor(total_));
  archive.write("episode_open", scalar_tensor(episode_open_ ? 1 : 0));
  // Only written slots are saved (slots 0..stored-1).
  const int64_t stored = std::min(total_, n);
  if (layout_.pixels) archive.write("frames", frames_.narrow(0, 0, stored));
  if (!layout_.pixels) archive.write("states", states_.narrow(0, 0, stored));
  if (layout_.extras_dim > 0) archive.write("extras", extras_.narrow(0, 0, stored));
  archive.write("actions", actions_.narrow(0, 0, stored));
  archive.write("rewards", rewards_.narrow(0, 0, stored));
  archive.write("discounts", discounts_.narrow(0, 0, stored));
  archive.write("step_in_episode",
                torch::tensor(std::vector<int64_t>(step_in_episode_.begin(),
                                                   step_in_episode_.begin() + stored),
                              torch::kInt64));
  archive.write(
      "has_next",
      torch::from_blob(const_cast<uint8_t*>(has_next_.data()), {stored}, torch::kUInt8).clone());
}

void ReplayBuffer::load(torch::serialize::InputArchive& archive) {
  torch::Tensor layout;
  archive.read("layout", layout);
  auto expected = torch::tensor(
      {int64_t{layout_.pixels}, layout_.frame_height, layout_.frame_width, layout_.state_dim,
       layout_.action_dim, layout_.extras_dim, layout_.frame_stack, layout_.capacity},
      torch::kInt64);
  if (!layout.sizes().equals(expected.sizes()) || !torch::equal(layout, expected)) {
    throw std::runtime_error("ReplayBuffer::load: the stored replay has another layout");
  }
  const int64_t total = read_scalar(archive, "total");
  const bool open = read_scalar(archive, "episode_open") != 0;
  const int64_t stored = std::min(total, layout_.capacity);
  auto read = [&](const char* key, const torch::Tensor& like) {
    torch::Tensor t;
    archive.read(key, t);
    if (t.size(0) != stored || t.dtype() != like.dtype() ||
        t.sizes().slice(1) != like.sizes().slice(1)) {
      throw std::runtime_error(std::string("ReplayBuffer::load: bad '") + key + "' tensor");
    }
    return t;
  };
  // Read everything first, then write: a failure leaves *this untouched.
  torch::Tensor frames, states, extras;
  if (layout_.pixels) frames = read("frames", frames_);
  if (!layout_.pixels) states = read("states", states_);
  if (layout_.extras_dim > 0) extras = read("extras", extras_);
  auto actions = read("actions", actions_);
  auto rewards = read("rewards", rewards_);
  auto discounts = read("discounts", discounts_);
  torch::Tensor steps, has_next;
  archive.read("step_in_episode", steps);
  archive.read("has_next", has_next);
  if (steps.numel() != stored || has_next.numel() != stored) {
    throw std::runtime_error("ReplayBuffer::load: bad episode bookkeeping");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (frames.defined()) frames_.narrow(0, 0, stored).copy_(frames);
  if (states.defined()) states_.narrow(0, 0, stored).copy_(states);
  if (extras.defined()) extras_.narrow(0, 0, stored).copy_(extras);
  actions_.narrow(0, 0, stored).copy_(actions);
  rewards_.narrow(0, 0, stored).copy_(rewards);
  discounts_.narrow(0, 0, stored).copy_(discounts);
  auto steps_c = steps.contiguous();
  auto has_next_c = has_next.contiguous();
  std::copy_n(steps_c.data_ptr<int64_t>(), stored, step_in_episode_.begin());
  std::copy_n(has_next_c.data_ptr<uint8_t>(), stored, has_next_.begin());
  total_ = total;
  episode_open_ = open;
}

}  // namespace prospec::core
