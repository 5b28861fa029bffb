// ObservationRounds: which waiting observations go together into a round (the order replay
// additions take in reproducible mode), a stream that leaves and rejoins, re-sends, a full
// queue. Driven with plain values and a fake clock (seconds).
#include "prospec/agent/observation_rounds.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace prospec::agent {
namespace {

using Rounds = ObservationRounds<std::string>;

// Takes the round's observations, in stream order.
std::vector<std::string> take_round(Rounds& rounds, const Rounds::Round& round, double now) {
  std::vector<std::string> taken;
  for (int s : round.streams) taken.push_back(rounds.take(s, now));
  return taken;
}

TEST(ObservationRoundsTest, ARoundWaitsForEveryPresentStreamWhateverTheArrivalOrder) {
  Rounds rounds(3, /*complete_rounds=*/true, 5.0, 100);
  // Two arrival orders of the same three observations give the same round.
  for (const std::vector<int>& order : {std::vector<int>{2, 0, 1}, {1, 2, 0}}) {
    for (size_t i = 0; i < order.size(); ++i) {
      const int s = order[i];
      rounds.offer(s, 7, "s" + std::to_string(s) + "#7", 0.1 * static_cast<double>(i));
      if (i + 1 < order.size()) {
        EXPECT_FALSE(rounds.next_round(0.3)) << "incomplete round";
      }
    }
    const auto round = rounds.next_round(0.3);
    ASSERT_TRUE(round);
    EXPECT_EQ(round->streams, (std::vector<int>{0, 1, 2}));
    EXPECT_TRUE(round->left.empty());
    EXPECT_EQ(take_round(rounds, *round, 0.3), (std::vector<std::string>{"s0#7", "s1#7", "s2#7"}));
    EXPECT_FALSE(rounds.next_round(0.3));
  }
}

TEST(ObservationRoundsTest, TwoWaitingOnOneStreamEnterTwoRoundsInArrivalOrder) {
  Rounds rounds(2, true, 5.0, 100);
  rounds.offer(0, 10, "last", 0);  // an episode's last observation, then the next one's first
  rounds.offer(0, 11, "first", 0);
  rounds.offer(1, 4, "b4", 0);
  auto round = rounds.next_round(0);
  ASSERT_TRUE(round);
  EXPECT_EQ(take_round(rounds, *round, 0), (std::vector<std::string>{"last", "b4"}));
  EXPECT_FALSE(rounds.next_round(0));  // stream 1 has nothing for the second round yet
  rounds.offer(1, 5, "b5", 1);
  round = rounds.next_round(1);
  ASSERT_TRUE(round);
  EXPECT_EQ(take_round(rounds, *round, 1), (std::vector<std::string>{"first", "b5"}));
}

TEST(ObservationRoundsTest, ASilentStreamLeavesAfterTheTimeoutAndRejoinsWithItsNext) {
  Rounds rounds(2, true, 5.0, 100);
  rounds.offer(0, 1, "a1", 10.0);
  EXPECT_FALSE(rounds.next_round(14.9));  // stream 1 may still come
  auto round = rounds.next_round(15.0);
  ASSERT_TRUE(round);
  EXPECT_EQ(round->streams, std::vector<int>{0});
  EXPECT_EQ(round->left, std::vector<int>{1});
  EXPECT_FALSE(rounds.present(1));
  EXPECT_EQ(take_round(rounds, *round, 15.0), std::vector<std::string>{"a1"});
  // Without stream 1 the others go on at once, and it is said to have left only once.
  rounds.offer(0, 2, "a2", 15.1);
  round = rounds.next_round(15.1);
  ASSERT_TRUE(round);
  EXPECT_TRUE(round->left.empty());
  take_round(rounds, *round, 15.1);
  // It publishes again: back in the rounds, which take one of each stream once more.
  EXPECT_TRUE(rounds.offer(1, 9, "b9", 16.0).rejoined);
  EXPECT_TRUE(rounds.present(1));
  EXPECT_FALSE(rounds.next_round(16.0));  // waits for stream 0's next
  rounds.offer(0, 3, "a3", 16.5);
  round = rounds.next_round(16.5);
  ASSERT_TRUE(round);
  EXPECT_EQ(take_round(rounds, *round, 16.5), (std::vector<std::string>{"a3", "b9"}));
  rounds.offer(0, 4, "a4", 17.0);
  EXPECT_FALSE(rounds.next_round(17.0));  // and stream 1's
}

TEST(ObservationRoundsTest, AsyncModeAndASingleStreamActOnWhateverWaits) {
  Rounds async(2, /*complete_rounds=*/false, 5.0, 100);
  async.offer(1, 3, "b3", 0);
  auto round = async.next_round(0);
  ASSERT_TRUE(round);
  EXPECT_EQ(round->streams, std::vector<int>{1});
  Rounds single(1, true, 5.0, 100);
  single.offer(0, 3, "a3", 0);
  EXPECT_TRUE(single.next_round(0));
}

TEST(ObservationRoundsTest, AReSendReplacesTheNewestWaitingAndAFullQueueDropsItsOldest) {
  Rounds rounds(2, true, 5.0, 3);
  EXPECT_FALSE(rounds.offer(0, 1, "a1", 0).replaced);
  EXPECT_TRUE(rounds.offer(0, 1, "a1 again", 0).replaced);
  EXPECT_EQ(rounds.waiting(0), 1u);
  rounds.offer(0, 2, "a2", 0);
  rounds.offer(0, 3, "a3", 0);
  const auto full = rounds.offer(0, 4, "a4", 0);
  EXPECT_EQ(full.dropped, 3u);  // what the log line says: how many waited
  EXPECT_EQ(rounds.waiting(0), 3u);
  rounds.offer(1, 1, "b1", 0);
  const auto round = rounds.next_round(0);
  ASSERT_TRUE(round);
  EXPECT_EQ(take_round(rounds, *round, 0), (std::vector<std::string>{"a2", "b1"}));
}

TEST(ObservationRoundsTest, BadArgumentsAreRefused) {
  EXPECT_THROW(Rounds(0, true, 5.0, 100), std::invalid_argument);
  EXPECT_THROW(Rounds(2, true, 0.0, 100), std::invalid_argument);
  EXPECT_THROW(Rounds(2, true, 5.0, 0), std::invalid_argument);
  Rounds rounds(2, true, 5.0, 100);
  EXPECT_THROW(rounds.offer(2, 1, "x", 0), std::out_of_range);
  EXPECT_THROW(rounds.take(0, 0), std::logic_error);
}

}  // namespace
}  // namespace prospec::agent
