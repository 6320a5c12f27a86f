#include "core/base/openmp_wait.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace camloc {
namespace {

using ::testing::HasSubstr;

// Runs `camloc-cli version` under `env ARGS` and returns what it printed.
std::string VersionUnder(const std::string& env_args) {
  const std::string cmd = "env " + env_args + " '" CAMLOC_CLI_PATH "' version 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return "popen failed";
  std::string out;
  char buf[256];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int rc = pclose(p);
  if (rc != 0) out += "\n(exit status " + std::to_string(rc) + ")";
  return out;
}

TEST(OpenMpWaitTest, ProgramsRestartWithAShortSpinUnlessTheEnvironmentChose) {
#if defined(__linux__)
  // Neither set: camloc-cli restarts itself with the short spin and runs the command once.
  const std::string unset = VersionUnder("-u OMP_WAIT_POLICY -u GOMP_SPINCOUNT");
  EXPECT_THAT(unset, HasSubstr(std::string("OMP_WAIT_POLICY=unset GOMP_SPINCOUNT=") + kOpenMpSpinCount + "\n"));
  EXPECT_EQ(unset.find("camloc "), unset.rfind("camloc ")) << "printed twice:\n" << unset;
  // Either set by the user: kept as it is, the other left unset.
  EXPECT_THAT(VersionUnder("-u GOMP_SPINCOUNT OMP_WAIT_POLICY=PASSIVE"),
              HasSubstr("OMP_WAIT_POLICY=PASSIVE GOMP_SPINCOUNT=unset\n"));
  EXPECT_THAT(VersionUnder("-u OMP_WAIT_POLICY GOMP_SPINCOUNT=300000"),
              HasSubstr("OMP_WAIT_POLICY=unset GOMP_SPINCOUNT=300000\n"));
#else
  GTEST_SKIP() << "the restart is Linux only";
#endif
}

TEST(OpenMpWaitTest, KeepsWhatTheEnvironmentSets) {
  char arg0[] = "/nonexistent/should-not-run";
  char* argv[] = {arg0, nullptr};
  for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"}) {
    unsetenv("OMP_WAIT_POLICY");
    unsetenv("GOMP_SPINCOUNT");
    ASSERT_EQ(setenv(name, "7", 1), 0);
    std::string why;
    EXPECT_FALSE(RestartWithShortOpenMpSpin(argv, &why));  // returned: nothing was executed
    EXPECT_EQ(why, std::string(name) + " is set (7)");
    EXPECT_THAT(OpenMpWaitSettings(), HasSubstr(std::string(name) + "=7"));
  }
  unsetenv("OMP_WAIT_POLICY");
  unsetenv("GOMP_SPINCOUNT");
  EXPECT_EQ(OpenMpWaitSettings(), "OMP_WAIT_POLICY=unset GOMP_SPINCOUNT=unset");
}

}  // namespace
}  // namespace camloc
