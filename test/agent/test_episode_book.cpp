// EpisodeBook: each stream's episode mode, return and the run's milestones (env steps).
#include <gtest/gtest.h>

#include <optional>

#include "prospec/agent/episode_book.h"

namespace prospec::agent {
namespace {

EpisodeBookSettings every_1000(int eval_episodes, int64_t autosave_every = 0) {
  EpisodeBookSettings s;
  s.evaluation.every_env_steps = 1000;
  s.evaluation.episodes = eval_episodes;
  s.evaluation.protocol_plans = false;
  s.evaluation.planner_enabled = false;
  s.autosave_every_env_steps = autosave_every;
  return s;
}

// A run whose evaluation at 0 env steps is done (the tests below start from there).
const EvaluationsSoFar kStartEvaluated{0, 0};

TEST(EpisodeBook, TrainsUntilAnEvaluationIsDueThenEvaluatesFromTheNextEpisode) {
  EpisodeBook book(1, every_1000(1), kStartEvaluated);
  EXPECT_FALSE(book.begin(0).evaluation);
  book.add_reward(0, 2.0);
  book.add_reward(0, 3.0);
  EXPECT_FALSE(book.training_step(1000).autosave);  // no autosave period: never
  auto f = book.finish(0);
  EXPECT_FALSE(f.mode.evaluation);
  EXPECT_DOUBLE_EQ(f.episode_return, 5.0);
  EXPECT_TRUE(book.begin(0).evaluation);  // due at 1000: this episode evaluates
  book.add_reward(0, 7.0);
  f = book.finish(0);
  EXPECT_TRUE(f.mode.evaluation);
  EXPECT_TRUE(f.evaluation_complete);
  EXPECT_DOUBLE_EQ(f.episode_return, 7.0);  // the return starts again with each episode
  EXPECT_FALSE(book.begin(0).evaluation);
}

// The progress line's "evaluating, episode i of n": both modes' episodes count, the one running
// included; {0, 0} outside an evaluation.
TEST(EpisodeBook, AnEvaluationsProgressCountsTheEpisodesStartedOfBothModes) {
  auto settings = every_1000(2);
  settings.evaluation.planner_enabled = true;  // 2 with the policy, 2 with the planner
  EpisodeBook book(1, settings, kStartEvaluated);
  book.begin(0);
  EXPECT_EQ(book.evaluation_progress(), (std::pair{0, 0}));  // training
  book.training_step(1000);
  book.finish(0);
  for (int i = 1; i <= 4; ++i) {
    EXPECT_TRUE(book.begin(0).evaluation);
    EXPECT_EQ(book.evaluation_progress(), (std::pair{i, 4}));
    book.finish(0);
  }
  EXPECT_EQ(book.evaluation_progress(), (std::pair{0, 0}));
  EXPECT_FALSE(book.begin(0).evaluation);
}

TEST(EpisodeBook, AutosavesAtEachMultipleOfItsPeriod) {
  EpisodeBook book(1, every_1000(1, 500), kStartEvaluated);
  book.begin(0);
  EXPECT_FALSE(book.training_step(499).autosave);
  EXPECT_TRUE(book.training_step(500).autosave);
  EXPECT_FALSE(book.training_step(900).autosave);
  EXPECT_TRUE(book.training_step(1000).autosave);
  book.restart({1200, 1000});  // a load: the next autosave is 1500, not 1200
  book.begin(0);
  EXPECT_FALSE(book.training_step(1499).autosave);
  EXPECT_TRUE(book.training_step(1500).autosave);
}

TEST(EpisodeBook, KeepsTheWeightsAtEachMultipleNamedByIt) {
  auto settings = every_1000(1);
  settings.keep_every_env_steps = 400;
  EpisodeBook book(1, settings, kStartEvaluated);
  book.begin(0);
  EXPECT_FALSE(book.training_step(399).keep);
  EXPECT_EQ(book.training_step(401).keep, std::optional<int64_t>(400));
  EXPECT_FALSE(book.training_step(500).keep);
  EXPECT_EQ(book.training_step(1250).keep, std::optional<int64_t>(800));  // 800 and 1200 passed
  EXPECT_FALSE(book.training_step(1250).autosave);                        // no autosave period
}

// A fresh book evaluates first (the run's 0 env steps); one loaded at a step its last
// evaluation's period has reached owes that evaluation from its next episode.
TEST(EpisodeBook, AFreshRunEvaluatesFirstAndALoadedOneOwesWhatItsCheckpointCameBefore) {
  EpisodeBook book(1, every_1000(1), EvaluationsSoFar{0, std::nullopt});
  EXPECT_TRUE(book.begin(0).evaluation);
  EXPECT_TRUE(book.finish(0).evaluation_complete);
  EXPECT_FALSE(book.begin(0).evaluation);
  book.restart({2000, 1000});  // saved at 2000 before its evaluation there
  EXPECT_TRUE(book.begin(0).evaluation);
  book.finish(0);
  book.restart({2000, 2000});  // the evaluation at 2000 is in eval.csv already
  EXPECT_FALSE(book.begin(0).evaluation);
}

// Two streams evaluate together: the evaluation is complete when the last of its episodes ends,
// even when the other stream has already finished its episode and not yet begun the next.
TEST(EpisodeBook, AnEvaluationCompletesWithItsLastEpisodeWhicheverStreamEndsIt) {
  EpisodeBook book(2, every_1000(2), kStartEvaluated);
  book.begin(0);
  book.begin(1);
  book.training_step(1000);
  book.finish(0);
  book.finish(1);
  ASSERT_TRUE(book.begin(0).evaluation);
  ASSERT_TRUE(book.begin(1).evaluation);
  EXPECT_FALSE(book.finish(0).evaluation_complete);  // stream 1's episode is under way
  EXPECT_TRUE(book.finish(1).evaluation_complete);   // stream 0 ended its own: none left
}

TEST(EpisodeBook, AnEvaluationEpisodeCutShortOrLeftRunsAgain) {
  EpisodeBook book(2, every_1000(1), kStartEvaluated);
  book.begin(0);
  book.training_step(1000);
  book.finish(0);
  ASSERT_TRUE(book.begin(0).evaluation);
  ASSERT_TRUE(book.begin(0).evaluation);  // its simulator restarted: the same episode again
  book.leave(0);                          // then it left: the other stream takes the episode
  EXPECT_FALSE(book.mode(0).evaluation);
  EXPECT_TRUE(book.begin(1).evaluation);
  EXPECT_TRUE(book.finish(1).evaluation_complete);
  EXPECT_FALSE(book.begin(1).evaluation);
}

TEST(EpisodeBook, ANewPeriodAppliesFromNowAndSurvivesARestart) {
  EpisodeBook book(1, every_1000(1), kStartEvaluated);
  book.begin(0);
  book.set_evaluation_every(300, 100);
  book.training_step(299);
  book.finish(0);
  EXPECT_FALSE(book.begin(0).evaluation);
  book.training_step(300);
  book.finish(0);
  EXPECT_TRUE(book.begin(0).evaluation);
  book.restart({350, 300});
  book.begin(0);
  book.training_step(600);
  book.finish(0);
  EXPECT_TRUE(book.begin(0).evaluation);  // 600, not 1000: the period set stays after a load
}

}  // namespace
}  // namespace prospec::agent
