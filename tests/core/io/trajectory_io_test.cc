#include "core/io/trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/core/io/io_test_util.h"
#include "tests/testing/testing.h"

namespace camloc::io {
namespace {

using camloc::testing::PoseNear;
using ::testing::HasSubstr;
using test::TempDir;
using test::WriteText;

Trajectory RandomTrajectory(int n, double t0, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> dt(0.01, 0.2);
  Trajectory traj;
  double t = t0;
  for (int i = 0; i < n; ++i) {
    traj.Add(t, camloc::testing::RandomPose(rng, 100.0));
    t += dt(rng);
  }
  return traj;
}

void ExpectSamePoses(const Trajectory& a, const Trajectory& b, double rot_deg, double trans_m) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_THAT(b.poses[i], PoseNear(a.poses[i], rot_deg, trans_m)) << "pose " << i;
}

TEST(TrajectoryIo, TumRoundTripIsExact) {
  TempDir dir;
  const Trajectory traj = RandomTrajectory(50, 1305031102.175304, 1);
  const std::string path = dir.File("traj.tum");
  ASSERT_TRUE(WriteTrajectory(path, traj, TrajectoryFormat::kTum).ok());
  auto fmt = DetectTrajectoryFormat(path);
  ASSERT_TRUE(fmt.ok()) << fmt.message();
  EXPECT_EQ(*fmt, TrajectoryFormat::kTum);
  auto back = ReadTrajectory(path);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_TRUE(back->has_stamps);
  ASSERT_EQ(back->size(), traj.size());
  for (size_t i = 0; i < traj.size(); ++i) {
    EXPECT_EQ(back->stamps[i], traj.stamps[i]);  // 17 significant digits: exact
    EXPECT_EQ(back->poses[i].translation(), traj.poses[i].translation());
  }
  ExpectSamePoses(traj, *back, 1e-9, 1e-12);
}

TEST(TrajectoryIo, KittiRoundTripWithAndWithoutTimes) {
  TempDir dir;
  const Trajectory traj = RandomTrajectory(30, 0.0, 2);
  const std::string path = dir.File("poses.kitti");
  // kAuto picks KITTI by the extension.
  ASSERT_TRUE(WriteTrajectory(path, traj, TrajectoryFormat::kAuto).ok());
  auto fmt = DetectTrajectoryFormat(path);
  ASSERT_TRUE(fmt.ok()) << fmt.message();
  EXPECT_EQ(*fmt, TrajectoryFormat::kKitti);

  auto no_times = ReadTrajectory(path);
  ASSERT_TRUE(no_times.ok()) << no_times.message();
  EXPECT_FALSE(no_times->has_stamps);
  ExpectSamePoses(traj, *no_times, 1e-7, 1e-9);

  std::string times;
  for (double t : traj.stamps) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g\n", t);
    times += buf;
  }
  const std::string times_path = WriteText(dir.File("times.txt"), times);
  auto with_times = ReadTrajectory(path, TrajectoryFormat::kKitti, times_path);
  ASSERT_TRUE(with_times.ok()) << with_times.message();
  EXPECT_TRUE(with_times->has_stamps);
  EXPECT_EQ(with_times->stamps, traj.stamps);
  ExpectSamePoses(traj, *with_times, 1e-7, 1e-9);
}

TEST(TrajectoryIo, EurocRoundTripKeepsNanoseconds) {
  TempDir dir;
  Trajectory traj = RandomTrajectory(20, 1403636579.0, 3);
  // Stamps on whole nanoseconds, as EuRoC stores them.
  for (auto& t : traj.stamps) t = std::floor(t) + std::round((t - std::floor(t)) * 1e9) * 1e-9;
  const std::string path = dir.File("data.csv");
  ASSERT_TRUE(WriteTrajectory(path, traj, TrajectoryFormat::kAuto).ok());
  EXPECT_THAT(test::ReadText(path), HasSubstr("#timestamp [ns]"));
  auto fmt = DetectTrajectoryFormat(path);
  ASSERT_TRUE(fmt.ok()) << fmt.message();
  EXPECT_EQ(*fmt, TrajectoryFormat::kEuroc);
  auto back = ReadTrajectory(path);
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_EQ(back->size(), traj.size());
  for (size_t i = 0; i < traj.size(); ++i) EXPECT_NEAR(back->stamps[i], traj.stamps[i], 1e-6);
  ExpectSamePoses(traj, *back, 1e-9, 1e-12);
}

TEST(TrajectoryIo, ReadsEurocGroundTruthWithExtraColumns) {
  TempDir dir;
  // The first rows of EuRoC MH_01 state_groundtruth_estimate0/data.csv (17 columns).
  const std::string path = WriteText(
      dir.File("data.csv"),
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
      "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
      "b_a_RS_S_z [m s^-2]\r\n"
      "1403636580838555648,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,"
      "-0.027876,0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\r\n"
      "1403636580843555328,4.688177,-1.786770,0.787350,0.534640,-0.152990,-0.826976,-0.082863,"
      "-0.029272,0.033992,0.804161,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\r\n");
  auto traj = ReadTrajectory(path);
  ASSERT_TRUE(traj.ok()) << traj.message();
  ASSERT_EQ(traj->size(), 2u);
  EXPECT_DOUBLE_EQ(traj->stamps[0], 1403636580.838555648);
  EXPECT_NEAR(traj->stamps[1] - traj->stamps[0], 0.004999680, 1e-6);
  EXPECT_DOUBLE_EQ(traj->poses[0].translation().x(), 4.688319);
  EXPECT_NEAR(traj->poses[0].rotation().w(), 0.534108, 1e-6);
  EXPECT_NEAR(traj->poses[0].rotation().z(), -0.082152, 1e-6);
}

TEST(TrajectoryIo, TumCommentsBlankLinesAndCrlf) {
  TempDir dir;
  const std::string path = WriteText(dir.File("t.txt"),
                                     "# ground truth\r\n\r\n"
                                     "1.0 1 2 3 0 0 0 1  # first\r\n"
                                     "   \r\n"
                                     "2.5 4 5 6 0 0 0.7071067811865476 0.7071067811865476\r\n");
  auto traj = ReadTrajectory(path);
  ASSERT_TRUE(traj.ok()) << traj.message();
  ASSERT_EQ(traj->size(), 2u);
  EXPECT_EQ(traj->stamps[1], 2.5);
  EXPECT_EQ(traj->poses[1].translation(), Eigen::Vector3d(4, 5, 6));
  EXPECT_NEAR(RadToDeg(RotationAngle(traj->poses[1].rotation())), 90.0, 1e-9);
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expected;  // part of the message after "<file>:"
};

class TrajectoryIoBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(TrajectoryIoBad, FailsWithFileLineAndExpectation) {
  const BadCase& c = GetParam();
  TempDir dir;
  const std::string path = WriteText(dir.File(std::string(c.name) + ".txt"), c.text);
  auto traj = ReadTrajectory(path);
  ASSERT_FALSE(traj.ok());
  EXPECT_THAT(traj.message(), HasSubstr(path));
  EXPECT_THAT(traj.message(), HasSubstr(c.expected));
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, TrajectoryIoBad,
    ::testing::Values(
        BadCase{"short_tum_line", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n",
                ":2: expected 8 values (t tx ty tz qx qy qz qw), found 7"},
        BadCase{"non_numeric", "1 0 0 0 0 0 0 1\n2 0 abc 0 0 0 0 1\n",
                ":2: field 3 (ty) is 'abc', expected a number"},
        BadCase{"nan_row", "1 0 0 0 0 0 0 1\n2 0 0 nan 0 0 0 1\n",
                ":2: field 4 (tz) is 'nan', expected a finite number"},
        BadCase{"inf_row", "1 0 0 0 0 0 0 1 0 0 1 inf\n", ":1: field 12 (value 12) is 'inf'"},
        BadCase{"empty", "", "empty file"},
        BadCase{"only_comments", "# nothing\n\n", "empty file"},
        BadCase{"stamps_back", "1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n",
                ":2: timestamp 1 is not after the previous one"},
        BadCase{"bad_quaternion", "1 0 0 0 0 0 0 2\n", ":1: quaternion has norm 2"},
        BadCase{"kitti_short", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n",
                ":2: expected 12 values"},
        BadCase{"kitti_not_rotation", "2 0 0 0 0 1 0 0 0 0 1 0\n", ":1: the left 3x3 block is not a rotation"},
        BadCase{"matrix4x4", "\n1 0 0 0.5\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
                ":2: not a trajectory: the first data line has 4 values"},
        BadCase{"words", "Car 0.00 0 1.85 387.63\n", ":1: not a trajectory: the first data line starts with 'Car'"},
        BadCase{"binary", "\x89PNG\r\n\x1a\n", "not a trajectory"},
        BadCase{"euroc_short", "#timestamp,x\n1,2,3,4\n", ":2: not a trajectory: 4 comma-separated values"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

TEST(TrajectoryIo, EurocBadTimestampNamesLineAndField) {
  TempDir dir;
  const std::string path =
      WriteText(dir.File("gt.csv"), "#timestamp,x,y,z,qw,qx,qy,qz\n12x,0,0,0,1,0,0,0\n");
  auto traj = ReadTrajectory(path, TrajectoryFormat::kEuroc);
  ASSERT_FALSE(traj.ok());
  EXPECT_THAT(traj.message(), HasSubstr(path + ":2: field 1 (timestamp) is '12x', expected nanoseconds"));
}

TEST(TrajectoryIo, KittiTimesFileMustMatch) {
  TempDir dir;
  const std::string poses =
      WriteText(dir.File("poses.txt"), "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n");
  const std::string times = WriteText(dir.File("times.txt"), "0.0\n0.1\n0.2\n");
  auto traj = ReadTrajectory(poses, TrajectoryFormat::kKitti, times);
  ASSERT_FALSE(traj.ok());
  EXPECT_THAT(traj.message(), HasSubstr("3 times, but " + poses + " has 2 poses"));
  const std::string bad_times = WriteText(dir.File("bad_times.txt"), "0.0\nzero\n");
  traj = ReadTrajectory(poses, TrajectoryFormat::kKitti, bad_times);
  ASSERT_FALSE(traj.ok());
  EXPECT_THAT(traj.message(), HasSubstr(bad_times + ":2: field 1 (time) is 'zero'"));
  // A times file for a TUM trajectory is a mistake, not silently ignored.
  const std::string tum = WriteText(dir.File("tum.txt"), "1 0 0 0 0 0 0 1\n");
  traj = ReadTrajectory(tum, TrajectoryFormat::kAuto, times);
  ASSERT_FALSE(traj.ok());
  EXPECT_THAT(traj.message(), HasSubstr("not KITTI"));
}

TEST(TrajectoryIo, MissingFileNamesIt) {
  auto traj = ReadTrajectory("/nonexistent/dir/traj.txt");
  ASSERT_FALSE(traj.ok());
  EXPECT_THAT(traj.message(), HasSubstr("/nonexistent/dir/traj.txt: cannot open"));
}

TEST(TrajectoryIo, WriterIsAtomicAndRefusesWhatItCannotWrite) {
  TempDir dir;
  const std::string path = dir.File("traj.txt");
  const Trajectory traj = RandomTrajectory(5, 10.0, 4);
  ASSERT_TRUE(WriteTrajectory(path, traj).ok());
  const std::string before = test::ReadText(path);

  Trajectory no_stamps = traj;
  no_stamps.has_stamps = false;
  no_stamps.stamps.clear();
  const Status st = WriteTrajectory(path, no_stamps, TrajectoryFormat::kTum);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("no timestamps"));
  EXPECT_EQ(test::ReadText(path), before);  // untouched
  EXPECT_THAT(dir.Files(), ::testing::ElementsAre("traj.txt"));  // no temporary left

  const Status no_dir = WriteTrajectory(dir.File("missing/traj.txt"), traj);
  ASSERT_FALSE(no_dir.ok());
  EXPECT_THAT(no_dir.message(), HasSubstr("does not exist"));

  // Overwriting replaces the content in one step.
  const Trajectory other = RandomTrajectory(7, 20.0, 5);
  ASSERT_TRUE(WriteTrajectory(path, other).ok());
  auto back = ReadTrajectory(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->size(), 7u);
  EXPECT_THAT(dir.Files(), ::testing::ElementsAre("traj.txt"));
}

TEST(TrajectoryIo, FormatNames) {
  for (auto f : {TrajectoryFormat::kAuto, TrajectoryFormat::kTum, TrajectoryFormat::kKitti,
                 TrajectoryFormat::kEuroc}) {
    auto parsed = ParseTrajectoryFormat(ToString(f));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, f);
  }
  EXPECT_FALSE(ParseTrajectoryFormat("kitty").ok());
}

}  // namespace
}  // namespace camloc::io
