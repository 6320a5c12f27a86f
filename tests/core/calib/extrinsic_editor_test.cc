#include "core/calib/extrinsic_editor.h"

#include <gtest/gtest.h>

#include "tests/testing/testing.h"

namespace camloc::calib {
namespace {

using testing::PoseNear;

// A KITTI-like camera_from_lidar: LiDAR x forward -> camera z, LiDAR y left -> camera -x.
Pose KittiLike() {
  Eigen::Matrix3d R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return Pose(R, Eigen::Vector3d(0.06, -0.08, -0.27));
}

TEST(Correction, AxesAreTheCameraAxes) {
  const Pose base = KittiLike();
  const Eigen::Vector3d p_lidar(20, 1, 0.5);
  const Eigen::Vector3d p0 = base * p_lidar;
  Correction c;
  c[Axis::kX] = 0.1;
  EXPECT_NEAR((ApplyCorrection(base, c) * p_lidar - p0).x(), 0.1, 1e-12);
  c = {};
  c[Axis::kPitch] = 1.0;  // about camera y: a point ahead swings towards +x (right)
  EXPECT_GT((ApplyCorrection(base, c) * p_lidar - p0).x(), 0.3);
  c = {};
  c[Axis::kRoll] = 1.0;  // about camera x: a point ahead moves up (-y)
  EXPECT_LT((ApplyCorrection(base, c) * p_lidar - p0).y(), -0.3);
  // CorrectionBetween inverts ApplyCorrection.
  c.values << 0.02, -0.05, 0.1, 1.5, -2.0, 0.7;
  const Correction back = CorrectionBetween(base, ApplyCorrection(base, c));
  EXPECT_LT((back.values - c.values).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Correction, ErrorIsLidarOriginDistanceAndAngle) {
  const Pose base = KittiLike();
  Correction c;
  c.values << 0.06, 0.0, 0.08, 0, 0, 0;
  ExtrinsicError e = CompareExtrinsics(ApplyCorrection(base, c), base);
  EXPECT_NEAR(e.trans_m, 0.1, 1e-12);
  EXPECT_NEAR(e.rot_deg, 0.0, 1e-9);
  c.values << 0, 0, 0, 0, 2.0, 0;
  e = CompareExtrinsics(ApplyCorrection(base, c), base);
  EXPECT_NEAR(e.rot_deg, 2.0, 1e-9);
  EXPECT_NEAR(e.trans_m, 0.0, 1e-12);
  // Rotation and translation are independent: the LiDAR origin moves by t only.
  c.values << 0.03, -0.04, 0.0, 1.0, 0.5, -0.3;
  const Pose est = ApplyCorrection(base, c);
  e = CompareExtrinsics(est, base);
  EXPECT_NEAR(e.trans_m, 0.05, 1e-12);
  EXPECT_NEAR((est * Eigen::Vector3d::Zero() - base * Eigen::Vector3d::Zero()).norm(), 0.05, 1e-12);
}

TEST(ExtrinsicEditor, NudgeUndoRedoResetBlink) {
  const Pose orig = KittiLike();
  ExtrinsicEditor ed(orig);
  EXPECT_FALSE(ed.modified());
  EXPECT_FALSE(ed.CanUndo());
  ed.Nudge(Axis::kX, 2);                  // 2 fine steps: +1 cm
  ed.Nudge(Axis::kYaw, -1, /*coarse=*/true);  // -1 deg
  EXPECT_TRUE(ed.modified());
  const Correction c = ed.correction();
  EXPECT_NEAR(c[Axis::kX], 0.01, 1e-12);
  EXPECT_NEAR(c[Axis::kYaw], -1.0, 1e-9);
  EXPECT_EQ(ed.UndoLabel(), "nudge yaw -1 deg");
  const Pose after_two = ed.edited();

  // Blink shows the original without touching the edit or the history.
  ed.ToggleBlink();
  EXPECT_THAT(ed.shown(), PoseNear(orig, 1e-12, 1e-12));
  ed.ToggleBlink();
  EXPECT_THAT(ed.shown(), PoseNear(after_two, 1e-12, 1e-12));

  ASSERT_TRUE(ed.Undo());
  EXPECT_NEAR(ed.correction()[Axis::kYaw], 0.0, 1e-9);
  EXPECT_NEAR(ed.correction()[Axis::kX], 0.01, 1e-12);
  ASSERT_TRUE(ed.Redo());
  EXPECT_THAT(ed.edited(), PoseNear(after_two, 1e-12, 1e-12));
  EXPECT_FALSE(ed.Redo());

  ed.Reset();
  EXPECT_FALSE(ed.modified());
  ASSERT_TRUE(ed.Undo());  // reset is undoable
  EXPECT_THAT(ed.edited(), PoseNear(after_two, 1e-12, 1e-12));
  ASSERT_TRUE(ed.Undo());
  ASSERT_TRUE(ed.Undo());
  EXPECT_FALSE(ed.Undo());
  EXPECT_THAT(ed.edited(), PoseNear(orig, 1e-12, 1e-12));
}

TEST(ExtrinsicEditor, SliderDragIsOneStepAndKeepsOtherAxes) {
  ExtrinsicEditor ed(KittiLike());
  ed.SetAxis(Axis::kZ, 0.2);
  for (double v = 0.1; v <= 1.0; v += 0.1) ed.SetAxis(Axis::kRoll, v, /*merge=*/true);
  EXPECT_NEAR(ed.correction()[Axis::kZ], 0.2, 1e-12);
  EXPECT_NEAR(ed.correction()[Axis::kRoll], 1.0, 1e-9);
  ASSERT_TRUE(ed.Undo());  // the whole drag
  EXPECT_NEAR(ed.correction()[Axis::kRoll], 0.0, 1e-9);
  EXPECT_NEAR(ed.correction()[Axis::kZ], 0.2, 1e-12);
  ASSERT_TRUE(ed.Undo());
  EXPECT_FALSE(ed.modified());
}

TEST(ExtrinsicEditor, CommitAsOriginal) {
  ExtrinsicEditor ed(KittiLike());
  ed.Nudge(Axis::kY, 3, true);
  const Pose p = ed.edited();
  ed.CommitAsOriginal();
  EXPECT_FALSE(ed.modified());
  EXPECT_FALSE(ed.CanUndo());
  EXPECT_THAT(ed.original(), PoseNear(p, 1e-12, 1e-12));
}

TEST(Axis, Names) {
  for (int i = 0; i < 6; ++i) {
    Axis a;
    ASSERT_TRUE(ParseAxis(ToString(static_cast<Axis>(i)), &a));
    EXPECT_EQ(static_cast<int>(a), i);
  }
  Axis a;
  EXPECT_FALSE(ParseAxis("w", &a));
}

}  // namespace
}  // namespace camloc::calib
