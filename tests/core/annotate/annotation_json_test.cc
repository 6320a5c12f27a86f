#include "core/annotate/annotation_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace camloc::annotate {
namespace {

using ::testing::HasSubstr;

AnnotationSet Sample() {
  AnnotationSet s;
  FrameAnnotation a;
  a.frame = 12;
  a.tags = {"occlusion", "dynamic object"};
  a.severity = 2;
  a.note = "a bus, \"quoted\", and a comma\nsecond line";
  a.bookmark = true;
  s.Put(a);
  a = {};
  a.frame = 3;
  a.tags = {"new tag"};
  a.severity = 3;
  s.Put(a);
  a = {};
  a.frame = 40;
  a.note = "ünïcode note";
  s.Put(a);
  s.SetDismissed(99, true);
  return s;
}

TEST(AnnotationJson, RoundTrip) {
  const AnnotationSet s = Sample();
  const std::string text = AnnotationsToJson(s);
  EXPECT_THAT(text, HasSubstr("\"version\": 1"));
  auto back = AnnotationsFromJson(text, "mem");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(*back, s);
  EXPECT_EQ(AnnotationsToJson(*back), text);  // deterministic
}

TEST(AnnotationJson, OptionalFieldsAndSeverityNames) {
  auto r = AnnotationsFromJson(R"({"version": 1, "frames": [{"frame": 5}, {"frame": 6, "severity": "high"}]})", "mem");
  ASSERT_TRUE(r.ok()) << r.message();
  // Frame 5 carries nothing and is not stored; the default vocabulary applies.
  EXPECT_EQ(r->size(), 1u);
  EXPECT_EQ(r->Get(6).severity, kSeverityHigh);
  EXPECT_EQ(r->tags(), DefaultTags());
}

struct BadCase {
  const char* text;
  LoadErrorKind kind;
  const char* expect;  // substring of the message
};

TEST(AnnotationJson, ErrorsNameTheProblem) {
  const BadCase cases[] = {
      {"{\"version\": 1, \"frames\": [}", LoadErrorKind::kMalformed, "byte 26"},
      {"{\"version\": 1,\n \"frames\": [\n {\"frame\": 1,}]}", LoadErrorKind::kMalformed, "line 3"},
      {"", LoadErrorKind::kMalformed, "not valid JSON"},
      {"[1, 2]", LoadErrorKind::kSchema, "expected a JSON object"},
      {"{\"frames\": []}", LoadErrorKind::kSchema, "missing key \"version\""},
      {"{\"version\": \"1\", \"frames\": []}", LoadErrorKind::kSchema, "/version: expected an integer, found string"},
      {"{\"version\": 1}", LoadErrorKind::kSchema, "missing key \"frames\""},
      {"{\"version\": 1, \"frames\": {}}", LoadErrorKind::kSchema, "/frames: expected an array"},
      {"{\"version\": 1, \"frames\": [{\"frame\": \"7\"}]}", LoadErrorKind::kSchema, "/frames/0/frame: expected a non-negative integer, found string"},
      {"{\"version\": 1, \"frames\": [{\"frame\": -2}]}", LoadErrorKind::kSchema, "found -2"},
      {"{\"version\": 1, \"frames\": [{\"frame\": 1, \"severity\": 7}]}", LoadErrorKind::kSchema, "/frames/0/severity"},
      {"{\"version\": 1, \"frames\": [{\"frame\": 1, \"tags\": \"occlusion\"}]}", LoadErrorKind::kSchema, "/frames/0/tags: expected an array"},
      {"{\"version\": 1, \"frames\": [{\"frame\": 1, \"tags\": [3]}]}", LoadErrorKind::kSchema, "/frames/0/tags/0"},
      {"{\"version\": 1, \"frames\": [{\"frame\": 1, \"bookmark\": 1}]}", LoadErrorKind::kSchema, "/frames/0/bookmark: expected true or false"},
      {"{\"version\": 1, \"frames\": [{\"frame\": 1, \"note\": 5}]}", LoadErrorKind::kSchema, "/frames/0/note"},
      {"{\"version\": 1, \"frames\": [{\"frame\": 1, \"note\": \"a\"}, {\"frame\": 1}]}", LoadErrorKind::kSchema, "appears twice"},
      {"{\"version\": 1, \"tags\": [\"a\", null], \"frames\": []}", LoadErrorKind::kSchema, "/tags/1"},
      {"{\"version\": 1, \"frames\": [], \"dismissed_suggestions\": [\"x\"]}", LoadErrorKind::kSchema, "/dismissed_suggestions/0"},
      {"{\"version\": 2, \"frames\": []}", LoadErrorKind::kNewerVersion, "version 2 is newer"},
  };
  for (const auto& c : cases) {
    LoadErrorKind kind = LoadErrorKind::kNone;
    auto r = AnnotationsFromJson(c.text, "seq/annotations.json", &kind);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(kind, c.kind) << c.text << " -> " << r.message();
    EXPECT_THAT(r.message(), HasSubstr("seq/annotations.json")) << c.text;
    EXPECT_THAT(r.message(), HasSubstr(c.expect)) << c.text << " -> " << r.message();
  }
}

TEST(AnnotationJson, Csv) {
  const std::string csv = AnnotationsToCsv(Sample());
  EXPECT_EQ(csv,
            "frame,severity,bookmark,tags,note\n"
            "3,high,0,new tag,\n"
            "12,medium,1,dynamic object;occlusion,\"a bus, \"\"quoted\"\", and a comma\nsecond line\"\n"
            "40,none,0,,ünïcode note\n");
  AnnotationFilter f;
  f.bookmarked_only = true;
  const std::string bookmarked = AnnotationsToCsv(Sample(), f);
  // Header and frame 12, whose quoted note holds a newline.
  EXPECT_EQ(std::count(bookmarked.begin(), bookmarked.end(), '\n'), 3);
  EXPECT_EQ(bookmarked.find("\n3,"), std::string::npos);
  auto filtered = AnnotationsFromJson(AnnotationsToJson(Sample(), f), "mem");
  ASSERT_TRUE(filtered.ok());
  EXPECT_EQ(filtered->size(), 1u);
}

}  // namespace
}  // namespace camloc::annotate
