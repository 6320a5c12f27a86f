#include "core/base/resources.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "tests/testing/testing.h"

namespace camloc {
namespace {

namespace fs = std::filesystem;

class ResourceDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::MakeTempDir("camloc-resources");
    fs::create_directories(fs::path(root_) / "usr/bin");
    fs::create_directories(fs::path(root_) / "usr/share/camloc");
    fs::create_directories(fs::path(root_) / "env");
    fs::create_directories(fs::path(root_) / "src/resources");
    exe_ = root_ + "/usr/bin/camloc-cli";
    installed_ = root_ + "/usr/share/camloc";
    env_ = root_ + "/env";
    source_ = root_ + "/src/resources";
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string root_, exe_, installed_, env_, source_;
};

TEST_F(ResourceDirTest, EnvironmentComesFirst) {
  EXPECT_EQ(internal::ResolveResourceDir(env_.c_str(), exe_, source_), env_);
}

TEST_F(ResourceDirTest, InstalledLayoutBeatsSourceTree) {
  EXPECT_EQ(internal::ResolveResourceDir(nullptr, exe_, source_), installed_);
  EXPECT_EQ(internal::ResolveResourceDir("", exe_, source_), installed_);
}

TEST_F(ResourceDirTest, MissingFoldersAreSkipped) {
  const std::string missing = root_ + "/nope";
  EXPECT_EQ(internal::ResolveResourceDir(missing.c_str(), exe_, source_), installed_);
  fs::remove_all(installed_);
  EXPECT_EQ(internal::ResolveResourceDir(missing.c_str(), exe_, source_), source_);
  EXPECT_EQ(internal::ResolveResourceDir(nullptr, "", source_), source_);
  fs::remove_all(source_);
  EXPECT_EQ(internal::ResolveResourceDir(missing.c_str(), exe_, source_), "");
}

TEST(ResourceDir, BuildTreeFindsTheSourceResources) {
  // Run from the build tree (no ../share/camloc beside tests/), without the variable.
  const char* saved = std::getenv("CAMLOC_RESOURCE_DIR");
  const std::string keep = saved ? saved : "";
  ::unsetenv("CAMLOC_RESOURCE_DIR");
  const fs::path expected = fs::path(CAMLOC_SOURCE_DIR) / "resources";
  if (fs::is_directory(expected)) {
    EXPECT_EQ(fs::weakly_canonical(ResourceDir()), fs::weakly_canonical(expected));
    EXPECT_EQ(fs::path(ResourcePath("models")), fs::path(ResourceDir()) / "models");
  } else {
    EXPECT_EQ(ResourceDir(), "");
    EXPECT_EQ(ResourcePath("models"), "");
  }
  const std::string exe = internal::ExecutablePath();
  EXPECT_EQ(fs::path(exe).filename(), "packaging_resources_test");
  if (saved) ::setenv("CAMLOC_RESOURCE_DIR", keep.c_str(), 1);
}

}  // namespace
}  // namespace camloc
