#include "core/calib/refine.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>

#include "core/calib/calib_formats.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "tests/testing/testing.h"

namespace camloc::calib {
namespace {

using ::testing::HasSubstr;
using testing::RealDataPath;

struct Frame {
  cv::Mat image;
  PointCloud scan;
  RigCalibration rig;
};

// KITTI object frame 000002 (1242x375) with its calibration, which serves as ground truth.
// (On frame 000001 the single-scan scores peak about 1-3 degrees away from the given
// calibration; see the README, "Calibration debugging".)
const Frame& Kitti() {
  static const Frame f = [] {
    Frame fr;
    auto img = io::ReadColorImage(RealDataPath("kitti_object/image_2/000002.png"));
    auto scan = io::ReadPointCloud(RealDataPath("kitti_object/velodyne/000002.bin"));
    auto rig = ReadRigCalibration(RealDataPath("kitti_object/calib/000002.txt"));
    if (!img.ok() || !scan.ok() || !rig.ok()) throw std::runtime_error("cannot read KITTI frame 000002");
    fr.image = *img;
    fr.scan = std::move(*scan);
    fr.rig = *rig;
    if (!ApplyImageSize(&fr.rig, fr.image.cols, fr.image.rows).ok()) throw std::runtime_error("size");
    return fr;
  }();
  return f;
}

std::shared_ptr<const AlignmentScorer> Scorer(ScoreMethod method, double scale = 0.5) {
  ScoreOptions o;
  o.method = method;
  o.image_scale = scale;
  o.max_points = 40000;
  const Pose gt = Kitti().rig.camera_from_lidar();
  auto s = AlignmentScorer::Create(Kitti().image, Kitti().scan, Kitti().rig.camera(), o, &gt);
  EXPECT_TRUE(s.ok()) << s.message();
  return *s;
}

TEST(AlignmentScore, TrueExtrinsicScoresAboveWrongOnes) {
  const Pose gt = Kitti().rig.camera_from_lidar();
  for (ScoreMethod m : {ScoreMethod::kNmi, ScoreMethod::kEdge, ScoreMethod::kCombined}) {
    auto scorer = Scorer(m, 1.0);
    ScoreDetails d;
    const double at_gt = scorer->Score(gt, &d);
    EXPECT_GT(d.pixels, 5000) << ToString(m);
    double sum = 0;
    int n = 0;
    for (Axis a : {Axis::kPitch, Axis::kRoll, Axis::kYaw}) {
      for (double deg : {-2.0, 2.0}) {
        Correction c;
        c[a] = deg;
        const double s = scorer->Score(ApplyCorrection(gt, c));
        // NMI is the smoothest: above every 2-degree rotation; the edge scores on average.
        if (m == ScoreMethod::kNmi) EXPECT_GT(at_gt, s) << ToString(a) << " " << deg;
        sum += s;
        ++n;
      }
    }
    EXPECT_GT(at_gt, sum / n) << ToString(m);
  }
}

TEST(AlignmentScore, NmiNeedsIntensityAndBadOptionsAreErrors) {
  PointCloud no_intensity;
  no_intensity.xyz = Kitti().scan.xyz;
  ScoreOptions o;
  auto s = AlignmentScorer::Create(Kitti().image, no_intensity, Kitti().rig.camera(), o);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("no intensity"));
  o.method = ScoreMethod::kEdge;
  EXPECT_TRUE(AlignmentScorer::Create(Kitti().image, no_intensity, Kitti().rig.camera(), o).ok());
  o.image_scale = 0;
  EXPECT_FALSE(AlignmentScorer::Create(Kitti().image, no_intensity, Kitti().rig.camera(), o).ok());
  EXPECT_FALSE(ParseScoreMethod("mi").ok());
}

TEST(CostLandscape, SweepsPeakNearTheTrueExtrinsic) {
  auto scorer = Scorer(ScoreMethod::kNmi, 1.0);
  const Pose gt = Kitti().rig.camera_from_lidar();
  for (Axis a : {Axis::kPitch, Axis::kRoll}) {
    auto s = SweepAxis(*scorer, gt, a, 3.0, 13);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_EQ(s->scores.size(), 13u);
    EXPECT_DOUBLE_EQ(s->offsets.front(), -3.0);
    EXPECT_DOUBLE_EQ(s->offsets[6], 0.0);
    EXPECT_LE(std::abs(s->offsets[s->best]), 1.0) << ToString(a);
  }
  auto grid = SweepAxes(*scorer, gt, Axis::kPitch, 2.0, Axis::kYaw, 2.0, 5);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->scores.rows, 5);
  cv::Point best;
  cv::minMaxLoc(grid->scores, nullptr, nullptr, nullptr, &best);
  EXPECT_LE(std::abs(grid->offsets_a[best.x]), 1.0);
  EXPECT_FALSE(SweepAxis(*scorer, gt, Axis::kX, 0.1, 1).ok());
}

struct CancelAfter : Progress {
  explicit CancelAfter(int n) : left(n) {}
  void Report(int64_t, int64_t, const std::string&) override { --left; }
  bool Cancelled() const override { return left <= 0; }
  std::atomic<int> left;
};

TEST(CostLandscape, SweepCanBeCancelled) {
  auto scorer = Scorer(ScoreMethod::kNmi, 0.25);
  CancelAfter cancel(3);
  auto s = SweepAxis(*scorer, Kitti().rig.camera_from_lidar(), Axis::kYaw, 2.0, 40, &cancel, 1);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("cancelled"));
}

TEST(Refine, RotationPerturbationGetsSmaller) {
  const Pose gt = Kitti().rig.camera_from_lidar();
  Correction p;
  p.values << 0, 0, 0, 0.8, -1.2, 0.6;  // 1.56 deg
  const Pose start = ApplyCorrection(gt, p);
  ScoreOptions so;
  so.method = ScoreMethod::kCombined;
  so.max_points = 30000;
  so.image_scale = 0.5;
  RefineOptions ro;
  ro.max_evaluations = 100;
  ro.refine_translation = false;
  auto r = RefineExtrinsic(Kitti().image, Kitti().scan, Kitti().rig.camera(), so, start, ro);
  ASSERT_TRUE(r.ok()) << r.message();
  const ExtrinsicError before = CompareExtrinsics(start, gt), after = CompareExtrinsics(r->refined, gt);
  EXPECT_LT(after.rot_deg, 0.6 * before.rot_deg) << before.rot_deg << " -> " << after.rot_deg;
  EXPECT_GE(r->score_after, r->score_before);
  EXPECT_GT(r->evaluations, 10);
  // The reported change is what was applied.
  EXPECT_THAT(ApplyCorrection(start, r->change), testing::PoseNear(r->refined, 1e-9, 1e-9));
}

TEST(Refine, CancelKeepsTheBestSoFar) {
  auto scorer = Scorer(ScoreMethod::kNmi, 0.25);
  const Pose gt = Kitti().rig.camera_from_lidar();
  Correction p;
  p[Axis::kYaw] = 1.0;
  CancelAfter cancel(5);
  RefineOptions ro;
  const RefineResult r = RefineExtrinsic(*scorer, ApplyCorrection(gt, p), ro, &cancel);
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(r.evaluations, 20);
  EXPECT_GE(r.score_after, r.score_before);
}

TEST(RandomCorrection, KeepsSizes) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20; ++i) {
    const Correction c = RandomCorrection(0.1, 2.0, rng);
    const ExtrinsicError e = CompareExtrinsics(ApplyCorrection(Pose(), c), Pose());
    EXPECT_NEAR(e.trans_m, 0.1, 1e-12);
    EXPECT_NEAR(e.rot_deg, 2.0, 1e-9);
  }
}

}  // namespace
}  // namespace camloc::calib
