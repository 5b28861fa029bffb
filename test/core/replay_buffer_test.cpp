// Replay: frames stored once, stacks and sequences assembled at sample time and never across an
// episode boundary, ring overwrite, bad input.
#include <gtest/gtest.h>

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
  EXPECT_EQ(replay.bytes_per_step(), 4 * 3 + 4 * (1 + 2) + 9);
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
  torch::serialize::OutputArchive out;
  replay.save(out);
  std::stringstream bytes;
  out.save_to(bytes);
  ReplayBuffer copy(pixel_layout(16));
  torch::serialize::InputArchive in;
  in.load_from(bytes);
  copy.load(in);
  auto g1 = make_generator(9, GeneratorRole::kReplay);
  auto g2 = make_generator(9, GeneratorRole::kReplay);
  auto a = replay.sample(64, 3, g1), b = copy.sample(64, 3, g2);
  EXPECT_TRUE(torch::equal(a.obs, b.obs));
  EXPECT_TRUE(torch::equal(a.future_obs, b.future_obs));
  EXPECT_TRUE(torch::equal(a.action, b.action));
  ReplayBuffer other(pixel_layout(32));
  bytes.seekg(0);
  torch::serialize::InputArchive in2;
  in2.load_from(bytes);
  EXPECT_THROW(other.load(in2), std::runtime_error);
  EXPECT_EQ(other.total_steps_added(), 0);
}

}  // namespace
}  // namespace prospec::core
