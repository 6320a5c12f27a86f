// The Manhattan rotation stage: line segments of a drawn scene of axis-aligned lines, its
// score, the stage from rotated guesses (it turns them back and leaves the camera centre
// alone), its guards (few segments, too large a correction), the turned-axes option, its
// place in a chain (no value of its own), the segments' end points (LSD's shift at its scales,
// the sub-pixel refit), and on a generated garage's camera images.
#include "core/localize/manhattan.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "core/dataset/dataset.h"
#include "core/eval/statistics.h"
#include "core/geometry/perturb.h"
#include "core/localize/chained_localizer.h"
#include "tests/core/localize/demo_garage.h"
#include "tests/testing/testing.h"

namespace camloc::localize {
namespace {

PinholeCamera TestCamera() { return PinholeCamera(300, 300, 319.5, 239.5, 640, 480); }

// A camera at (0, 0, 1.5) looking along world +y (turned by `yaw` about z), level.
Pose LevelCamera(double yaw) {
  Eigen::Matrix3d r;  // columns: camera x (right), y (down), z (forward) in the world
  r.col(0) = Eigen::Vector3d(1, 0, 0);
  r.col(1) = Eigen::Vector3d(0, 0, -1);
  r.col(2) = Eigen::Vector3d(0, 1, 0);
  return Pose(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r, Eigen::Vector3d(0, 0, 1.5));
}

// Draws 3-D segments (world) seen from world_from_camera: a corridor of pillars with
// vertical edges, beams across and lane lines along it, all along the axes turned by
// axes_yaw about z. Grey 8-bit, anti-aliased strips on a mid-grey background.
cv::Mat DrawScene(const PinholeCamera& cam, const Pose& world_from_camera, double axes_yaw = 0) {
  cv::Mat img(cam.height, cam.width, CV_8UC1, cv::Scalar(90));
  const Eigen::Matrix3d axes = Eigen::AngleAxisd(axes_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Pose camera_from_world = world_from_camera.Inverse();
  // A strip 8 cm wide from a to b, so that its two edges are 3-D lines of the axis.
  auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d along = (b - a).normalized();
    const Eigen::Vector3d side = 0.04 * (std::abs(along.x()) > 0.5 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX());
    // With lens distortion a 3-D line is a curve: drawn as many short pieces.
    const int pieces = cam.distortion.IsZero() ? 1 : 64;
    for (int i = 0; i < pieces; ++i) {
      const Eigen::Vector3d p0 = a + (b - a) * (static_cast<double>(i) / pieces);
      const Eigen::Vector3d p1 = a + (b - a) * (static_cast<double>(i + 1) / pieces);
      std::vector<cv::Point> poly;
      const Eigen::Vector3d corners[4] = {p0 - side, p1 - side, p1 + side, p0 + side};
      for (const Eigen::Vector3d& c : corners) {
        const Eigen::Vector3d p = camera_from_world * (axes * c);
        if (p.z() < 0.5) return;
        const Eigen::Vector2d uv = cam.Project(p);
        poly.emplace_back(static_cast<int>(std::lround(uv.x() * 16)), static_cast<int>(std::lround(uv.y() * 16)));
      }
      cv::fillConvexPoly(img, poly, cv::Scalar(230), cv::LINE_AA, 4);  // 4 fractional bits
    }
  };
  for (int k = 0; k < 6; ++k) {
    const double y = 4 + 3 * k;
    for (double x : {-3.0, 3.0}) {
      line({x - 0.3, y, 0}, {x - 0.3, y, 3});  // pillar edges
      line({x + 0.3, y, 0}, {x + 0.3, y, 3});
    }
    line({-4, y, 3}, {4, y, 3});  // beam across
  }
  for (double x : {-1.5, 0.0, 1.5}) line({x, 2, 0}, {x, 22, 0});  // lane lines along
  for (double x : {-2.5, 2.5}) line({x, 2, 3}, {x, 22, 3});        // beams along
  return img;
}

double RotationErrorDeg(const Pose& a, const Pose& b) {
  double t, r;
  PoseStep(a, b, &t, &r);
  return r;
}

Pose Turned(const Pose& p, const Eigen::Vector3d& axis, double deg) {
  return p * Pose(Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized())), Eigen::Vector3d::Zero());
}

TEST(Manhattan, FindsTheDrawnSegmentsInNormalisedCoordinates) {
  const PinholeCamera cam = TestCamera();
  const Pose truth = LevelCamera(0);
  const auto segments = ExtractManhattanSegments(DrawScene(cam, truth), cam, ManhattanOptions());
  ASSERT_GE(segments.size(), 20u);
  for (const auto& s : segments) {
    EXPECT_DOUBLE_EQ(s.midpoint.z(), 1.0);
    EXPECT_NEAR(s.direction.norm(), 1.0, 1e-9);
    EXPECT_GE(s.length_px, ManhattanOptions().min_length_px);
  }
  // Longer minimum: fewer segments.
  ManhattanOptions longer;
  longer.min_length_px = 60;
  EXPECT_LT(ExtractManhattanSegments(DrawScene(cam, truth), cam, longer).size(), segments.size());
}

TEST(Manhattan, ScoreIsHighestAtTheTrueRotation) {
  const PinholeCamera cam = TestCamera();
  const Pose truth = LevelCamera(0.3);
  const auto segments = ExtractManhattanSegments(DrawScene(cam, truth), cam, ManhattanOptions());
  const double at_truth = ManhattanScore(segments, truth.RotationMatrix().transpose(), 0, 0.5);
  EXPECT_GT(at_truth, 0.8);
  EXPECT_LE(at_truth, 1.0);
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}) {
    const double off = ManhattanScore(segments, Turned(truth, axis, 1.0).RotationMatrix().transpose(), 0, 0.5);
    EXPECT_LT(off, at_truth - 0.05) << "axis " << axis.transpose();
  }
  EXPECT_EQ(ManhattanScore({}, truth.RotationMatrix().transpose(), 0, 0.5), 0.0);
}

TEST(Manhattan, TurnsRotatedGuessesBackAndKeepsTheCameraCentre) {
  const PinholeCamera cam = TestCamera();
  const ManhattanLocalizer stage;
  for (double yaw : {0.0, 0.4, -0.9}) {
    const Pose truth = LevelCamera(yaw);
    const Frame frame{DrawScene(cam, truth), cam, 0, 0};
    for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1),
                                        Eigen::Vector3d(1, -1, 0.5)}) {
      Pose initial = Turned(truth, axis, 1.0);
      initial.set_translation(truth.translation() + Eigen::Vector3d(0.1, -0.2, 0.05));
      auto r = stage.Localize(frame, initial);
      ASSERT_TRUE(r.ok()) << r.message();
      EXPECT_LT(RotationErrorDeg(truth, r->world_from_camera), 0.15) << "yaw " << yaw << " axis " << axis.transpose();
      EXPECT_EQ(r->world_from_camera.translation(), initial.translation());
      // Trace: one iteration per level, chained, the last one the result, scores rising.
      ASSERT_EQ(r->iterations.size(), stage.options().sigma_deg.size());
      EXPECT_TRUE(r->iterations.front().pose_before.translation() == initial.translation());
      EXPECT_LT(RotationErrorDeg(r->iterations.front().pose_before, initial), 1e-9);
      for (size_t i = 1; i < r->iterations.size(); ++i)
        EXPECT_LT(RotationErrorDeg(r->iterations[i].pose_before, r->iterations[i - 1].pose_after), 1e-9);
      // Candidates: the level's start, the wide search's end and the narrow one's (the
      // default runs both); the chosen one scores best.
      for (const auto& it : r->iterations) {
        ASSERT_EQ(it.candidates.size(), 3u);
        ASSERT_GE(it.chosen, 0);
        ASSERT_LT(it.chosen, 3);
        for (const auto& c : it.candidates) EXPECT_LE(c.value, it.value);
        EXPECT_EQ(it.value, it.candidates[static_cast<size_t>(it.chosen)].value);
        EXPECT_LT(RotationErrorDeg(it.pose_after, it.candidates[static_cast<size_t>(it.chosen)].world_from_camera), 1e-12);
      }
      EXPECT_LT(RotationErrorDeg(r->iterations.back().pose_after, r->world_from_camera), 1e-12);
      EXPECT_FALSE(r->has_value());
      EXPECT_EQ(r->stop_reason, StopReason::kConverged);
      EXPECT_GT(r->evaluations, 10);
    }
  }
}

// A wide-angle camera's barrel distortion bends the lines: their end points are undone
// before they are scored, so the stage turns the guesses back as without distortion; read
// as if undistorted, the same image leaves them turned.
TEST(Manhattan, UndoesLensDistortion) {
  PinholeCamera cam = TestCamera();
  cam.distortion.k1 = -0.3;
  cam.distortion.k2 = 0.08;
  PinholeCamera ignored = cam;
  ignored.distortion = Distortion{};
  const ManhattanLocalizer stage;
  std::vector<double> with, without;
  for (double yaw : {0.0, 0.4}) {
    const Pose truth = LevelCamera(yaw);
    const cv::Mat image = DrawScene(cam, truth);
    for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)}) {
      const Pose initial = Turned(truth, axis, 1.0);
      auto r = stage.Localize(Frame{image, cam, 0, 0}, initial);
      auto q = stage.Localize(Frame{image, ignored, 0, 0}, initial);
      ASSERT_TRUE(r.ok() && q.ok());
      with.push_back(RotationErrorDeg(truth, r->world_from_camera));
      without.push_back(RotationErrorDeg(truth, q->world_from_camera));
      EXPECT_LT(with.back(), 0.2) << "yaw " << yaw << " axis " << axis.transpose();
    }
  }
  const double with_mean = eval::ComputeStatistics(with).mean, without_mean = eval::ComputeStatistics(without).mean;
  std::printf("distorted lens, guesses turned by 1 deg: mean E_rot %.3f deg, %.3f deg with the distortion ignored\n",
              with_mean, without_mean);
  EXPECT_GT(without_mean, 2 * with_mean);
}

// The score weighs each segment by its length to a power: the pooled score of two segments
// is their own scores' weighted mean.
TEST(Manhattan, SegmentsWeighTheirLengthToAPower) {
  const PinholeCamera cam = TestCamera();
  const Pose truth = LevelCamera(0.2);
  const std::vector<ManhattanSegment> all = ExtractManhattanSegments(DrawScene(cam, truth), cam, ManhattanOptions());
  ASSERT_GE(all.size(), 2u);
  const Eigen::Matrix3d r = Turned(truth, Eigen::Vector3d(0, 1, 0), 0.8).RotationMatrix().transpose();
  // The longest and the shortest segment: their scores differ at a turned rotation.
  const auto [shortest, longest] = std::minmax_element(
      all.begin(), all.end(), [](const ManhattanSegment& a, const ManhattanSegment& b) { return a.length_px < b.length_px; });
  const double b1 = ManhattanScore({*longest}, r, 0, 0.5), b2 = ManhattanScore({*shortest}, r, 0, 0.5);
  ASSERT_GT(std::abs(b1 - b2), 1e-3);
  for (const double p : {0.0, 1.0, 2.0, 3.0}) {
    const double w1 = std::pow(longest->length_px, p), w2 = std::pow(shortest->length_px, p);
    EXPECT_NEAR(ManhattanScore({*longest, *shortest}, r, 0, 0.5, p), (w1 * b1 + w2 * b2) / (w1 + w2), 1e-12) << p;
  }
  ManhattanOptions o;
  o.length_weight_exponent = -1;
  EXPECT_FALSE(o.Check().ok());
  o.length_weight_exponent = std::nan("");
  EXPECT_FALSE(o.Check().ok());
}

// Segments of `length_px` at `midpoints` (normalised), each along the image line through
// its midpoint and the vanishing point of the world axis k % 3 seen with rotation R_cw.
std::vector<ManhattanSegment> SegmentsOf(const Eigen::Matrix3d& camera_from_world,
                                         const std::vector<Eigen::Vector2d>& midpoints, double length_px) {
  std::vector<ManhattanSegment> out;
  for (size_t k = 0; k < midpoints.size(); ++k) {
    ManhattanSegment g;
    g.midpoint = Eigen::Vector3d(midpoints[k].x(), midpoints[k].y(), 1.0);
    const Eigen::Vector3d l = g.midpoint.cross(camera_from_world.col(static_cast<Eigen::Index>(k % 3)));
    g.direction = Eigen::Vector2d(-l.y(), l.x()).normalized();
    g.length_px = length_px;
    out.push_back(g);
  }
  return out;
}

// segment_tolerance_px: a segment's tolerance is sqrt(sigma^2 + (px / length)^2), so many
// short segments that agree on a wrong turn outweigh a few long ones at the true rotation
// without it and not with it.
TEST(Manhattan, ShortSegmentsPullLessWithTheirOwnTolerance) {
  const Pose truth = LevelCamera(0.2);
  const Eigen::Matrix3d r_true = truth.RotationMatrix().transpose();
  const Eigen::Matrix3d r_off = Turned(truth, Eigen::Vector3d(0, 1, 0), 1.0).RotationMatrix().transpose();
  std::vector<Eigen::Vector2d> grid;
  for (int i = -10; i <= 10; ++i)
    for (int j = -7; j <= 7; ++j) grid.emplace_back(0.045 * i + 0.013, 0.045 * j + 0.007);
  std::vector<ManhattanSegment> segments = SegmentsOf(r_off, grid, 15);  // 315 short ones, turned 1 deg
  const auto long_ones = SegmentsOf(r_true, {{-0.6, -0.4}, {0.5, 0.3}, {-0.3, 0.5}}, 200);  // 3 long ones
  segments.insert(segments.end(), long_ones.begin(), long_ones.end());
  const double sigma = 0.5;
  // Without: the short ones win.
  EXPECT_GT(ManhattanScore(segments, r_off, 0, sigma, 1.5, 0.0), ManhattanScore(segments, r_true, 0, sigma, 1.5, 0.0));
  // With 0.5 px (the default): the long ones do.
  const double px = ManhattanOptions().segment_tolerance_px;
  ASSERT_EQ(px, 0.5);
  EXPECT_GT(ManhattanScore(segments, r_true, 0, sigma), ManhattanScore(segments, r_off, 0, sigma, 1.5, px) + 0.05);
  // One segment's score is the Gaussian of its sine at its own tolerance.
  const ManhattanSegment& g = segments.front();
  const Eigen::Vector3d l = g.midpoint.cross(r_true.col(0));
  const double sine = (g.direction.x() * l.x() + g.direction.y() * l.y()) / l.head<2>().norm();
  const double s = sigma * M_PI / 180, own = px / g.length_px;
  const double expected = std::exp(-sine * sine / (2 * (s * s + own * own)));
  EXPECT_NEAR(ManhattanScore({g}, r_true, 0, sigma, 1.5, px), expected, 1e-12);
  EXPECT_LT(expected, 0.999);  // the turned segment is off at the truth
  ManhattanOptions o;
  o.segment_tolerance_px = -0.1;
  EXPECT_FALSE(o.Check().ok());
  o.segment_tolerance_px = std::nan("");
  EXPECT_FALSE(o.Check().ok());
  o.segment_tolerance_px = 0;
  EXPECT_TRUE(o.Check().ok());
}

TEST(Manhattan, LevelsOneAtATimeEndWhereTheWholeStageDoes) {
  const PinholeCamera cam = TestCamera();
  const Pose truth = LevelCamera(0.25);
  const Frame frame{DrawScene(cam, truth), cam, 0, 0};
  const Pose initial = Turned(truth, Eigen::Vector3d(0.3, 1, -0.2), 1.2);
  const ManhattanOptions o;
  auto whole = ManhattanLocalizer(o).Localize(frame, initial);
  ASSERT_TRUE(whole.ok()) << whole.message();
  Pose p = initial;
  for (int level = 0; level < static_cast<int>(o.sigma_deg.size()); ++level) {
    const ManhattanOptions l = o.Level(level);
    ASSERT_EQ(l.sigma_deg.size(), 1u);
    EXPECT_EQ(l.sigma_deg[0], o.sigma_deg[static_cast<size_t>(level)]);
    EXPECT_DOUBLE_EQ(l.step_deg, o.step_deg / std::pow(3.0, level));
    auto r = ManhattanLocalizer(l).Localize(frame, p);
    ASSERT_TRUE(r.ok()) << r.message();
    p = r->world_from_camera;
  }
  // Not bit for bit: each level's simplex is set up around its own start, not the first
  // level's, so the two searches take other paths to the same optimum.
  EXPECT_LT(RotationErrorDeg(p, whole->world_from_camera), 0.01);
  EXPECT_LT(RotationErrorDeg(truth, p), 0.15);
}

TEST(Manhattan, AxesTurnedAboutTheVerticalNeedTheirYaw) {
  const PinholeCamera cam = TestCamera();
  const double axes_yaw = 20 * M_PI / 180;
  const Pose truth = LevelCamera(axes_yaw + 0.1);
  const Frame frame{DrawScene(cam, truth, axes_yaw), cam, 0, 0};
  const Pose initial = Turned(truth, Eigen::Vector3d(0, 1, 0), 1.0);
  ManhattanOptions o;
  o.axes_yaw_rad = axes_yaw;
  auto right = ManhattanLocalizer(o).Localize(frame, initial);
  ASSERT_TRUE(right.ok()) << right.message();
  EXPECT_LT(RotationErrorDeg(truth, right->world_from_camera), 0.15);
  // Told the axes are x and y: the lines fit no turn within the trusted 1.5 deg.
  auto wrong = ManhattanLocalizer().Localize(frame, initial);
  ASSERT_TRUE(wrong.ok()) << wrong.message();
  EXPECT_GT(RotationErrorDeg(truth, wrong->world_from_camera), 0.5);
}

TEST(Manhattan, KeepsTheGuessWithoutLinesOrBeyondTheTrustedTurn) {
  const PinholeCamera cam = TestCamera();
  const Pose truth = LevelCamera(0);
  const Pose initial = Turned(truth, Eigen::Vector3d(0, 1, 0), 1.0);
  // A blank image: nothing to measure.
  const Frame blank{cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(80, 80, 80)), cam, 0, 0};
  auto r = ManhattanLocalizer().Localize(blank, initial);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_LT(RotationErrorDeg(initial, r->world_from_camera), 1e-12);
  // A guess 3 deg off with the narrow search's 1.5 deg limit: never more than the limit away.
  const Frame frame{DrawScene(cam, truth), cam, 0, 0};
  const Pose far = Turned(truth, Eigen::Vector3d(0, 1, 0), 3.0);
  const ManhattanOptions narrow = ManhattanOptions().WithNarrowSearch();
  EXPECT_EQ(narrow.max_correction_deg, 1.5);
  EXPECT_EQ(narrow.sigma_deg, (std::vector<double>{2, 0.5}));
  auto limited = ManhattanLocalizer(narrow).Localize(frame, far);
  ASSERT_TRUE(limited.ok()) << limited.message();
  EXPECT_LE(RotationErrorDeg(far, limited->world_from_camera), 1.5 + 1e-9);
  EXPECT_GT(RotationErrorDeg(truth, limited->world_from_camera), 1.4);
  // A 5 deg limit (with the narrow search beside it) turns it back, and so does the
  // default, 6 deg with a 4 deg level first.
  ManhattanOptions wide = narrow;
  wide.max_correction_deg = 5;
  auto found = ManhattanLocalizer(wide).Localize(frame, far);
  ASSERT_TRUE(found.ok()) << found.message();
  EXPECT_LT(RotationErrorDeg(truth, found->world_from_camera), 0.15);
  EXPECT_EQ(ManhattanOptions().max_correction_deg, 6);
  auto by_default = ManhattanLocalizer().Localize(frame, far);
  ASSERT_TRUE(by_default.ok()) << by_default.message();
  EXPECT_LT(RotationErrorDeg(truth, by_default->world_from_camera), 0.15);
}

// The demo garage's frames, each with its ground truth and a guess turned by up to +-3 deg
// per angle (seeded); empty, with a failure added, when the garage cannot be read.
struct TurnedFrame {
  Frame frame;
  Pose truth, guess;
};
std::vector<TurnedFrame> DemoFramesTurned3Deg(const camloc::testing::DemoGarage& garage) {
  std::vector<TurnedFrame> out;
  if (!garage.status().ok()) {
    ADD_FAILURE() << garage.status().message();
    return out;
  }
  auto seq = garage.OpenSequence();
  if (!seq.ok()) {
    ADD_FAILURE() << seq.message();
    return out;
  }
  for (int i = 0; i < seq->size(); ++i) {
    auto image = seq->LoadImage(i);
    if (!image.ok()) {
      ADD_FAILURE() << image.message();
      return {};
    }
    PoseSampler sampler(5000 + static_cast<uint64_t>(i));
    const Pose truth = seq->world_from_camera().poses[i];
    out.push_back({Frame{*image, seq->calibration().camera, i, 0}, truth,
                   sampler.Perturb(truth, PerturbationRange::Symmetric(0, 3.0))});
  }
  return out;
}

// With a limit wider than narrow_correction_deg, a wide and a narrow search run from the
// same guess, and each level keeps the end that scores higher: its ends are those of the
// two searches run alone.
TEST(Manhattan, KeepsTheBetterOfTheWideAndTheNarrowSearch) {
  const camloc::testing::DemoGarage garage(12);
  const std::vector<TurnedFrame> frames = DemoFramesTurned3Deg(garage);
  ASSERT_FALSE(frames.empty());
  ManhattanOptions both_searches = ManhattanOptions().WithWideSearch(), wide_only, narrow_only;
  both_searches.wide_turn_penalty = 0;  // the higher score wins (the penalty: the next test)
  wide_only = both_searches;
  wide_only.narrow_correction_deg = 0;
  narrow_only = both_searches;
  narrow_only.max_correction_deg = both_searches.narrow_correction_deg;
  int narrow_won = 0, wide_won = 0;
  std::vector<double> errors_both, errors_narrow;
  for (const TurnedFrame& f : frames) {
    auto both = ManhattanLocalizer(both_searches).Localize(f.frame, f.guess);
    auto w = ManhattanLocalizer(wide_only).Localize(f.frame, f.guess);
    auto n = ManhattanLocalizer(narrow_only).Localize(f.frame, f.guess);
    ASSERT_TRUE(both.ok() && w.ok() && n.ok());
    ASSERT_EQ(both->iterations.size(), w->iterations.size());
    for (size_t l = 0; l < both->iterations.size(); ++l) {
      const IterationTrace& it = both->iterations[l];
      ASSERT_EQ(it.candidates.size(), 3u);
      // Candidate 1 is the wide search's end at this level, candidate 2 the narrow one's.
      EXPECT_LT(RotationErrorDeg(it.candidates[1].world_from_camera, w->iterations[l].pose_after), 1e-9);
      EXPECT_LT(RotationErrorDeg(it.candidates[2].world_from_camera, n->iterations[l].pose_after), 1e-9);
    }
    const double vw = w->iterations.back().value, vn = n->iterations.back().value;
    EXPECT_DOUBLE_EQ(both->iterations.back().value, std::max(vw, vn));
    const Pose& kept = vw >= vn ? w->world_from_camera : n->world_from_camera;
    EXPECT_LT(RotationErrorDeg(both->world_from_camera, kept), 1e-9);
    (vn > vw ? narrow_won : wide_won) += 1;
    errors_both.push_back(RotationErrorDeg(f.truth, both->world_from_camera));
    errors_narrow.push_back(RotationErrorDeg(f.truth, n->world_from_camera));
  }
  std::printf("guesses 3 deg off, %zu frames: the wide search's end kept %d times, the narrow one's %d; median E_rot "
              "%.2f deg (both) vs %.2f deg (narrow alone)\n",
              frames.size(), wide_won, narrow_won, eval::Median(errors_both), eval::Median(errors_narrow));
  EXPECT_GT(wide_won, 0);
  EXPECT_LT(eval::Median(errors_both), eval::Median(errors_narrow));
}

// wide_turn_penalty: an end turned beyond the narrow limit needs a score higher by that
// fraction per degree. Made prohibitive, nothing beyond the narrow limit is kept; at the
// default some of the 3-degree guesses still come back further than it.
TEST(Manhattan, TurnsBeyondTheNarrowLimitPayThePenalty) {
  const camloc::testing::DemoGarage garage(12);
  const std::vector<TurnedFrame> frames = DemoFramesTurned3Deg(garage);
  ASSERT_FALSE(frames.empty());
  const ManhattanOptions usual = ManhattanOptions().WithWideSearch();
  ManhattanOptions prohibitive = usual;
  prohibitive.wide_turn_penalty = 1e6;
  int beyond = 0;
  for (const TurnedFrame& f : frames) {
    auto p = ManhattanLocalizer(prohibitive).Localize(f.frame, f.guess);
    auto u = ManhattanLocalizer(usual).Localize(f.frame, f.guess);
    ASSERT_TRUE(p.ok() && u.ok());
    EXPECT_LE(RotationErrorDeg(f.guess, p->world_from_camera), usual.narrow_correction_deg + 1e-6) << f.frame.index;
    if (RotationErrorDeg(f.guess, u->world_from_camera) > usual.narrow_correction_deg + 1e-6) ++beyond;
  }
  EXPECT_GT(beyond, 0);
}

TEST(Manhattan, BadFramesAndOptionsAreErrors) {
  const PinholeCamera cam = TestCamera();
  const Frame wrong_size{cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), cam, 0, 0};
  auto r = ManhattanLocalizer().Localize(wrong_size, LevelCamera(0));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("100"), std::string::npos) << r.message();
  Pose nan_pose = LevelCamera(0);
  nan_pose.set_translation(Eigen::Vector3d(std::nan(""), 0, 0));
  EXPECT_FALSE(ManhattanLocalizer().Localize(Frame{DrawScene(cam, LevelCamera(0)), cam, 0, 0}, nan_pose).ok());

  EXPECT_TRUE(ManhattanOptions().Check().ok());
  auto bad = [](auto edit) {
    ManhattanOptions o;
    edit(o);
    return o.Check();
  };
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.sigma_deg.clear(); }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.sigma_deg = {2, 0}; }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.max_correction_deg = 0; }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.narrow_correction_deg = -1; }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.narrow_correction_deg = std::nan(""); }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.wide_turn_penalty = -0.1; }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.lsd_scales = {0.6, 0}; }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.lsd_scales = {1.5}; }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.lsd_scales.clear(); }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.refine_sigma_px = -0.5; }).ok());
  EXPECT_NE(bad([](ManhattanOptions& o) { o.refine_sigma_px = std::nan(""); }).message().find("refine_sigma_px"),
            std::string::npos);
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.min_length_px = -1; }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.max_width = -2; }).ok());
  EXPECT_FALSE(bad([](ManhattanOptions& o) { o.axes_yaw_rad = std::nan(""); }).ok());
  EXPECT_NE(bad([](ManhattanOptions& o) { o.step_deg = 0; }).message().find("step_deg"), std::string::npos);
}

// A stage that reports a fixed value and moves nothing.
class ValueStage : public Localizer {
 public:
  Result<LocalizationResult> Localize(const Frame&, const Pose& initial, Progress*) const override {
    LocalizationResult r;
    r.method = name();
    r.initial = r.world_from_camera = initial;
    IterationTrace it;
    it.pose_before = it.pose_after = initial;
    r.iterations.push_back(it);
    r.value = -0.25;
    return r;
  }
  std::string name() const override { return "value"; }
};

TEST(Manhattan, InAChainTheValueOfTheStageBeforeStays) {
  const PinholeCamera cam = TestCamera();
  const Pose truth = LevelCamera(0.2);
  const Frame frame{DrawScene(cam, truth), cam, 0, 0};
  const ChainedLocalizer chain({std::make_shared<ValueStage>(), std::make_shared<ManhattanLocalizer>()});
  auto r = chain.Localize(frame, Turned(truth, Eigen::Vector3d(1, 0, 0), 1.0));
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->value, -0.25);
  EXPECT_EQ(r->method, "value+manhattan");
  EXPECT_LT(RotationErrorDeg(truth, r->world_from_camera), 0.15);
  ASSERT_EQ(r->iterations.size(), 1 + ManhattanOptions().sigma_deg.size());
  EXPECT_EQ(r->iterations.back().stage, 1);
}

// The camera images of a generated demo-size garage (ray traced: lighting, noise, parked
// cars), guesses turned by up to +-1 deg per axis: the stage takes most of that away.
TEST(Manhattan, ReducesRotationErrorOnAGeneratedGarage) {
  const camloc::testing::DemoGarage garage(12);
  ASSERT_TRUE(garage.status().ok()) << garage.status().message();
  auto seq = garage.OpenSequence();
  ASSERT_TRUE(seq.ok()) << seq.message();

  const ManhattanLocalizer stage;
  std::vector<double> before, after;
  for (int i = 0; i < seq->size(); ++i) {
    auto image = seq->LoadImage(i);
    ASSERT_TRUE(image.ok()) << image.message();
    const Pose truth = seq->world_from_camera().poses[i];
    PoseSampler sampler(3000 + static_cast<uint64_t>(i));
    const Pose initial = sampler.Perturb(truth, PerturbationRange::Symmetric(0, 1.0));
    auto r = stage.Localize(Frame{*image, seq->calibration().camera, i, 0}, initial);
    ASSERT_TRUE(r.ok()) << r.message();
    before.push_back(RotationErrorDeg(truth, initial));
    after.push_back(RotationErrorDeg(truth, r->world_from_camera));
  }
  const double b = eval::Median(before), a = eval::Median(after);
  std::printf("Manhattan stage, demo garage, %zu frames: median E_rot %.2f -> %.2f deg\n", before.size(), b, a);
  // 0.96 -> 0.29 deg (LSD's segments at 0.6 and 0.8, before their half-pixel shift was put
  // back: 0.38 deg; LSD at 0.6 alone: 0.46 deg without each segment's own tolerance, 0.50 deg
  // with it; docs/accuracy.md "Each segment's own tolerance", "LSD's half-pixel shift and sub-pixel
  // segments").
  EXPECT_LT(a, 0.5 * b);
}

// A straight step edge through (x0, y0) at `deg` from the image's x axis, dark above it, drawn
// with 8x8 supersampling (so its position is sub-pixel), and noise of sigma `noise` grey levels.
cv::Mat DrawEdge(double x0, double y0, double deg, double noise, uint64_t seed) {
  cv::Mat img(120, 200, CV_8UC1);
  const double c = std::cos(deg * M_PI / 180), s = std::sin(deg * M_PI / 180);
  cv::RNG rng(seed);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      int below = 0;
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
          const double px = x - 0.5 + (i + 0.5) / 8 - x0, py = y - 0.5 + (j + 0.5) / 8 - y0;
          below += (-s * px + c * py) > 0 ? 1 : 0;  // the side the normal (-s, c) points to
        }
      const double v = 60 + 120 * below / 64.0 + rng.gaussian(noise);
      img.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(v);
    }
  return img;
}

// Angle (deg) between a segment and the line at `deg`, and the distance (px) of the
// segment's midpoint from the line through (x0, y0).
void SegmentError(const cv::Vec4f& l, double x0, double y0, double deg, double* angle_deg, double* offset_px) {
  const double c = std::cos(deg * M_PI / 180), s = std::sin(deg * M_PI / 180);
  const double a = std::atan2(l[3] - l[1], l[2] - l[0]) * 180 / M_PI - deg;
  *angle_deg = std::abs(std::remainder(a, 180.0));
  const double mx = 0.5 * (l[0] + l[2]) - x0, my = 0.5 * (l[1] + l[3]) - y0;
  *offset_px = std::abs(-s * mx + c * my);
}

// The sub-pixel refit finds a noisy edge's line from a segment put 0.8 px beside it and turned
// by 1 degree. (On such ideal straight edges LSD's own direction is finer still, 0.01 degrees;
// on the garages' images the refit's are better: docs/accuracy.md "LSD's half-pixel shift and sub-pixel
// segments".)
TEST(Manhattan, RefitSegmentsFindTheEdgeToASubPixel) {
  std::vector<double> refit_angle, refit_offset;
  for (int k = 0; k < 8; ++k) {
    const double x0 = 100.3 + 0.1 * k, y0 = 60.37 - 0.07 * k, deg = -6 + 1.7 * k;
    const cv::Mat img = DrawEdge(x0, y0, deg, 8, 40 + k);
    // A guess beside the edge: 0.8 px along the normal, turned by 1 degree about (x0, y0).
    const double g = (deg + 1) * M_PI / 180, half = 70;
    const double nx = -std::sin(deg * M_PI / 180) * 0.8, ny = std::cos(deg * M_PI / 180) * 0.8;
    std::vector<cv::Vec4f> guess{cv::Vec4f(static_cast<float>(x0 + nx - half * std::cos(g)),
                                           static_cast<float>(y0 + ny - half * std::sin(g)),
                                           static_cast<float>(x0 + nx + half * std::cos(g)),
                                           static_cast<float>(y0 + ny + half * std::sin(g)))};
    ASSERT_EQ(RefineSegments(img, 0.7, &guess), 1);
    double a = 0, o = 0;
    SegmentError(guess[0], x0, y0, deg, &a, &o);
    refit_angle.push_back(a);
    refit_offset.push_back(o);
  }
  const double refit = eval::Median(refit_angle);
  std::printf("refit edge direction error, median of 8 noisy edges: %.3f deg (offset %.3f px)\n", refit,
              eval::Median(refit_offset));
  EXPECT_LT(refit, 0.1);
  EXPECT_LT(*std::max_element(refit_offset.begin(), refit_offset.end()), 0.15);
}

// LSD's end points at every scale lie on the edge (OpenCV's shrinking leaves them 0.5 (1/s - 1)
// px up and to the left, which ExtractManhattanSegments puts back): near-horizontal and
// near-vertical edges, pixel coordinates (a camera with f = 1 and the principal point at 0).
TEST(Manhattan, SegmentsLieOnTheEdgeAtEveryLsdScale) {
  EXPECT_DOUBLE_EQ(LsdScaleShiftPx(1.0), 0.0);
  EXPECT_NEAR(LsdScaleShiftPx(0.5), 0.5, 1e-12);
  const PinholeCamera pixels(1, 1, 0, 0, 200, 120);
  for (const double deg : {2.3, 91.7}) {
    const double x0 = 100.3, y0 = 60.4;
    cv::Mat img = DrawEdge(x0, y0, deg, 2, 9);
    for (const double scale : {1.0, 0.8, 0.6, 0.5}) {
      ManhattanOptions o;
      o.lsd_scales = {scale};
      o.refine_sigma_px = 0;  // LSD's own end points
      o.min_length_px = 40;
      const std::vector<ManhattanSegment> found = ExtractManhattanSegments(img, pixels, o);
      ASSERT_FALSE(found.empty()) << deg << " deg, scale " << scale;
      for (const ManhattanSegment& g : found) {
        const double c = std::cos(deg * M_PI / 180), s = std::sin(deg * M_PI / 180);
        const double off = -s * (g.midpoint.x() - x0) + c * (g.midpoint.y() - y0);
        EXPECT_LT(std::abs(off), 0.1) << deg << " deg, scale " << scale << ": midpoint " << g.midpoint.transpose();
      }
    }
  }
}

// Without an edge under it (a flat image, an edge farther than the search), a segment is left
// as it was.
TEST(Manhattan, RefitLeavesSegmentsWithoutAnEdge) {
  const cv::Mat flat(120, 200, CV_8UC1, cv::Scalar(100));
  std::vector<cv::Vec4f> segments{cv::Vec4f(20, 30, 150, 40), cv::Vec4f(5, 5, 5.5f, 5.5f)};
  const std::vector<cv::Vec4f> before = segments;
  EXPECT_EQ(RefineSegments(flat, 0.7, &segments), 0);
  EXPECT_EQ(segments, before);
  // An edge 40 px away from the segment is not found (the search reaches 1.5 px).
  const cv::Mat edge = DrawEdge(100, 80, 0, 0, 1);
  std::vector<cv::Vec4f> far{cv::Vec4f(20, 40, 180, 40)};
  EXPECT_EQ(RefineSegments(edge, 0.7, &far), 0);
  EXPECT_EQ(far[0], cv::Vec4f(20, 40, 180, 40));
  std::vector<cv::Vec4f> none;
  EXPECT_EQ(RefineSegments(edge, 0.7, &none), 0);
}

// Median rotation errors (deg) of stages `a` and `b` on the demo garage's frames, both from
// the same guesses: the ground truth turned by up to `noise_deg` (seeded per frame). Empty
// (with a test failure) when a frame or a stage fails.
std::vector<double> DemoGarageMedians(const ManhattanLocalizer& a, const ManhattanLocalizer& b, double noise_deg) {
  const camloc::testing::DemoGarage garage(12);
  if (!garage.status().ok()) {
    ADD_FAILURE() << garage.status().message();
    return {};
  }
  auto seq = garage.OpenSequence();
  if (!seq.ok()) {
    ADD_FAILURE() << seq.message();
    return {};
  }
  std::vector<double> ea, eb;
  for (int i = 0; i < seq->size(); ++i) {
    auto image = seq->LoadImage(i);
    const Pose truth = seq->world_from_camera().poses[i];
    PoseSampler sampler(5000 + static_cast<uint64_t>(i));
    const Pose initial = sampler.Perturb(truth, PerturbationRange::Symmetric(0, noise_deg));
    if (!image.ok()) {
      ADD_FAILURE() << image.message();
      return {};
    }
    const Frame frame{*image, seq->calibration().camera, i, 0};
    auto ra = a.Localize(frame, initial);
    auto rb = b.Localize(frame, initial);
    if (!ra.ok() || !rb.ok()) {
      ADD_FAILURE() << "frame " << i << ": " << (ra.ok() ? rb.message() : ra.message());
      return {};
    }
    ea.push_back(RotationErrorDeg(truth, ra->world_from_camera));
    eb.push_back(RotationErrorDeg(truth, rb->world_from_camera));
  }
  return {eval::Median(ea), eval::Median(eb), static_cast<double>(ea.size())};
}

// LSD's smoothing (lsd_scales) keeps the rendered images' noise out of the segments: started at
// the ground truth, the stage stays nearer it with the default scales than with none (1).
TEST(Manhattan, LsdSmoothingKeepsImageNoiseOutOfTheRotation) {
  ManhattanOptions unsmoothed;
  unsmoothed.lsd_scales = {1.0};
  const std::vector<double> m = DemoGarageMedians(ManhattanLocalizer(), ManhattanLocalizer(unsmoothed), 0);
  ASSERT_EQ(m.size(), 3u);
  std::printf("Manhattan stage from the ground truth, demo garage, %.0f frames: median E_rot %.3f deg "
              "(the default LSD scales), %.3f deg (1.0)\n",
              m[2], m[0], m[1]);
  EXPECT_LT(m[0], 0.5 * m[1]);
}

// On the generated garage's images, from 1 degree of noise, the default segments (refitted,
// LSD at 0.5 and 0.6) end nearer the true rotation than LSD's own segments at 0.6 and 0.8, the
// default before (docs/accuracy.md "LSD's half-pixel shift and sub-pixel segments").
TEST(Manhattan, RefitSegmentsTurnNearerOnAGeneratedGarage) {
  ManhattanOptions lsd_only;
  lsd_only.refine_sigma_px = 0;
  lsd_only.lsd_scales = {0.6, 0.8};
  const std::vector<double> m = DemoGarageMedians(ManhattanLocalizer(lsd_only), ManhattanLocalizer(), 1.0);
  ASSERT_EQ(m.size(), 3u);
  std::printf("Manhattan stage from 1 deg, demo garage, %.0f frames: median E_rot %.3f deg (LSD 0.6 and 0.8, "
              "not refitted), %.3f deg (the default: refitted, LSD 0.5 and 0.6)\n",
              m[2], m[0], m[1]);
  EXPECT_LT(m[1], m[0]);
}

}  // namespace
}  // namespace camloc::localize
