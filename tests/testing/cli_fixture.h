// A GoogleTest fixture for end-to-end tests of camloc-cli: one `camloc-cli generate --preset
// tiny` data set per test suite, in <root_>/data of a temporary folder removed afterwards,
// and Run() for a command line. A test target that includes it defines CAMLOC_CLI_PATH
// (the camloc-cli binary) and links camloc::testing.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/testing/testing.h"

namespace camloc::testing {

// Suite: the fixture class itself (each suite gets its own folder); prefix names the folder.
template <typename Suite>
class CliFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(MakeTempDir(Suite::kTempPrefix));
    const std::string cmd = std::string(CAMLOC_CLI_PATH) + " generate --preset tiny --quiet --out " + *root_ +
                            "/data >/dev/null 2>&1";
    ASSERT_EQ(RunCommand(cmd), 0) << cmd;
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*root_);
    delete root_;
    root_ = nullptr;
  }
  // Runs camloc-cli with `args`; returns the exit code, stderr in err_.
  int Run(const std::string& args) {
    const std::string cmd = std::string(CAMLOC_CLI_PATH) + " " + args + " >" + *root_ + "/out.txt 2>" + *root_ +
                            "/err.txt";
    const int rc = RunCommand(cmd);
    err_ = ReadTextFile(*root_ + "/err.txt");
    return rc;
  }

  static std::string* root_;
  std::string err_;
};
template <typename Suite>
std::string* CliFixture<Suite>::root_ = nullptr;

}  // namespace camloc::testing
