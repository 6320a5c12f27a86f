#include "core/annotate/annotation_set.h"

#include "core/base/status.h"

#include <gtest/gtest.h>

namespace camloc::annotate {
namespace {

FrameAnnotation Make(int64_t frame, std::set<std::string> tags, int severity, bool bookmark = false,
                     std::string note = "") {
  FrameAnnotation a;
  a.frame = frame;
  a.tags = std::move(tags);
  a.severity = severity;
  a.bookmark = bookmark;
  a.note = std::move(note);
  return a;
}

TEST(AnnotationSet, StartsWithDefaultVocabulary) {
  AnnotationSet s;
  EXPECT_EQ(s.tags(), DefaultTags());
  EXPECT_EQ(s.tags().size(), 8u);
  EXPECT_TRUE(s.HasTagInVocabulary("motion blur"));
  EXPECT_TRUE(s.empty());
}

TEST(AnnotationSet, PutEmptyErasesAndUnknownTagJoinsVocabulary) {
  AnnotationSet s;
  s.Put(Make(4, {"fog"}, 1));
  EXPECT_TRUE(s.HasTagInVocabulary("fog"));
  EXPECT_EQ(s.tags().back(), "fog");
  ASSERT_NE(s.Find(4), nullptr);
  s.Put(Make(4, {}, 0));
  EXPECT_EQ(s.Find(4), nullptr);
  EXPECT_EQ(s.Get(4).frame, 4);
  EXPECT_TRUE(s.Get(4).IsEmpty());
  EXPECT_THROW(s.Put(Make(-1, {"x"}, 1)), CheckError);
  EXPECT_THROW(s.Put(Make(1, {"x"}, 4)), CheckError);
}

TEST(AnnotationSet, Queries) {
  AnnotationSet s;
  s.Put(Make(10, {"occlusion", "dynamic object"}, 2, true, "bus passes"));
  s.Put(Make(3, {"occlusion"}, 1));
  s.Put(Make(7, {"low texture"}, 3, true));
  s.Put(Make(20, {}, 0, false, "check"));
  EXPECT_EQ(s.FramesWithTag("occlusion"), (std::vector<int64_t>{3, 10}));
  EXPECT_EQ(s.Bookmarks(), (std::vector<int64_t>{7, 10}));
  AnnotationFilter f;
  f.min_severity = 2;
  EXPECT_EQ(s.Query(f), (std::vector<int64_t>{7, 10}));
  f = {};
  f.all_of_tags = {"occlusion", "dynamic object"};
  EXPECT_EQ(s.Query(f), (std::vector<int64_t>{10}));
  f = {};
  f.any_of_tags = {"low texture", "dynamic object"};
  f.first_frame = 8;
  EXPECT_EQ(s.Query(f), (std::vector<int64_t>{10}));
  f = {};
  f.note_contains = "bus";
  ASSERT_EQ(s.Filtered(f).size(), 1u);
  EXPECT_EQ(s.Filtered(f)[0].frame, 10);
  const auto counts = s.TagCounts();
  EXPECT_EQ(counts.at("occlusion"), 2);
  EXPECT_EQ(counts.at("motion blur"), 0);
  EXPECT_EQ(s.NextAnnotated(3), std::optional<int64_t>(7));
  EXPECT_EQ(s.NextAnnotated(7, /*bookmarks_only=*/true), std::optional<int64_t>(10));
  EXPECT_EQ(s.NextAnnotated(20), std::nullopt);
  EXPECT_EQ(s.PreviousAnnotated(10), std::optional<int64_t>(7));
  EXPECT_EQ(s.PreviousAnnotated(7, true), std::nullopt);
}

TEST(Severity, NamesRoundTrip) {
  for (int s = 0; s <= kSeverityMax; ++s) {
    EXPECT_EQ(ParseSeverity(SeverityName(s)), std::optional<int>(s));
    EXPECT_EQ(ParseSeverity(std::to_string(s)), std::optional<int>(s));
  }
  EXPECT_EQ(ParseSeverity("severe"), std::nullopt);
  EXPECT_EQ(ParseSeverity("4"), std::nullopt);
}

}  // namespace
}  // namespace camloc::annotate
