// Replay: frames stored once, stacks and sequences assembled at sample time and never across an
// episode boundary, episodes of several streams interleaved, ring overwrite, bad input, a replay
// saved before streams existed.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "prospec/core/generators.h"
#include "prospec/core/replay_buffer.h"

namespace prospec::core {
namespace {

constexpr int64_t kSide = 4;

ReplayLayout pixel_layout(int64_t capacity = 100) {
  ReplayLayout l;
  l.pixels = true;
  l.frame_height = l.frame_width = kSide;
  l.action_dim = 2;
  l.frame_stack = 3;
  l.capacity = capacity;
  return l;
}

// A frame whose every byte is the step's global index (mod 256): stacks can be decoded.
ReplayObservation frame(int64_t global) {
  ReplayObservation o;
  o.image.assign(3 * kSide * kSide, static_cast<uint8_t>(global % 256));
  return o;
}

// Adds `episodes` episodes of `length` transitions; global index g is the g-th observation.
int64_t fill(ReplayBuffer& replay, int episodes, int length, int64_t start = 0) {
  int64_t g = start;
  for (int e = 0; e < episodes; ++e) {
    replay.add_first(frame(g++));
    for (int t = 0; t < length; ++t) {
      replay.add({float(g), -float(g)}, /*reward=*/g, /*discount=*/1.0, frame(g), t + 1 == length);
      ++g;
    }
  }
  return g;
}

// A replay's checkpoint bytes, and a replay loaded from such bytes (throws as load() does).
std::string saved(const ReplayBuffer& replay) {
  torch::serialize::OutputArchive out;
  replay.save(out);
  std::stringstream bytes;
  out.save_to(bytes);
  return bytes.str();
}

void load_bytes(ReplayBuffer& replay, const std::string& bytes) {
  std::stringstream stream(bytes);
  torch::serialize::InputArchive in;
  in.load_from(stream);
  replay.load(in);
}

TEST(ReplayBufferTest, StacksNeverCrossEpisodesAndRepeatTheFirstFrame) {
  ReplayBuffer replay(pixel_layout());
  fill(replay, 3, 5);  // episodes start at global 0, 6, 12 (6 observations each)
  EXPECT_EQ(replay.num_steps(), 18);
  EXPECT_EQ(replay.num_transitions(), 15);  // the last observation of an episode has none
  auto gen = make_generator(1, GeneratorRole::kReplay);
  auto batch = replay.sample(512, 0, gen);
  for (int64_t i = 0; i < 512; ++i) {
    const int64_t g = batch.indices[i].item<int64_t>();
    const int64_t episode_start = (g / 6) * 6;
    ASSERT_LT(g - episode_start, 5) << "sampled the last observation of an episode";
    for (int64_t j = 0; j < 3; ++j) {  // frame j of the stack (oldest first)
      const int64_t expected = std::max(episode_start, g - (2 - j));
      EXPECT_EQ(batch.obs[i][3 * j][0][0].item<int64_t>(), expected);
      EXPECT_EQ(batch.next_obs[i][3 * j][0][0].item<int64_t>(),
                std::max(episode_start, g + 1 - (2 - j)));
    }
    EXPECT_EQ(batch.action[i][0].item<float>(), float(g + 1));  // a_t was added with o_{t+1}
    EXPECT_EQ(batch.reward[i][0].item<float>(), float(g + 1));
    EXPECT_EQ(batch.discount[i][0].item<float>(), 1.0f);  // time-limit ends bootstrap
  }
  EXPECT_EQ(batch.obs.scalar_type(), torch::kUInt8);
  EXPECT_EQ(batch.obs.sizes(), (std::vector<int64_t>{512, 9, kSide, kSide}));
}

// A frame whose bytes all differ (HWC, as a camera gives it): the sampled stack must hold it
// pixel for pixel in the replay's CHW layout, wherever the batch's frames come from.
std::vector<uint8_t> textured_image(int64_t global) {
  std::vector<uint8_t> image(3 * kSide * kSide);
  for (size_t b = 0; b < image.size(); ++b)
    image[b] = static_cast<uint8_t>((global * 7 + b * 3) % 256);
  return image;
}

TEST(ReplayBufferTest, SampledStacksHoldEachStoredFramePixelForPixel) {
  ReplayBuffer replay(pixel_layout());
  std::vector<std::vector<uint8_t>> images;
  auto observation = [&](int64_t g) {
    images.push_back(textured_image(g));
    ReplayObservation o;
    o.image = images.back();
    return o;
  };
  int64_t g = 0;
  replay.add_first(observation(g++));
  for (; g < 40; ++g) replay.add({0.f, 0.f}, 0, 1.0, observation(g), false);
  auto chw = [&](int64_t global) {
    return torch::from_blob(images[global].data(), {kSide, kSide, 3}, torch::kUInt8)
        .permute({2, 0, 1});
  };
  auto gen = make_generator(3, GeneratorRole::kReplay);
  auto batch = replay.sample(64, 2, gen);
  for (int64_t i = 0; i < 64; ++i) {
    const int64_t start = batch.indices[i].item<int64_t>();
    for (int64_t j = 0; j < 3; ++j) {  // oldest first; the episode began at 0
      const int64_t shown = std::max<int64_t>(0, start - (2 - j));
      EXPECT_TRUE(torch::equal(batch.obs[i].narrow(0, 3 * j, 3), chw(shown))) << start << " " << j;
      EXPECT_TRUE(torch::equal(batch.next_obs[i].narrow(0, 3 * j, 3),
                               chw(std::max<int64_t>(0, start + 1 - (2 - j)))));
    }
    // o_2's newest frame; past the last stored step the last one repeats
    EXPECT_TRUE(torch::equal(batch.future_obs[i][1].narrow(0, 6, 3),
                             chw(std::min<int64_t>(start + 2, 39))));
  }
}

TEST(ReplayBufferTest, SequencesAreMaskedAtEpisodeEnds) {
  ReplayBuffer replay(pixel_layout());
  fill(replay, 2, 5);
  auto gen = make_generator(2, GeneratorRole::kReplay);
  auto batch = replay.sample(256, 4, gen);
  ASSERT_EQ(batch.future_obs.sizes(), (std::vector<int64_t>{256, 4, 9, kSide, kSide}));
  for (int64_t i = 0; i < 256; ++i) {
    const int64_t g = batch.indices[i].item<int64_t>();
    const int64_t last = (g / 6) * 6 + 5;  // last observation of g's episode
    for (int64_t u = 1; u <= 4; ++u) {
      const bool inside = g + u <= last;
      EXPECT_EQ(batch.future_valid[i][u - 1].item<float>(), inside ? 1.f : 0.f);
      const int64_t shown = std::min(g + u, last);  // after the end: the last frame repeated
      EXPECT_EQ(batch.future_obs[i][u - 1][6][0][0].item<int64_t>(), shown);
      EXPECT_EQ(batch.future_actions[i][u - 1][0].item<float>(), inside ? float(g + u) : 0.f);
    }
  }
}

TEST(ReplayBufferTest, TerminalDiscountAndStateObservations) {
  ReplayLayout l;
  l.pixels = false;
  l.state_dim = 3;
  l.action_dim = 1;
  l.capacity = 10;
  ReplayBuffer replay(l);
  ReplayObservation o;
  o.state = {1, 2, 3};
  replay.add_first(o);
  o.state = {4, 5, 6};
  replay.add({0.5f}, 1.0, 0.0, o, true);  // terminal
  auto gen = make_generator(3, GeneratorRole::kReplay);
  auto batch = replay.sample(4, 0, gen);
  EXPECT_EQ(batch.discount[0][0].item<float>(), 0.f);
  EXPECT_TRUE(torch::equal(batch.next_obs[0], torch::tensor({4.f, 5.f, 6.f})));
  EXPECT_EQ(replay.bytes_per_step(), 4 * 3 + 4 * (1 + 2) + 3 * 8);
}

TEST(ReplayBufferTest, RingOverwriteDropsStacksWhoseFramesAreGone) {
  ReplayBuffer replay(pixel_layout(/*capacity=*/8));
  fill(replay, 1, 11);  // 12 observations into 8 slots: globals 4..11 remain
  EXPECT_EQ(replay.num_steps(), 8);
  // 4 and 5 need frames 2..3 (gone); 11 has no transition: 6..10 are sampleable.
  EXPECT_EQ(replay.num_transitions(), 5);
  auto gen = make_generator(4, GeneratorRole::kReplay);
  auto batch = replay.sample(200, 0, gen);
  EXPECT_GE(batch.indices.min().item<int64_t>(), 6);
  EXPECT_LE(batch.indices.max().item<int64_t>(), 10);
  for (int64_t i = 0; i < 200; ++i) {
    const int64_t g = batch.indices[i].item<int64_t>();
    EXPECT_EQ(batch.obs[i][0][0][0].item<int64_t>(), g - 2);
  }
}

// Frame value of stream s's step t: 100 s + t (both streams' episodes stay below 256).
ReplayObservation stream_frame(int stream, int step) { return frame(100 * stream + step); }

// Two streams add their episodes interleaved step by step (as two simulators feeding one agent
// do): every stack, next observation, sequence and action belongs to the sampled step's own
// stream and episode, as if each stream had been stored alone.
TEST(ReplayBufferTest, InterleavedStreamsKeepTheirOwnEpisodes) {
  ReplayBuffer replay(pixel_layout());
  const int length = 7;  // transitions per episode
  for (int s = 0; s < 2; ++s) replay.add_first(stream_frame(s, 0), s);
  for (int t = 1; t <= length; ++t) {
    for (int s = 0; s < 2; ++s) {
      const float tag = 100.f * s + t;
      replay.add({tag, -tag}, tag, 1.0, stream_frame(s, t), t == length, s);
    }
  }
  EXPECT_EQ(replay.num_transitions(), 2 * length);
  auto gen = make_generator(11, GeneratorRole::kReplay);
  const int64_t u_len = 4;
  auto batch = replay.sample(512, u_len, gen);
  bool saw[2] = {false, false};
  for (int64_t i = 0; i < 512; ++i) {
    const int64_t value = batch.obs[i][6][0][0].item<int64_t>();  // the newest frame
    const int64_t stream = value / 100, step = value % 100;
    ASSERT_LT(step, length) << "sampled an episode's last observation";
    saw[stream] = true;
    for (int64_t j = 0; j < 3; ++j) {  // oldest first, the first frame repeated
      EXPECT_EQ(batch.obs[i][3 * j][0][0].item<int64_t>(),
                100 * stream + std::max<int64_t>(0, step - (2 - j)));
      EXPECT_EQ(batch.next_obs[i][3 * j][0][0].item<int64_t>(),
                100 * stream + std::max<int64_t>(0, step + 1 - (2 - j)));
    }
    EXPECT_EQ(batch.action[i][0].item<float>(), float(100 * stream + step + 1));
    for (int64_t u = 1; u <= u_len; ++u) {
      const bool inside = step + u <= length;
      EXPECT_EQ(batch.future_valid[i][u - 1].item<float>(), inside ? 1.f : 0.f);
      EXPECT_EQ(batch.future_obs[i][u - 1][6][0][0].item<int64_t>(),
                100 * stream + std::min<int64_t>(step + u, length));
      EXPECT_EQ(batch.future_actions[i][u - 1][0].item<float>(),
                inside ? float(100 * stream + step + u) : 0.f);
    }
  }
  EXPECT_TRUE(saw[0] && saw[1]);
}

// A stream whose open episode's newest step is overwritten by the other streams' data (it was
// silent for a whole capacity) goes on with a new episode: no transition links to lost data.
TEST(ReplayBufferTest, AStreamWhoseTailWasOverwrittenStartsAnew) {
  ReplayBuffer replay(pixel_layout(/*capacity=*/8));
  replay.add_first(stream_frame(1, 0), 1);
  replay.add({101.f, 0.f}, 0, 1, stream_frame(1, 1), false, 1);  // globals 0, 1
  replay.add_first(stream_frame(0, 0), 0);
  for (int t = 1; t <= 8; ++t) replay.add({float(t), 0.f}, 0, 1, stream_frame(0, t), false, 0);
  // Globals 3..10 remain: stream 1's step 1 (global 1) is gone.
  replay.add({102.f, 0.f}, 0, 1, stream_frame(1, 2), false, 1);  // global 11, a new episode
  replay.add({103.f, 0.f}, 0, 1, stream_frame(1, 3), false, 1);  // global 12
  auto gen = make_generator(12, GeneratorRole::kReplay);
  auto batch = replay.sample(256, 0, gen);
  for (int64_t i = 0; i < 256; ++i) {
    const int64_t value = batch.obs[i][6][0][0].item<int64_t>();
    if (value / 100 != 1) continue;
    EXPECT_EQ(value, 102);  // the new episode's first step; its stack is itself three times
    EXPECT_EQ(batch.obs[i][0][0][0].item<int64_t>(), 102);
    EXPECT_EQ(batch.next_obs[i][6][0][0].item<int64_t>(), 103);
  }
  EXPECT_THROW(replay.add_first(frame(0), ReplayBuffer::kMaxStreams), std::invalid_argument);
  EXPECT_THROW(replay.add({0.f, 0.f}, 0, 1, frame(0), false, -1), std::invalid_argument);
  EXPECT_THROW(replay.add({0.f, 0.f}, 0, 1, frame(0), false, 5), std::logic_error);  // none open
}

// A replay saved before streams existed (one episode at a time, has_next and episode_open)
// loads with the links it implies and samples exactly what a fresh buffer with that data does.
TEST(ReplayBufferTest, AReplaySavedBeforeStreamsLoads) {
  ReplayBuffer fresh(pixel_layout(16));
  const int64_t total = fill(fresh, 2, 5);  // 12 observations, the last episode closed
  fresh.add_first(frame(total));            // and an open one
  fresh.add({1.f, 1.f}, 1, 1, frame(total + 1), false);
  const int64_t n = total + 2;
  torch::serialize::OutputArchive legacy;
  legacy.write("layout", torch::tensor({int64_t{1}, kSide, kSide, int64_t{0}, int64_t{2},
                                        int64_t{0}, int64_t{3}, int64_t{16}},
                                       torch::kInt64));
  legacy.write("total", torch::tensor({n}, torch::kInt64));
  legacy.write("episode_open", torch::tensor({int64_t{1}}, torch::kInt64));
  std::vector<int64_t> steps;
  std::vector<uint8_t> has_next;
  auto frames = torch::empty({n, 3, kSide, kSide}, torch::kUInt8);
  auto actions = torch::zeros({n, 2}), rewards = torch::zeros({n}), discounts = torch::zeros({n});
  for (int64_t g = 0; g < n; ++g) {
    frames[g].fill_(g % 256);
    const int64_t step = g < total ? g % 6 : g - total;
    steps.push_back(step);
    const bool next = g < total ? step < 5 : g == total;
    has_next.push_back(next ? 1 : 0);
    if (next) {
      actions[g] = g < total ? torch::tensor({float(g + 1), -float(g + 1)}) : torch::ones({2});
      rewards[g] = g < total ? float(g + 1) : 1.f;
      discounts[g] = 1.f;
    }
  }
  legacy.write("frames", frames);
  legacy.write("actions", actions);
  legacy.write("rewards", rewards);
  legacy.write("discounts", discounts);
  legacy.write("step_in_episode", torch::tensor(steps, torch::kInt64));
  legacy.write(
      "has_next",
      torch::tensor(std::vector<int64_t>(has_next.begin(), has_next.end())).to(torch::kUInt8));
  std::stringstream bytes;
  legacy.save_to(bytes);
  ReplayBuffer loaded(pixel_layout(16));
  torch::serialize::InputArchive in;
  in.load_from(bytes);
  loaded.load(in);
  EXPECT_EQ(loaded.num_transitions(), fresh.num_transitions());
  auto g1 = make_generator(13, GeneratorRole::kReplay);
  auto g2 = make_generator(13, GeneratorRole::kReplay);
  auto a = fresh.sample(64, 3, g1), b = loaded.sample(64, 3, g2);
  EXPECT_TRUE(torch::equal(a.obs, b.obs));
  EXPECT_TRUE(torch::equal(a.next_obs, b.next_obs));
  EXPECT_TRUE(torch::equal(a.future_obs, b.future_obs));
  EXPECT_TRUE(torch::equal(a.future_actions, b.future_actions));
  // The open episode goes on in both.
  fresh.add({2.f, 2.f}, 2, 1, frame(n), true);
  loaded.add({2.f, 2.f}, 2, 1, frame(n), true);
  EXPECT_EQ(loaded.num_transitions(), fresh.num_transitions());
}

TEST(ReplayBufferTest, BadInputIsRefusedAndChangesNothing) {
  ReplayBuffer replay(pixel_layout());
  auto gen = make_generator(5, GeneratorRole::kReplay);
  EXPECT_THROW(replay.sample(4, 0, gen), std::logic_error);                       // empty
  EXPECT_THROW(replay.add({0.f, 0.f}, 0, 1, frame(0), false), std::logic_error);  // no episode
  ReplayObservation small;
  small.image.assign(5, 0);
  EXPECT_THROW(replay.add_first(small), std::invalid_argument);
  replay.add_first(frame(0));
  EXPECT_THROW(replay.add({0.f}, 0, 1, frame(1), false), std::invalid_argument);  // action size
  EXPECT_EQ(replay.total_steps_added(), 1);
  EXPECT_EQ(replay.num_transitions(), 0);
  EXPECT_THROW(ReplayBuffer(pixel_layout(1)), std::invalid_argument);
}

TEST(ReplayBufferTest, SaveLoadRoundTripAndLayoutMismatch) {
  ReplayBuffer replay(pixel_layout(16));
  fill(replay, 3, 6);
  const std::string bytes = saved(replay);
  ReplayBuffer copy(pixel_layout(16));
  load_bytes(copy, bytes);
  auto g1 = make_generator(9, GeneratorRole::kReplay);
  auto g2 = make_generator(9, GeneratorRole::kReplay);
  auto a = replay.sample(64, 3, g1), b = copy.sample(64, 3, g2);
  EXPECT_TRUE(torch::equal(a.obs, b.obs));
  EXPECT_TRUE(torch::equal(a.future_obs, b.future_obs));
  EXPECT_TRUE(torch::equal(a.action, b.action));
  ReplayBuffer other(pixel_layout(32));
  EXPECT_THROW(load_bytes(other, bytes), std::runtime_error);
  EXPECT_EQ(other.total_steps_added(), 0);
}

// prospec_train keeps no extras; the node keeps the probe's targets in them. A replay of the
// first loads into the second with its steps' extras NaN (not recorded), everything else equal;
// extras stored where the loader keeps none, or of another width, are another layout.
TEST(ReplayBufferTest, AReplayWithoutExtrasLoadsIntoOneThatKeepsThemAsNotRecorded) {
  ReplayBuffer plain(pixel_layout(16));
  fill(plain, 2, 5);
  auto with_extras = [](int64_t dim) {
    auto l = pixel_layout(16);
    l.extras_dim = dim;
    return l;
  };
  ReplayBuffer keeping(with_extras(3));
  load_bytes(keeping, saved(plain));
  EXPECT_EQ(keeping.total_steps_added(), plain.total_steps_added());
  auto g1 = make_generator(4, GeneratorRole::kReplay);
  auto g2 = make_generator(4, GeneratorRole::kReplay);
  auto a = plain.sample(32, 0, g1), b = keeping.sample(32, 0, g2);
  EXPECT_TRUE(torch::equal(a.obs, b.obs));
  EXPECT_TRUE(torch::equal(a.action, b.action));
  EXPECT_TRUE(torch::equal(a.reward, b.reward));
  ASSERT_TRUE(b.extras.defined());
  EXPECT_EQ(b.extras.size(1), 3);
  EXPECT_TRUE(torch::isnan(b.extras).all().item<bool>());
  // The other way round (extras stored, none kept) and another width stay refused.
  const std::string with_targets = saved(keeping);
  for (auto layout : {pixel_layout(16), with_extras(6)}) {
    ReplayBuffer other(layout);
    EXPECT_THROW(load_bytes(other, with_targets), std::runtime_error);
    EXPECT_EQ(other.total_steps_added(), 0);
  }
}

}  // namespace
}  // namespace prospec::core
