#pragma once

#include <gmock/gmock.h>

#include <random>
#include <string>

#include "core/geometry/pose.h"

namespace camloc::testing {

// Paths of the real sensor data (../shared/data/real) and of tests/data.
std::string RealDataPath(const std::string& relative);
std::string TestDataPath(const std::string& relative);
// A fresh empty directory under the system temp dir, removed by the caller if wished.
std::string MakeTempDir(const std::string& prefix);

// Runs `command` through the shell and returns its exit code (-1 when it did not exit
// normally); `output` (optional) gets what it printed on stdout, which includes stderr when
// the command redirects it ("2>&1"). For the tests that run camloc's binaries.
int RunCommand(const std::string& command, std::string* output = nullptr);
// The whole file as text; "" when it cannot be read.
std::string ReadTextFile(const std::string& path);

// A random pose: rotation uniform on SO(3), translation uniform in [-t_range, t_range]^3.
Pose RandomPose(std::mt19937_64& rng, double t_range = 10.0);

// EXPECT_THAT(est, PoseNear(gt, /*rot_deg=*/0.1, /*trans_m=*/0.01))
MATCHER_P3(PoseNear, expected, rot_tol_deg, trans_tol_m,
           "is within " + ::testing::PrintToString(rot_tol_deg) + " deg and " +
               ::testing::PrintToString(trans_tol_m) + " m of the expected pose") {
  const PoseError e = ComputePoseError(arg, expected);
  *result_listener << "error " << e.rot_deg() << " deg, " << e.trans_m << " m";
  return e.rot_deg() <= rot_tol_deg && e.trans_m <= trans_tol_m;
}

}  // namespace camloc::testing
