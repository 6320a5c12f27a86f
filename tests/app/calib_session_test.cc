// The calibration debugger's state on the real KITTI object frame 000001: edits and their
// undo, blink, scores, overlay images, saving, and what happens with inputs that do not fit.
#include "app/calib_session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/io/calibration_io.h"
#include "core/io/image_io.h"
#include "tests/app/kitti_rig.h"
#include "tests/testing/testing.h"

namespace fs = std::filesystem;

namespace camloc::app {
namespace {

using ::testing::HasSubstr;
using calib::Axis;

CalibRigPaths Kitti1() { return KittiRig1(); }

const CalibRigData& KittiData() {
  static const CalibRigData d = [] {
    auto r = LoadCalibRig(Kitti1());
    if (!r.ok()) throw std::runtime_error(r.message());
    return *r;
  }();
  return d;
}

std::unique_ptr<CalibSession> OpenKitti() {
  auto s = std::make_unique<CalibSession>();
  const Status st = s->Open(KittiData());
  EXPECT_TRUE(st.ok()) << st.message();
  return s;
}

bool SamePose(const Pose& a, const Pose& b) { return a.Matrix() == b.Matrix(); }

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return m[0] + m[1] + m[2];
}

TEST(CalibSession, NudgeXThenUndoRestoresTheExactPose) {
  auto s = OpenKitti();
  const Pose original = s->original();
  EXPECT_FALSE(s->editor().CanUndo());
  s->Nudge(Axis::kX, 10);  // 10 fine steps of 1 cm
  EXPECT_NEAR(s->correction()[Axis::kX], 0.10, 1e-12);
  EXPECT_NEAR((s->edited().translation() - original.translation() - Eigen::Vector3d(0.1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_TRUE(s->edited().rotation().isApprox(original.rotation(), 1e-15));
  ASSERT_TRUE(s->Undo());
  EXPECT_TRUE(SamePose(s->edited(), original));
  EXPECT_FALSE(s->editor().modified());
  ASSERT_TRUE(s->Redo());
  EXPECT_NEAR(s->correction()[Axis::kX], 0.10, 1e-12);

  // Coarse steps are ten times larger; a slider drag is one undo step.
  s->SetCoarse(true);
  s->Nudge(Axis::kYaw, -2);
  EXPECT_NEAR(s->correction()[Axis::kYaw], -2.0, 1e-9);
  for (double v : {0.01, 0.02, 0.03}) s->SetAxis(Axis::kZ, v, /*merge=*/true);
  EXPECT_NEAR(s->correction()[Axis::kZ], 0.03, 1e-12);
  ASSERT_TRUE(s->Undo());
  EXPECT_NEAR(s->correction()[Axis::kZ], 0.0, 1e-12);
  EXPECT_NEAR(s->correction()[Axis::kYaw], -2.0, 1e-9);

  // Reset is undoable too.
  s->Reset();
  EXPECT_TRUE(SamePose(s->edited(), original));
  ASSERT_TRUE(s->Undo());
  EXPECT_NEAR(s->correction()[Axis::kYaw], -2.0, 1e-9);
}

TEST(CalibSession, BlinkShowsAndScoresTheOriginal) {
  auto s = OpenKitti();
  s->SetCoarse(true);
  s->Nudge(Axis::kPitch, 3);
  const cv::Mat edited = s->RenderOverlay();
  EXPECT_DOUBLE_EQ(s->ShownScores().nmi, s->Score(s->edited()).nmi);
  EXPECT_NE(s->ShownScores().nmi, s->original_scores().nmi);
  s->SetBlink(true);
  EXPECT_TRUE(s->blinking());
  EXPECT_TRUE(SamePose(s->shown(), s->original()));
  const cv::Mat blink = s->RenderOverlay();
  EXPECT_EQ(MeanAbsDiff(blink, s->RenderOverlay(s->original())), 0.0);
  EXPECT_GT(MeanAbsDiff(blink, edited), 1.0);
  EXPECT_DOUBLE_EQ(s->ShownScores().nmi, s->Score(s->original()).nmi);
  // Blinking is no edit: the edit is still there when it ends.
  EXPECT_FALSE(s->editor().CanRedo());
  s->SetBlink(false);
  EXPECT_NEAR(s->correction()[Axis::kPitch], 3.0, 1e-9);
  EXPECT_EQ(MeanAbsDiff(s->RenderOverlay(), edited), 0.0);
}

// On this frame the single-scan NMI is weak (roll +5 deg scores a hair above the given
// calibration); the edge score separates clearly. The combined score, which the readout and
// the sweeps default to, beats every 5-degree rotation, and NMI beats them on average.
TEST(CalibSession, KittiCalibrationScoresAboveFiveDegreesOff) {
  auto s = OpenKitti();
  const CalibScores at_given = s->original_scores();
  auto combined = [](const CalibScores& c) { return c.nmi - 1 + 0.1 * c.edge; };
  EXPECT_GT(at_given.nmi, 1.0);
  EXPECT_GT(at_given.pixels, 5000);
  EXPECT_GT(at_given.edge, 2.0);
  double nmi_sum = 0;
  int n = 0;
  for (Axis a : {Axis::kRoll, Axis::kPitch, Axis::kYaw})
    for (double deg : {-5.0, 5.0}) {
      calib::Correction c;
      c[a] = deg;
      const CalibScores off = s->Score(calib::ApplyCorrection(s->original(), c));
      EXPECT_GT(combined(at_given), combined(off)) << calib::ToString(a) << " " << deg;
      EXPECT_GT(at_given.edge, off.edge) << calib::ToString(a) << " " << deg;
      nmi_sum += off.nmi;
      ++n;
    }
  EXPECT_GT(at_given.nmi, nmi_sum / n);
}

TEST(CalibSession, ScoreHistoryFollowsTheEdits) {
  auto s = OpenKitti();
  ASSERT_EQ(s->score_history().size(), 1u);
  EXPECT_EQ(s->score_history().front().label, "open");
  EXPECT_DOUBLE_EQ(s->score_history().front().scores.nmi, s->original_scores().nmi);
  s->SetCoarse(true);
  s->Nudge(Axis::kYaw, 5);
  s->Undo();
  ASSERT_EQ(s->score_history().size(), 3u);
  EXPECT_THAT(s->score_history()[1].label, HasSubstr("yaw"));
  EXPECT_LT(s->score_history()[1].scores.nmi, s->score_history()[0].scores.nmi);
  EXPECT_EQ(s->score_history()[2].label, "undo");
  EXPECT_DOUBLE_EQ(s->score_history()[2].scores.nmi, s->score_history()[0].scores.nmi);
  EXPECT_EQ(s->score_history()[2].index, 2);
}

TEST(CalibSession, OverlayHasTheImageSizeAndFollowsTheOptions) {
  auto s = OpenKitti();
  const cv::Mat& img = s->data().image;
  const cv::Mat depth = s->RenderOverlay();
  EXPECT_EQ(depth.type(), CV_8UC3);
  EXPECT_EQ(depth.size(), img.size());
  EXPECT_GT(MeanAbsDiff(depth, img), 1.0);  // points were drawn
  const int64_t all = s->last_points_drawn();
  EXPECT_GT(all, 10000);

  s->overlay_options().color = PointColor::kIntensity;
  const cv::Mat intensity = s->RenderOverlay();
  EXPECT_EQ(intensity.size(), img.size());
  EXPECT_GT(MeanAbsDiff(intensity, depth), 1.0);

  s->overlay_options().color = PointColor::kDepth;
  s->overlay_options().occlusion_filter = true;
  s->RenderOverlay();
  EXPECT_LT(s->last_points_drawn(), all);
  EXPECT_GT(s->last_points_drawn(), all / 2);

  s->overlay_options().depth_scale = true;
  const cv::Mat with_bar = s->RenderOverlay();
  EXPECT_EQ(with_bar.rows, img.rows);
  EXPECT_GT(with_bar.cols, img.cols);
}

TEST(CalibSession, ImageOfAnotherSizeIsReportedNotAccepted) {
  CalibRigData d = KittiData();
  cv::resize(d.image, d.image, cv::Size(d.image.cols / 2, d.image.rows / 2));
  CalibSession s;
  const Status st = s.Open(d);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("000001.png"));
  EXPECT_FALSE(s.is_open());

  // A calibration with a known size names both sizes.
  const fs::path dir = testing::MakeTempDir("camloc-calib-size");
  io::Calibration c = KittiData().rig.calib;
  c.camera.width = 1242;
  c.camera.height = 375;
  c.size_known = true;
  c.format = "camloc-yaml";
  const std::string yaml = (dir / "calib.yaml").string();
  ASSERT_TRUE(io::WriteCalibrationYaml(yaml, c).ok());
  CalibRigPaths p = Kitti1();
  p.calib = yaml;
  auto loaded = LoadCalibRig(p);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  cv::resize(loaded->image, loaded->image, cv::Size(1224, 370));
  const Status st2 = s.Open(*loaded);
  ASSERT_FALSE(st2.ok());
  EXPECT_THAT(st2.message(), HasSubstr("1242x375"));
  EXPECT_THAT(st2.message(), HasSubstr("1224x370"));
  fs::remove_all(dir);
}

TEST(CalibSession, MissingOrBrokenFilesAreNamed) {
  CalibRigPaths p = Kitti1();
  p.scan = "/nonexistent/scan.bin";
  auto r = LoadCalibRig(p);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("/nonexistent/scan.bin"));

  const fs::path dir = testing::MakeTempDir("camloc-calib-bad");
  const std::string bad = (dir / "calib.txt").string();
  FILE* f = std::fopen(bad.c_str(), "w");
  std::fputs("P0: 1 2 3\n", f);
  std::fclose(f);
  p = Kitti1();
  p.calib = bad;
  r = LoadCalibRig(p);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("calib.txt"));
  fs::remove_all(dir);
}

TEST(CalibSession, SavesTheEditInEveryFormat) {
  auto s = OpenKitti();
  s->Nudge(Axis::kY, -3);
  s->SetCoarse(true);
  s->Nudge(Axis::kRoll, 1);
  const fs::path dir = testing::MakeTempDir("camloc-calib-save");
  struct Case {
    calib::CalibFormat format;
    std::string name;
  };
  for (const Case& c : {Case{calib::CalibFormat::kKitti, "calib.txt"}, Case{calib::CalibFormat::kCamlocYaml, "calib.yaml"},
                        Case{calib::CalibFormat::kOpenCalib, "center_camera-intrinsic.json"}}) {
    const std::string path = (dir / c.name).string();
    std::vector<std::string> written;
    const Status st = s->Save(path, c.format, &written);
    ASSERT_TRUE(st.ok()) << c.name << ": " << st.message();
    ASSERT_FALSE(written.empty());
    auto back = calib::ReadRigCalibration(path);
    ASSERT_TRUE(back.ok()) << back.message();
    const auto e = calib::CompareExtrinsics(back->camera_from_lidar(), s->edited());
    EXPECT_LT(e.trans_m, 1e-6) << c.name;
    EXPECT_LT(e.rot_deg, 1e-5) << c.name;
    EXPECT_GT(calib::CompareExtrinsics(back->camera_from_lidar(), s->original()).rot_deg, 0.9) << c.name;
  }
  EXPECT_EQ(s->input_format(), calib::CalibFormat::kKitti);
  fs::remove_all(dir);
}

TEST(CalibSession, SweepFindsTheOptimumNearTheCalibrationAndCancels) {
  auto s = OpenKitti();
  auto q = s->MakeSweepRequest(calib::ScoreMethod::kCombined);
  ASSERT_TRUE(q.ok()) << q.message();
  EXPECT_EQ(q->scorer, s->scorer());  // the live scorer is reused
  q->axis_a = Axis::kRoll;
  q->half_range_a = 6.0;
  q->steps = 25;
  auto r = CalibSession::RunSweep(*q, nullptr);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->sweep.scores.size(), 25u);
  const SweepVerdict v = ClassifySweep(r->sweep, ScoreBaseline(calib::ScoreMethod::kCombined));
  EXPECT_LE(std::abs(v.best_offset), 3.0) << v.text;
  EXPECT_EQ(v.shape, SweepShape::kSharp) << v.text;
  // Along z a few centimetres hardly change a scan this far away: flat.
  q->axis_a = Axis::kZ;
  q->half_range_a = 0.05;
  q->steps = 11;
  auto rz = CalibSession::RunSweep(*q, nullptr);
  ASSERT_TRUE(rz.ok()) << rz.message();
  EXPECT_EQ(ClassifySweep(rz->sweep, ScoreBaseline(calib::ScoreMethod::kCombined)).shape, SweepShape::kFlat)
      << ClassifySweep(rz->sweep, ScoreBaseline(calib::ScoreMethod::kCombined)).text;
  q->axis_a = Axis::kPitch;
  q->half_range_a = 6.0;
  q->steps = 25;

  // Two axes.
  q->two_axes = true;
  q->axis_b = Axis::kYaw;
  q->steps = 5;
  auto r2 = CalibSession::RunSweep(*q, nullptr);
  ASSERT_TRUE(r2.ok()) << r2.message();
  EXPECT_EQ(r2->sweep2d.scores.rows, 5);
  EXPECT_EQ(r2->sweep2d.scores.cols, 5);
  q->axis_b = q->axis_a;
  EXPECT_FALSE(CalibSession::RunSweep(*q, nullptr).ok());

  struct AlwaysCancelled : Progress {
    void Report(int64_t, int64_t, const std::string&) override {}
    bool Cancelled() const override { return true; }
  } cancelled;
  q->two_axes = false;
  auto c = CalibSession::RunSweep(*q, &cancelled);
  EXPECT_FALSE(c.ok());
}

TEST(CalibSession, RefinementIsOneUndoableEdit) {
  auto s = OpenKitti();
  s->SetCoarse(true);
  s->Nudge(Axis::kYaw, 2);
  const Pose start = s->edited();
  auto q = s->MakeRefineRequest(calib::ScoreMethod::kNmi);
  q.refine.max_evaluations = 80;
  q.refine.restarts = 0;
  q.refine.coarse_scale = 0;
  q.refine.refine_translation = false;
  q.score.image_scale = 0.5;
  auto r = CalibSession::RunRefine(q, nullptr);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_GE(r->score_after, r->score_before);
  EXPECT_TRUE(SamePose(r->initial, start));
  s->ApplyRefinement(*r);
  EXPECT_TRUE(SamePose(s->edited(), r->refined));
  EXPECT_EQ(s->score_history().back().label, "auto-refine");
  ASSERT_TRUE(s->Undo());
  EXPECT_TRUE(SamePose(s->edited(), start));
}

calib::Sweep1D Curve(const std::vector<double>& scores) {
  calib::Sweep1D s;
  s.axis = Axis::kYaw;
  for (size_t i = 0; i < scores.size(); ++i) s.offsets.push_back(-1.0 + 2.0 * i / (scores.size() - 1));
  s.scores = scores;
  return s;
}

TEST(ClassifySweep, SharpFlatAndAmbiguous) {
  EXPECT_EQ(ClassifySweep(Curve({1.0, 1.1, 1.2, 1.4, 1.2, 1.1, 1.0}), 1.0).shape, SweepShape::kSharp);
  const SweepVerdict flat = ClassifySweep(Curve({1.20, 1.201, 1.202, 1.203, 1.202, 1.201, 1.2}), 1.0);
  EXPECT_EQ(flat.shape, SweepShape::kFlat);
  EXPECT_THAT(flat.text, HasSubstr("flat"));
  const SweepVerdict two = ClassifySweep(Curve({1.0, 1.39, 1.1, 1.0, 1.1, 1.4, 1.0}), 1.0);
  EXPECT_EQ(two.shape, SweepShape::kAmbiguous);
  EXPECT_NEAR(two.best_offset, 2.0 / 3.0, 1e-9);
  EXPECT_GT(two.runner_up_ratio, 0.9);
  // A shoulder right next to the peak is not a second optimum.
  EXPECT_EQ(ClassifySweep(Curve({1.0, 1.1, 1.2, 1.39, 1.4, 1.2, 1.0}), 1.0).shape, SweepShape::kSharp);
}

// The figure in docs/readme/calibration-gui.md: one overlay update (projection, colouring
// and the score readout) at KITTI size. Printed, not asserted.
TEST(CalibSession, OverlayUpdateTimeAtKittiSize) {
  auto s = OpenKitti();
  auto time_ms = [&](auto&& fn) {
    std::vector<double> ms;
    for (int i = 0; i < 30; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      fn(i);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    return ms[ms.size() / 2];
  };
  const double overlay = time_ms([&](int i) {
    calib::Correction c;
    c[Axis::kYaw] = 0.1 * (i % 5);
    s->RenderOverlay(calib::ApplyCorrection(s->original(), c));
  });
  const double score = time_ms([&](int i) {
    calib::Correction c;
    c[Axis::kYaw] = 0.1 * (i % 5);
    s->Score(calib::ApplyCorrection(s->original(), c));
  });
  s->overlay_options().occlusion_filter = true;
  const double occl = time_ms([&](int) { s->RenderOverlay(); });
  std::printf("[figure] %dx%d image, %zu scan points: overlay %.1f ms (median of 30), with occlusion filter %.1f ms, "
              "scores (NMI + edge) %.1f ms\n",
              s->data().image.cols, s->data().image.rows, s->data().scan.size(), overlay, occl, score);
  SUCCEED();
}

}  // namespace
}  // namespace camloc::app
