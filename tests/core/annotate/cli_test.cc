#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/annotate/annotation_store.h"
#include "core/annotate/atomic_file.h"
#include "tests/testing/testing.h"

namespace camloc::annotate {
namespace {

using ::testing::HasSubstr;

// Runs camloc-cli with `args`; returns the exit code and fills `out` with stdout+stderr.
int RunCli(const std::string& args, std::string* out) {
  return testing::RunCommand(std::string(CAMLOC_CLI_PATH) + " " + args + " 2>&1", out);
}

TEST(AnnotationsCli, ListAndExport) {
  const std::string dir = testing::MakeTempDir("camloc-annotations-cli");
  {
    auto store = AnnotationStore::Open(dir);
    ASSERT_TRUE(store.ok());
    ASSERT_TRUE((*store)->ToggleTag(4, "occlusion").ok());
    ASSERT_TRUE((*store)->SetSeverity(4, 3).ok());
    ASSERT_TRUE((*store)->SetNote(9, "glare, low sun").ok());
    ASSERT_TRUE((*store)->ToggleBookmark(9).ok());
  }
  std::string out;
  ASSERT_EQ(RunCli("annotations list --sequence " + dir, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("occlusion"));
  EXPECT_THAT(out, HasSubstr("2 of 2 annotated frames"));

  ASSERT_EQ(RunCli("annotations export --sequence " + dir + " --format csv --bookmarked", &out), 0) << out;
  EXPECT_EQ(out, "frame,severity,bookmark,tags,note\n9,none,1,,\"glare, low sun\"\n");

  const std::string json = dir + "/export.json";
  ASSERT_EQ(RunCli("annotations export --sequence " + dir + " --format json --min-severity 2 --out " + json, &out), 0)
      << out;
  auto set = ReadAnnotationsFile(json);
  ASSERT_TRUE(set.ok()) << set.message();
  ASSERT_EQ(set->size(), 1u);
  EXPECT_EQ(set->Get(4).severity, 3);

  // A broken sidecar fails with its message and stays as it was.
  std::ofstream(dir + "/annotations.json") << "{\"version\": 1, \"frames\": [";
  EXPECT_EQ(RunCli("annotations list --sequence " + dir, &out), 1);
  EXPECT_THAT(out, HasSubstr("not valid JSON at byte"));
  EXPECT_NE(RunCli("annotations list", &out), 0);  // --sequence is required
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camloc::annotate
