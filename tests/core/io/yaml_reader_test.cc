#include "core/io/yaml_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>
#include <random>

namespace camloc::io::internal {
namespace {

using ::testing::HasSubstr;

YamlNode Parse(const std::string& text) {
  auto r = ParseYaml("t.yaml", text);
  EXPECT_TRUE(r.ok()) << r.message();
  return r.ok() ? *r : YamlNode{};
}

std::string ParseError(const std::string& text) {
  auto r = ParseYaml("t.yaml", text);
  EXPECT_FALSE(r.ok()) << "accepted:\n" << text;
  return r.ok() ? "" : r.message();
}

double Num(const YamlNode* n) {
  double v = std::nan("");
  EXPECT_TRUE(n != nullptr && n->AsNumber(&v));
  return v;
}

TEST(YamlReader, BlockMapsSequencesAndScalars) {
  const YamlNode root = Parse(
      "%YAML:1.0\n---\n# comment\n"
      "a: 1\n"
      "b:   -2.5e+03   # trailing comment\n"
      "name: bob's rig\n"
      "quoted: \"x: y # not a comment\"\n"
      "single: 'it''s'\n"
      "\"quoted key\": .5\n"
      "nested:\n  rows: 3\n  inner:\n    deep: 0.\n"
      "seq:\n  - 1\n  - two\n  - [3, 4]\n"
      "flat_seq:\n- x\n- y\n"
      "items:\n  - k: 1\n    j: 2\n  - k: 3\n"
      "empty:\n"
      "last: end\n"
      "...\n"
      "ignored after the end: 1\n");
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(Num(root.Find("a")), 1.0);
  EXPECT_EQ(Num(root.Find("b")), -2500.0);
  EXPECT_EQ(root.Find("b")->line, 5);
  EXPECT_EQ(root.Find("name")->scalar, "bob's rig");
  EXPECT_EQ(root.Find("quoted")->scalar, "x: y # not a comment");
  EXPECT_TRUE(root.Find("quoted")->quoted);
  EXPECT_EQ(root.Find("single")->scalar, "it's");
  EXPECT_EQ(Num(root.Find("quoted key")), 0.5);
  const YamlNode* nested = root.Find("nested");
  ASSERT_TRUE(nested && nested->IsMap());
  EXPECT_EQ(nested->line, 10) << "a block value has its key's line";
  EXPECT_EQ(nested->Find("rows")->line, 11);
  EXPECT_EQ(Num(nested->Find("rows")), 3.0);
  EXPECT_EQ(Num(nested->Find("inner")->Find("deep")), 0.0);
  const YamlNode* seq = root.Find("seq");
  ASSERT_TRUE(seq && seq->IsSeq());
  ASSERT_EQ(seq->items.size(), 3u);
  EXPECT_EQ(seq->items[1].scalar, "two");
  ASSERT_TRUE(seq->items[2].IsSeq());
  EXPECT_EQ(Num(&seq->items[2].items[1]), 4.0);
  ASSERT_TRUE(root.Find("flat_seq")->IsSeq());
  EXPECT_EQ(root.Find("flat_seq")->items.size(), 2u);
  const YamlNode* items = root.Find("items");
  ASSERT_TRUE(items && items->IsSeq());
  ASSERT_EQ(items->items.size(), 2u);
  EXPECT_EQ(Num(items->items[0].Find("j")), 2.0);
  EXPECT_EQ(Num(items->items[1].Find("k")), 3.0);
  EXPECT_TRUE(root.Find("empty")->IsNull());
  EXPECT_EQ(root.Find("last")->scalar, "end");
  EXPECT_EQ(root.Find("ignored after the end"), nullptr);
}

TEST(YamlReader, FlowCollectionsSpanLinesAndNest) {
  const YamlNode root = Parse(
      "m: !!opencv-matrix\n"
      "   rows: 2\n"
      "   data: [ 1., 2.,   # first row\n"
      "       3., 4. ]\n"
      "rows: [[1, 2], [3, 4],]\n"
      "map: {a: 1, \"b\": [x, y], c: }\n");
  const YamlNode* m = root.Find("m");
  ASSERT_TRUE(m && m->IsMap());
  EXPECT_EQ(m->tag, "!!opencv-matrix");
  const YamlNode* data = m->Find("data");
  ASSERT_TRUE(data && data->IsSeq());
  ASSERT_EQ(data->items.size(), 4u);
  EXPECT_EQ(Num(&data->items[3]), 4.0);
  EXPECT_EQ(data->items[3].line, 4);
  const YamlNode* rows = root.Find("rows");
  ASSERT_EQ(rows->items.size(), 2u);
  EXPECT_EQ(Num(&rows->items[1].items[0]), 3.0);
  const YamlNode* map = root.Find("map");
  ASSERT_TRUE(map && map->IsMap());
  EXPECT_EQ(Num(map->Find("a")), 1.0);
  EXPECT_EQ(map->Find("b")->items[1].scalar, "y");
  EXPECT_TRUE(map->Find("c")->IsNull());
}

TEST(YamlReader, NumbersAreDecimalOnly) {
  const YamlNode root = Parse("a: 0x10\nb: inf\nc: .inf\nd: \"5\"\ne: 1e999\nf: -.5E-2\ng: 1.2.3\n");
  double v = 0;
  EXPECT_FALSE(root.Find("a")->AsNumber(&v));
  EXPECT_FALSE(root.Find("b")->AsNumber(&v));
  ASSERT_TRUE(root.Find("c")->AsNumber(&v));
  EXPECT_TRUE(std::isinf(v));
  EXPECT_FALSE(root.Find("d")->AsNumber(&v)) << "quoted text is not a number";
  EXPECT_FALSE(root.Find("e")->AsNumber(&v)) << "out of range";
  ASSERT_TRUE(root.Find("f")->AsNumber(&v));
  EXPECT_DOUBLE_EQ(v, -0.005);
  EXPECT_FALSE(root.Find("g")->AsNumber(&v));
}

struct Bad {
  const char* name;
  const char* text;
  const char* expected;
};

class YamlReaderBad : public ::testing::TestWithParam<Bad> {};

TEST_P(YamlReaderBad, FailsWithLine) {
  EXPECT_THAT(ParseError(GetParam().text), HasSubstr(GetParam().expected));
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, YamlReaderBad,
    ::testing::Values(
        Bad{"unclosed_list", "a: [1, 2\n", "t.yaml:1: a '[' is never closed"},
        Bad{"unclosed_map", "a: 1\nb: {x: 1\n\n", "t.yaml:2: a '{' is never closed"},
        Bad{"map_key_at_end", "a: {x: 1, y", "t.yaml:1: a '{' is never closed"},
        Bad{"closes_nothing", "a: 640]\n", "t.yaml:1: ']' closes nothing"},
        Bad{"stray_line", "a: 1\nncv-\n]", "t.yaml:2: expected 'key: value', got 'ncv-'"},
        Bad{"no_space_after_colon", "  s:7\n", "t.yaml:1: expected 'key: value'"},
        Bad{"duplicate_key", "a: 1\na: 2\n", "t.yaml:2: key 'a' appears twice"},
        Bad{"text_after_list", "a: [1, 2] x\n", "t.yaml:1: unexpected text after the list"},
        Bad{"empty_entry", "a: [1,, 2]\n", "empty entry"},
        Bad{"unterminated_quote", "a: 'open\n", "t.yaml:1: unterminated quoted string"},
        Bad{"tab_indent", "a:\n\tb: 1\n", "t.yaml:2: a tab in the indentation"},
        Bad{"anchor", "a: &x 1\n", "anchors and aliases"},
        Bad{"block_scalar", "a: |\n  text\n", "block scalars"},
        Bad{"continued_value", "a: 1\n  b: 2\n", "t.yaml:2: unexpected indentation"},
        Bad{"dedent_mismatch", "a:\n    b: 1\n  c: 2\n", "t.yaml:3: unexpected indentation"},
        Bad{"nested_colon", "a: b: c\n", "t.yaml:1: a 'key: value' inside a value"},
        Bad{"dash_in_map", "a: 1\n- b\n", "t.yaml:2: a '- item' among the 'key: value' lines"},
        Bad{"second_document", "a: 1\n---\nb: 2\n", "t.yaml:2: a second document"},
        Bad{"late_directive", "a: 1\n%YAML 1.2\n", "t.yaml:2: a directive"},
        Bad{"local_tag", "a: !x 1\n", "unsupported tag"},
        Bad{"bad_escape", "a: \"\\q\"\n", "unsupported escape"},
        Bad{"duplicate_flow_key", "a: 1\nb: {k: 1, k: 2}\n", "t.yaml:2: key 'k' appears twice"},
        Bad{"dashes_key", "d---ortion: [1, 2\n", "never closed"}),
    [](const ::testing::TestParamInfo<Bad>& info) { return std::string(info.param.name); });

TEST(YamlReader, DeepNestingIsRefusedNotRecursedInto) {
  const std::string flow = "a: " + std::string(100000, '[') + "\n";
  EXPECT_THAT(ParseError(flow), HasSubstr("nested more than 64 deep"));
  std::string block;
  for (int i = 0; i < 200; ++i) block += std::string(i, ' ') + "k:\n";
  EXPECT_THAT(ParseError(block), HasSubstr("nested more than 64 deep"));
  std::string dashes = "a:\n";
  for (int i = 0; i < 200; ++i) dashes += "- ";
  dashes += "1\n";
  EXPECT_THAT(ParseError(dashes), HasSubstr("nested more than 64 deep"));
}

TEST(YamlReader, EmptyAndCommentOnlyDocumentsAreNull) {
  EXPECT_TRUE(Parse("").IsNull());
  EXPECT_TRUE(Parse("%YAML:1.0\n---\n# nothing\n\n").IsNull());
}

// Whatever OpenCV's FileStorage writes, the reader reads back to the same numbers.
TEST(YamlReader, ReadsWhatOpenCvWrites) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int trial = 0; trial < 20; ++trial) {
    const int rows = 1 + trial % 4, cols = 1 + (trial * 7) % 5;
    cv::Mat m(rows, cols, CV_64F);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) m.at<double>(r, c) = trial % 3 == 0 ? std::round(u(rng)) : u(rng) * 1e-9 * (c + 1);
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    fs.writeComment("a comment: with a colon");
    fs << "width" << 640 << "name" << "rig 2" << "matrix" << m;
    fs << "list" << "[" << 1.5 << 2 << "]";
    fs << "map" << "{" << "x" << -3 << "}";
    const std::string text = fs.releaseAndGetString();
    const YamlNode root = Parse(text);
    ASSERT_TRUE(root.IsMap()) << text;
    EXPECT_EQ(Num(root.Find("width")), 640.0);
    EXPECT_EQ(root.Find("name")->scalar, "rig 2");
    const YamlNode* mat = root.Find("matrix");
    ASSERT_TRUE(mat && mat->IsMap()) << text;
    EXPECT_EQ(mat->tag, "!!opencv-matrix");
    EXPECT_EQ(Num(mat->Find("rows")), rows);
    EXPECT_EQ(Num(mat->Find("cols")), cols);
    const YamlNode* data = mat->Find("data");
    ASSERT_TRUE(data && data->IsSeq());
    ASSERT_EQ(data->items.size(), static_cast<size_t>(rows * cols)) << text;
    for (int i = 0; i < rows * cols; ++i) EXPECT_EQ(Num(&data->items[i]), m.at<double>(i / cols, i % cols)) << text;
    EXPECT_EQ(Num(&root.Find("list")->items[0]), 1.5);
    EXPECT_EQ(Num(root.Find("map")->Find("x")), -3.0);
  }
}

}  // namespace
}  // namespace camloc::io::internal
