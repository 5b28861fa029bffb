#include "prospec/core/replay_buffer.h"

#include <algorithm>
#include <cstring>
#include <limits>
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

std::vector<int64_t> int64_values(const torch::Tensor& t) {
  auto c = t.to(torch::kInt64).contiguous();
  return std::vector<int64_t>(c.data_ptr<int64_t>(), c.data_ptr<int64_t>() + c.numel());
}

struct EpisodeLinks {
  std::vector<int64_t> previous, next;  // per stored slot
  std::vector<int64_t> open_tails;      // per stream
};

// The episode links of a saved replay, checked to point where a link can point. A replay saved
// before streams existed (one episode at a time: has_next, episode_open) gets the neighbour
// links it implies.
EpisodeLinks read_links(torch::serialize::InputArchive& archive, const torch::Tensor& steps,
                        int64_t total, int64_t capacity) {
  const int64_t stored = std::min(total, capacity);
  const auto* step = steps.data_ptr<int64_t>();
  EpisodeLinks links;
  torch::Tensor previous, next, tails;
  if (archive.try_read("next", next)) {
    archive.read("previous", previous);
    archive.read("open_tails", tails);
    links.previous = int64_values(previous);
    links.next = int64_values(next);
    links.open_tails = int64_values(tails);
  } else {
    torch::Tensor has_next;
    archive.read("has_next", has_next);
    if (has_next.numel() != stored) {
      throw std::runtime_error("ReplayBuffer::load: bad episode bookkeeping");
    }
    const auto has = int64_values(has_next);
    links.previous.assign(stored, -1);
    links.next.assign(stored, -1);
    for (int64_t g = total - stored; g < total; ++g) {
      const int64_t s = g % capacity;
      if (step[s] > 0) links.previous[s] = g - 1;
      if (has[s]) links.next[s] = g + 1;
    }
    links.open_tails.assign(ReplayBuffer::kMaxStreams, -1);
    if (read_scalar(archive, "episode_open") != 0 && total > 0) links.open_tails[0] = total - 1;
  }
  bool ok = static_cast<int64_t>(links.previous.size()) == stored &&
            static_cast<int64_t>(links.next.size()) == stored &&
            static_cast<int64_t>(links.open_tails.size()) == ReplayBuffer::kMaxStreams;
  for (int64_t g = total - stored; ok && g < total; ++g) {
    const int64_t s = g % capacity;
    // A step after the first links back (stack_indices follows the link `step` times).
    ok = links.previous[s] < g && links.previous[s] >= -1 &&
         (step[s] > 0) == (links.previous[s] >= 0) &&
         (links.next[s] == -1 || (links.next[s] > g && links.next[s] < total));
  }
  for (int64_t tail : links.open_tails) ok = ok && tail >= -1 && tail < total;
  if (!ok) throw std::runtime_error("ReplayBuffer::load: bad episode links");
  return links;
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
  previous_.assign(n, -1);
  next_.assign(n, -1);
  open_tail_.assign(kMaxStreams, -1);
}

void ReplayBuffer::check_stream(int stream) {
  if (stream < 0 || stream >= kMaxStreams) {
    throw std::invalid_argument("ReplayBuffer: stream " + std::to_string(stream) +
                                " is outside [0, " + std::to_string(kMaxStreams) + ")");
  }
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
                                     int64_t step_in_episode, int64_t previous) {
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
  previous_[s] = previous;
  next_[s] = -1;
  actions_[s].zero_();
  rewards_[s] = 0;
  discounts_[s] = 0;
}

void ReplayBuffer::add_first(const ReplayObservation& obs, int stream) {
  check_observation(obs);
  check_stream(stream);
  std::lock_guard<std::mutex> lock(mutex_);
  write_observation(total_, obs, 0, -1);
  open_tail_[stream] = total_;
  ++total_;
}

void ReplayBuffer::add(const std::vector<float>& action, double reward, double discount,
                       const ReplayObservation& next, bool last, int stream) {
  check_observation(next);
  check_stream(stream);
  if (action.size() != static_cast<size_t>(layout_.action_dim)) {
    throw std::invalid_argument("ReplayBuffer: action has " + std::to_string(action.size()) +
                                " values, expected " + std::to_string(layout_.action_dim));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const int64_t tail = open_tail_[stream];
  if (tail < 0) throw std::logic_error("ReplayBuffer::add: no open episode (add_first)");
  if (tail <= total_ - layout_.capacity) {
    // The episode's newest step is gone, or this write takes its slot: nothing to link to.
    write_observation(total_, next, 0, -1);
  } else {
    const int64_t prev = slot(tail);
    std::memcpy(actions_[prev].data_ptr<float>(), action.data(), action.size() * sizeof(float));
    rewards_[prev] = static_cast<float>(reward);
    discounts_[prev] = static_cast<float>(discount);
    write_observation(total_, next, step_in_episode_[prev] + 1, tail);
    next_[prev] = total_;  // after the write: the new slot is not `prev` (checked above)
  }
  open_tail_[stream] = last ? -1 : total_;
  ++total_;
}

int64_t ReplayBuffer::oldest() const { return std::max<int64_t>(0, total_ - layout_.capacity); }

bool ReplayBuffer::sampleable(int64_t global) const {
  const int64_t lo = oldest();
  if (global < lo || global + 1 >= total_ || next_of(global) < 0) return false;
  // The stack reaches back min(step, stack-1) steps of the episode: they must still be stored.
  const int64_t depth = std::min(step_in_episode_[slot(global)], layout_.frame_stack - 1);
  for (int64_t j = 0, g = global; j < depth; ++j) {
    g = previous_of(g);
    if (g < lo) return false;
  }
  return true;
}

void ReplayBuffer::stack_indices(int64_t global, int64_t* out) const {
  const int64_t k = layout_.frame_stack;
  const int64_t depth = std::min(step_in_episode_[slot(global)], k - 1);
  // Back along the episode from `global`; before its first step the first frame repeats.
  int64_t g = global;
  out[k - 1] = g;
  for (int64_t back = 1; back < k; ++back) {
    if (back <= depth) g = previous_of(g);
    out[k - 1 - back] = g;
  }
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
    next[i] = next_of(starts[i]);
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
    int64_t current = starts[i];  // the last valid step, o_{u-1} while the episode goes on
    bool going_on = true;
    for (int64_t u = 1; u <= u_len; ++u) {
      const int64_t following = going_on ? next_of(current) : -1;
      going_on = following >= 0;
      acting[i * u_len + u - 1] = current;  // a_{u-1} (zeroed below where not valid)
      if (going_on) current = following;
      future[i * u_len + u - 1] = current;
      valid[i * u_len + u - 1] = going_on ? 1.f : 0.f;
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
  bytes += 3 * sizeof(int64_t);                                // step_in_episode, previous, next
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
  archive.write("open_tails", torch::tensor(open_tail_, torch::kInt64));
  // Only written slots are saved (slots 0..stored-1). libtorch writes a view's whole storage,
  // so a partly filled buffer is copied out first: a pixel replay of 400 steps wrote all 3 GB
  // of its 100k-step capacity before.
  const int64_t stored = std::min(total_, n);
  auto written = [&](const torch::Tensor& t) {
    return stored < n ? t.narrow(0, 0, stored).clone() : t;
  };
  if (layout_.pixels) archive.write("frames", written(frames_));
  if (!layout_.pixels) archive.write("states", written(states_));
  if (layout_.extras_dim > 0) archive.write("extras", written(extras_));
  archive.write("actions", written(actions_));
  archive.write("rewards", written(rewards_));
  archive.write("discounts", written(discounts_));
  archive.write("step_in_episode",
                torch::tensor(std::vector<int64_t>(step_in_episode_.begin(),
                                                   step_in_episode_.begin() + stored),
                              torch::kInt64));
  auto links = [&](const std::vector<int64_t>& v) {
    return torch::tensor(std::vector<int64_t>(v.begin(), v.begin() + stored), torch::kInt64);
  };
  archive.write("previous", links(previous_));
  archive.write("next", links(next_));
}

void ReplayBuffer::load(torch::serialize::InputArchive& archive) {
  torch::Tensor layout;
  archive.read("layout", layout);
  auto expected = torch::tensor(
      {int64_t{layout_.pixels}, layout_.frame_height, layout_.frame_width, layout_.state_dim,
       layout_.action_dim, layout_.extras_dim, layout_.frame_stack, layout_.capacity},
      torch::kInt64);
  if (!layout.sizes().equals(expected.sizes())) {
    throw std::runtime_error("ReplayBuffer::load: the stored replay has another layout");
  }
  // A replay stored without per-step extras (prospec_train's, no probe) loads into one that
  // keeps them (the node's, for its probe): those steps' extras are NaN, "not recorded", and a
  // reader of the extras leaves them out. Any other difference is another layout.
  const int64_t kExtras = 5;  // the extras_dim entry of `expected`
  auto stored_layout = layout.clone();
  const bool extras_missing = stored_layout[kExtras].item<int64_t>() == 0 && layout_.extras_dim > 0;
  if (extras_missing) stored_layout[kExtras] = layout_.extras_dim;
  if (!torch::equal(stored_layout, expected)) {
    throw std::runtime_error("ReplayBuffer::load: the stored replay has another layout");
  }
  const int64_t total = read_scalar(archive, "total");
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
  if (layout_.extras_dim > 0 && !extras_missing) extras = read("extras", extras_);
  auto actions = read("actions", actions_);
  auto rewards = read("rewards", rewards_);
  auto discounts = read("discounts", discounts_);
  torch::Tensor steps;
  archive.read("step_in_episode", steps);
  if (steps.numel() != stored)
    throw std::runtime_error("ReplayBuffer::load: bad episode bookkeeping");
  auto links = read_links(archive, steps.contiguous(), total, layout_.capacity);
  std::lock_guard<std::mutex> lock(mutex_);
  if (frames.defined()) frames_.narrow(0, 0, stored).copy_(frames);
  if (states.defined()) states_.narrow(0, 0, stored).copy_(states);
  if (extras.defined()) extras_.narrow(0, 0, stored).copy_(extras);
  if (extras_missing) extras_.narrow(0, 0, stored).fill_(std::numeric_limits<float>::quiet_NaN());
  actions_.narrow(0, 0, stored).copy_(actions);
  rewards_.narrow(0, 0, stored).copy_(rewards);
  discounts_.narrow(0, 0, stored).copy_(discounts);
  auto steps_c = steps.contiguous();
  std::copy_n(steps_c.data_ptr<int64_t>(), stored, step_in_episode_.begin());
  std::copy(links.previous.begin(), links.previous.end(), previous_.begin());
  std::copy(links.next.begin(), links.next.end(), next_.begin());
  open_tail_ = links.open_tails;
  total_ = total;
}

}  // namespace prospec::core
