#include "core/eval/frame_errors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/status.h"
#include <random>

#include "tests/testing/testing.h"

namespace camloc::eval {
namespace {

TEST(FrameErrorsTest, ErrorsAreInTheGroundTruthCameraFrame) {
  std::mt19937_64 rng(7);
  const Pose d1(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1, -0.2, 0.3));
  const Pose d2 = Pose::FromRollPitchYaw(0, 0, DegToRad(3.0), Eigen::Vector3d::Zero());
  const Pose d3 = Pose::FromRollPitchYaw(DegToRad(-1.0), 0, 0, Eigen::Vector3d(0, 0, -0.4));
  std::vector<Pose> gt, est;
  for (const Pose& d : {d1, d2, d3}) {
    gt.push_back(testing::RandomPose(rng, 50.0));  // world_from_camera
    est.push_back(gt.back() * d);                 // the delta lives in the camera frame
  }
  const auto errors = ComputeFrameErrors(est, gt);
  ASSERT_EQ(errors.size(), 3u);
  const FrameErrorSummary s = SummarizeFrameErrors(errors);
  EXPECT_EQ(s.num_frames, 3u);
  const double t1 = std::sqrt(0.14);
  EXPECT_NEAR(s.trans_m.mean, (t1 + 0.4) / 3, 1e-9);
  EXPECT_NEAR(s.trans_m.median, t1, 1e-9);
  EXPECT_NEAR(s.trans_m.max, 0.4, 1e-9);
  EXPECT_NEAR(s.trans_m.rmse, std::sqrt((0.14 + 0.16) / 3), 1e-9);
  EXPECT_NEAR(s.abs_x_m.mean, 0.1 / 3, 1e-9);
  EXPECT_NEAR(s.abs_y_m.max, 0.2, 1e-9);
  EXPECT_NEAR(s.abs_z_m.mean, 0.7 / 3, 1e-9);
  EXPECT_NEAR(s.rot_deg.mean, 4.0 / 3, 1e-7);
  EXPECT_NEAR(s.rot_deg.median, 1.0, 1e-7);
  EXPECT_NEAR(s.rot_rad.max, DegToRad(3.0), 1e-9);
  EXPECT_NEAR(s.abs_roll_deg.max, 1.0, 1e-7);   // signed -1 deg, summarised as |.|
  EXPECT_NEAR(s.abs_pitch_deg.max, 0.0, 1e-7);
  EXPECT_NEAR(s.abs_yaw_deg.mean, 1.0, 1e-7);
  // p95 of {0, 1, 3} deg: rank 1.9 -> 1 + 0.9 * 2.
  EXPECT_NEAR(s.rot_deg.p95, 2.8, 1e-7);
  EXPECT_THROW(ComputeFrameErrors(est, {gt[0]}), CheckError);
}

TEST(FrameErrorsTest, ValueHeadHandComputed) {
  const std::vector<double> errors{0.05, 0.30, 0.10, 0.50, 0.25};
  const std::vector<double> values{0.10, 0.90, 0.60, 0.80, 0.30};
  ValueHeadOptions o;
  o.failure_trans_m = 0.2;
  o.value_threshold = 0.5;
  o.higher_value_means_worse = true;  // a predicted error
  const ValueHeadReport r = AnalyzeValueHead(values, errors, o);
  EXPECT_EQ(r.num_frames, 5u);
  EXPECT_EQ(r.num_failures, 3u);   // 0.30, 0.50, 0.25
  EXPECT_EQ(r.num_flagged, 3u);    // 0.9, 0.6, 0.8
  EXPECT_EQ(r.num_detected, 2u);   // frames 1 and 3
  EXPECT_EQ(r.num_false_alarms, 1u);  // frame 2
  EXPECT_DOUBLE_EQ(r.detection_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.false_alarm_rate, 0.5);
  EXPECT_DOUBLE_EQ(r.precision, 2.0 / 3.0);
  // Rank differences 0 1 1 -1 -1: 1 - 6 * 4 / (5 * 24).
  EXPECT_NEAR(r.spearman, 0.8, 1e-12);
  // Failure values {0.9, 0.8, 0.3} vs good {0.1, 0.6}: 5 of 6 pairs ordered right.
  EXPECT_NEAR(r.auc, 5.0 / 6.0, 1e-12);

  // The same head reporting a confidence (1 - value) gives the same detection.
  std::vector<double> confidence;
  for (double v : values) confidence.push_back(1.0 - v);
  o.higher_value_means_worse = false;
  const ValueHeadReport c = AnalyzeValueHead(confidence, errors, o);
  EXPECT_EQ(c.num_detected, 2u);
  EXPECT_EQ(c.num_false_alarms, 1u);
  EXPECT_NEAR(c.auc, 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(c.spearman, -0.8, 1e-12);
}

TEST(FrameErrorsTest, ValueHeadWithoutFailures) {
  ValueHeadOptions o;
  o.value_threshold = 0.5;
  const ValueHeadReport r = AnalyzeValueHead({0.1, 0.7}, {0.01, 0.02}, o);
  EXPECT_EQ(r.num_failures, 0u);
  EXPECT_TRUE(std::isnan(r.detection_rate));
  EXPECT_TRUE(std::isnan(r.auc));
  EXPECT_DOUBLE_EQ(r.false_alarm_rate, 0.5);  // a confidence of 0.1 < 0.5 flags a good frame
  EXPECT_THROW(AnalyzeValueHead({0.1}, {}), CheckError);
}

// The defaults fit what camloc's localizers write: a score where higher is better
// (EnforceNet's V, about -L_pose), and no threshold unless one is chosen.
TEST(FrameErrorsTest, ValueHeadDefaultsReadAConfidenceWithoutThreshold) {
  const std::vector<double> errors{0.05, 0.30, 0.10, 0.50, 0.25};
  const std::vector<double> v{-0.4, -2.5, -0.9, -3.0, -1.1};  // about -L_pose: lower for the failures
  const ValueHeadReport r = AnalyzeValueHead(v, errors);
  EXPECT_EQ(r.num_failures, 3u);
  EXPECT_EQ(r.num_flagged, 0u);
  EXPECT_TRUE(std::isnan(r.detection_rate));
  EXPECT_TRUE(std::isnan(r.false_alarm_rate));
  EXPECT_TRUE(std::isnan(r.precision));
  EXPECT_NEAR(r.auc, 1.0, 1e-12);  // every failure has a lower V than every good frame
  EXPECT_LT(r.spearman, -0.8);     // V falls as the error grows
  ValueHeadOptions o;
  o.value_threshold = -1.0;  // flag V < -1
  const ValueHeadReport t = AnalyzeValueHead(v, errors, o);
  EXPECT_EQ(t.num_flagged, 3u);
  EXPECT_EQ(t.num_detected, 3u);
  EXPECT_DOUBLE_EQ(t.detection_rate, 1.0);
  EXPECT_DOUBLE_EQ(t.false_alarm_rate, 0.0);
}

}  // namespace
}  // namespace camloc::eval
