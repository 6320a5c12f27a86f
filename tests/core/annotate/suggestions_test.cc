#include "core/annotate/suggestions.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/testing/testing.h"

namespace camloc::annotate {
namespace {

using ::testing::HasSubstr;

std::vector<ErrorSample> Errors() {
  // Frames 0..19; failures: 4-6 (worst 5, trans 2.1 m), 9 (rotation 12 deg), 15 (trans 0.6 m).
  std::vector<ErrorSample> e;
  for (int i = 0; i < 20; ++i) e.push_back({i, 0.1, 0.5});
  e[4].trans_m = 0.8;
  e[5].trans_m = 2.1;
  e[6].trans_m = 0.9;
  e[9].rot_deg = 12.0;
  e[15].trans_m = 0.6;
  return e;
}

TEST(Suggestions, FromErrorsGroupsRunsAtTheWorstFrame) {
  SuggestOptions o;
  o.trans_threshold_m = 0.5;
  o.rot_threshold_deg = 5;
  o.merge_gap = 1;
  const auto s = SuggestFromErrors(Errors(), o);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].frame, 5);
  EXPECT_EQ(s[0].first_frame, 4);
  EXPECT_EQ(s[0].last_frame, 6);
  EXPECT_DOUBLE_EQ(s[0].value, 2.1);
  EXPECT_EQ(s[0].severity, kSeverityHigh);  // 4.2x the threshold
  EXPECT_THAT(s[0].reason, HasSubstr("trans error 2.100 m > 0.500 m"));
  EXPECT_EQ(s[1].frame, 9);
  EXPECT_EQ(s[1].severity, kSeverityMedium);  // 2.4x
  EXPECT_THAT(s[1].reason, HasSubstr("rot error 12.00 deg"));
  EXPECT_EQ(s[2].frame, 15);
  EXPECT_EQ(s[2].severity, kSeverityLow);
  // A larger gap merges 4-6 and 9 into one run.
  o.merge_gap = 2;
  EXPECT_EQ(SuggestFromErrors(Errors(), o).size(), 2u);
  // A higher threshold drops the mild one.
  o.merge_gap = 0;
  o.trans_threshold_m = 0.7;
  EXPECT_EQ(SuggestFromErrors(Errors(), o).size(), 2u);
}

TEST(Suggestions, FromConfidences) {
  std::vector<ConfidenceSample> c;
  for (int i = 0; i < 10; ++i) c.push_back({i, 0.9});
  c[3].confidence = 0.1;
  c[7].confidence = 0.3;
  SuggestOptions o;
  o.confidence_threshold = 0.5;
  o.merge_gap = 0;
  const auto s = SuggestFromConfidences(c, o);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].frame, 3);
  EXPECT_EQ(s[0].severity, kSeverityHigh);  // 0.5 / 0.1 = 5
  EXPECT_EQ(s[1].frame, 7);
  EXPECT_EQ(s[1].severity, kSeverityLow);   // 1.67
  EXPECT_THAT(s[1].reason, HasSubstr("confidence 0.300 < 0.500"));
}

TEST(Suggestions, NegativeValueHeadThresholds) {
  // EnforceNet's value estimates minus the pose loss: -1 is good, -9 bad.
  std::vector<ConfidenceSample> c;
  for (int i = 0; i < 10; ++i) c.push_back({i, -1.0});
  c[2].confidence = -9.0;
  c[6].confidence = -3.0;
  SuggestOptions o;
  o.confidence_threshold = -2.0;
  o.merge_gap = 0;
  const auto s = SuggestFromConfidences(c, o);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].frame, 2);
  EXPECT_EQ(s[0].severity, kSeverityHigh);  // -9 / -2 = 4.5
  EXPECT_EQ(s[1].frame, 6);
  EXPECT_EQ(s[1].severity, kSeverityLow);   // 1.5
  o.confidence_threshold = NAN;
  EXPECT_FALSE(o.Check().ok());
}

TEST(Suggestions, FromStartSpreads) {
  // Frames 4-5 disagree (a run, its worst frame 5), frame 9 a little; NaN (a frame of a
  // single-start run) is no signal.
  std::vector<SpreadSample> c;
  for (int i = 0; i < 10; ++i) c.push_back({i, 0.02});
  c[4].spread_m = 0.25;
  c[5].spread_m = 0.45;
  c[9].spread_m = 0.12;
  c[7].spread_m = NAN;
  SuggestOptions o;  // 0.1 m
  const auto s = SuggestFromSpreads(c, o);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].frame, 5);
  EXPECT_EQ(s[0].first_frame, 4);
  EXPECT_EQ(s[0].last_frame, 5);
  EXPECT_EQ(s[0].severity, kSeverityHigh);  // 0.45 / 0.1 = 4.5
  EXPECT_THAT(s[0].reason, HasSubstr("starts disagree by 0.450 m > 0.100 m"));
  EXPECT_EQ(s[1].frame, 9);
  EXPECT_EQ(s[1].severity, kSeverityLow);   // 1.2
  o.spread_threshold_m = 0.5;
  EXPECT_TRUE(SuggestFromSpreads(c, o).empty());
  o.spread_threshold_m = 0;
  EXPECT_FALSE(o.Check().ok());
  EXPECT_THROW(SuggestFromSpreads(c, o), CheckError);
}

TEST(Suggestions, BadOptionsAreCheckErrors) {
  SuggestOptions o;
  o.trans_threshold_m = 0;
  EXPECT_FALSE(o.Check().ok());
  EXPECT_THROW(SuggestFromErrors(Errors(), o), CheckError);
}

TEST(SuggestionReview, OneKeyPerDecisionAndSkipsDismissedLater) {
  const std::string dir = testing::MakeTempDir("camloc-suggest");
  auto store = AnnotationStore::OpenFile(dir + "/annotations.json");
  SuggestOptions o;
  SuggestionReview review(SuggestFromErrors(Errors(), o, &store->set()));
  ASSERT_EQ(review.size(), 3u);
  ASSERT_EQ(review.current()->frame, 5);
  ASSERT_TRUE(review.Accept(store.get(), {"dynamic object"}).ok());
  ASSERT_EQ(review.current()->frame, 9);
  ASSERT_TRUE(review.Dismiss(store.get()).ok());
  review.Skip();
  EXPECT_TRUE(review.done());
  EXPECT_EQ(review.current(), nullptr);
  EXPECT_THROW(review.Skip(), CheckError);
  EXPECT_EQ(review.count(SuggestionReview::Decision::kAccepted), 1u);
  EXPECT_EQ(review.count(SuggestionReview::Decision::kDismissed), 1u);
  EXPECT_EQ(review.count(SuggestionReview::Decision::kSkipped), 1u);

  const FrameAnnotation a = store->set().Get(5);
  EXPECT_TRUE(a.bookmark);
  EXPECT_EQ(a.severity, kSeverityHigh);
  EXPECT_TRUE(a.HasTag("dynamic object"));
  EXPECT_THAT(a.note, HasSubstr("trans error"));
  EXPECT_EQ(store->set().dismissed().count(9), 1u);
  // Saved: a fresh store sees the decisions; a new round suggests only the skipped one.
  auto reopened = AnnotationStore::OpenFile(dir + "/annotations.json");
  const auto again = SuggestFromErrors(Errors(), o, &reopened->set());
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].frame, 15);
  // Back to the skipped one and decide it.
  EXPECT_TRUE(review.NextUndecided());
  EXPECT_EQ(review.current()->frame, 15);
  ASSERT_TRUE(review.Accept(store.get()).ok());
  EXPECT_FALSE(review.NextUndecided());
  // Every decision is undoable through the store.
  ASSERT_TRUE(store->Undo().ok());
  ASSERT_TRUE(store->Undo().ok());
  EXPECT_EQ(store->set().dismissed().count(9), 0u);
  ASSERT_TRUE(store->Undo().ok());
  EXPECT_EQ(store->set().Find(5), nullptr);
  EXPECT_TRUE(review.Back());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camloc::annotate
