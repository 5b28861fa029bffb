// ObservationSequencer: where an observation stands in the stream by its seq.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "prospec/agent/observation_sequencer.h"

namespace prospec::agent {
namespace {

// Admits seq and, like the runtime, opens a segment whenever it does not continue one.
Admission take(ObservationSequencer& s, uint64_t seq, bool first) {
  auto a = s.admit(seq, first);
  if (!a.continues) s.open_segment();
  return a;
}

TEST(ObservationSequencer, ConsecutiveStepsContinueTheSegment) {
  ObservationSequencer s;
  auto a = take(s, 0, true);
  EXPECT_FALSE(a.continues);  // the episode's first step starts the segment
  EXPECT_TRUE(a.note.empty());
  for (uint64_t seq = 1; seq < 5; ++seq) {
    a = take(s, seq, false);
    EXPECT_TRUE(a.continues) << seq;
    EXPECT_TRUE(a.note.empty()) << a.note;
  }
}

TEST(ObservationSequencer, AGapStartsANewSegment) {
  ObservationSequencer s;
  take(s, 0, true);
  take(s, 1, false);
  auto a = take(s, 4, false);
  EXPECT_FALSE(a.continues);
  EXPECT_EQ(a.note, "observations 2..3 missing: new segment");
  EXPECT_TRUE(take(s, 5, false).continues);
}

TEST(ObservationSequencer, ARestartAndAResyncAreFollowedAtOnce) {
  ObservationSequencer s;
  for (uint64_t seq = 0; seq < 6; ++seq) take(s, seq, seq == 0);
  auto a = take(s, 0, true);
  EXPECT_FALSE(a.continues);
  EXPECT_EQ(a.note, "simulator restarted (seq 0 after 5): new episode");
  EXPECT_TRUE(take(s, 1, false).continues);
  a = take(s, 1, false);  // not the one answered last (none remembered here): a resync
  EXPECT_FALSE(a.continues);
  EXPECT_NE(a.note.find("re-synchronised (seq 1 after 1)"), std::string::npos) << a.note;
}

TEST(ObservationSequencer, AStraySeqCannotStallTheStream) {
  // A foreign publisher's huge seq was taken: the simulator's next seq, far below, is followed.
  ObservationSequencer s;
  take(s, 0, true);
  take(s, 1, false);
  const uint64_t stray = uint64_t{1} << 63;
  take(s, stray, false);
  auto a = take(s, 2, false);
  EXPECT_FALSE(a.continues);
  EXPECT_NE(a.note.find("re-synchronised"), std::string::npos);
  EXPECT_TRUE(take(s, 3, false).continues);
  // ... even the largest seq, for which seq + 1 overflows.
  take(s, std::numeric_limits<uint64_t>::max(), false);
  EXPECT_FALSE(take(s, 4, false).continues);
  EXPECT_TRUE(take(s, 5, false).continues);
}

TEST(ObservationSequencer, ANewEpisodeWithoutLastCutsTheOpenOne) {
  ObservationSequencer s;
  take(s, 0, true);
  take(s, 1, false);
  auto a = take(s, 2, true);
  EXPECT_FALSE(a.continues);
  EXPECT_EQ(a.note, "new episode without 'last': the previous one is left unfinished");
}

TEST(ObservationSequencer, ABrokenSegmentIsNotContinued) {
  ObservationSequencer s;
  take(s, 0, true);
  s.break_segment();  // e.g. the episode's last step, or a refusal
  auto a = take(s, 1, false);
  EXPECT_FALSE(a.continues);
  EXPECT_TRUE(a.note.empty());  // nothing unusual about the seq itself
}

TEST(ObservationSequencer, OnlyTheSeqAnsweredLastIsARepeat) {
  ObservationSequencer s;
  EXPECT_FALSE(s.repeat_answer(0));
  s.remember_answer(7, {0.5, -0.5});
  ASSERT_TRUE(s.repeat_answer(7));
  EXPECT_EQ(*s.repeat_answer(7), (std::vector<double>{0.5, -0.5}));
  EXPECT_FALSE(s.repeat_answer(6));
  s.remember_answer(8, {0.1, 0.2});
  EXPECT_FALSE(s.repeat_answer(7));
  EXPECT_EQ(*s.repeat_answer(8), (std::vector<double>{0.1, 0.2}));
}

}  // namespace
}  // namespace prospec::agent
