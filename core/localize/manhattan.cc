#include "core/localize/manhattan.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/base/timer.h"
#include "core/localize/nelder_mead.h"

namespace camloc::localize {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Matrix3d AxesInWorld(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // columns: the axes
}

Eigen::Matrix3d SmallRotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

Status ManhattanOptions::Check() const {
  if (!std::isfinite(axes_yaw_rad)) return Status::Error("Manhattan axes_yaw_rad must be finite");
  if (max_width < 0) return Status::Error("Manhattan max_width must be >= 0 (0 = the camera's size)");
  if (!(min_length_px >= 0) || !std::isfinite(min_length_px))
    return Status::Error("Manhattan min_length_px must be finite and >= 0");
  if (!(length_weight_exponent >= 0) || !std::isfinite(length_weight_exponent))
    return Status::Error("Manhattan length_weight_exponent must be finite and >= 0");
  if (!(segment_tolerance_px >= 0) || !std::isfinite(segment_tolerance_px))
    return Status::Error("Manhattan segment_tolerance_px must be finite and >= 0");
  if (min_segments < 1) return Status::Error("Manhattan min_segments must be >= 1");
  if (sigma_deg.empty()) return Status::Error("Manhattan sigma_deg needs at least one level");
  for (double s : sigma_deg)
    if (!(s > 0) || !std::isfinite(s)) return Status::Error("Manhattan sigma_deg entries must be > 0");
  if (!(step_deg > 0) || !std::isfinite(step_deg)) return Status::Error("Manhattan step_deg must be > 0");
  if (max_evaluations_per_level < 1) return Status::Error("Manhattan max_evaluations_per_level must be >= 1");
  if (!(max_correction_deg > 0)) return Status::Error("Manhattan max_correction_deg must be > 0");
  if (!(narrow_correction_deg >= 0) || !std::isfinite(narrow_correction_deg))
    return Status::Error("Manhattan narrow_correction_deg must be finite and >= 0 (0 = no narrow search)");
  if (!(wide_turn_penalty >= 0) || !std::isfinite(wide_turn_penalty))
    return Status::Error("Manhattan wide_turn_penalty must be finite and >= 0");
  if (!(refine_sigma_px >= 0) || !std::isfinite(refine_sigma_px))
    return Status::Error("Manhattan refine_sigma_px must be finite and >= 0 (0 = LSD's lines as they are)");
  if (lsd_scales.empty()) return Status::Error("Manhattan lsd_scales must not be empty");
  for (const double l : lsd_scales)
    if (!(l > 0 && l <= 1)) return Status::Error("Manhattan lsd_scales must be in (0, 1]");
  return Status::Ok();
}

ManhattanOptions ManhattanOptions::Level(int level) const {
  ManhattanOptions o = *this;
  o.sigma_deg = {sigma_deg.at(static_cast<size_t>(level))};
  o.step_deg = step_deg / std::pow(3.0, level);
  return o;
}

ManhattanOptions ManhattanOptions::WithWideSearch() const {
  ManhattanOptions o = *this;
  o.max_correction_deg = 6;
  o.sigma_deg = {4, 2, 0.5};
  return o;
}

ManhattanOptions ManhattanOptions::WithNarrowSearch() const {
  ManhattanOptions o = *this;
  o.max_correction_deg = 1.5;
  o.sigma_deg = {2, 0.5};
  return o;
}

double LsdScaleShiftPx(double lsd_scale) { return lsd_scale < 1 ? 0.5 * (1 / lsd_scale - 1) : 0.0; }

bool RefineSegment(const cv::Mat& gx, const cv::Mat& gy, cv::Vec4f* segment) {
  const cv::Vec4f& l = *segment;
  const Eigen::Vector2d p0(l[0], l[1]), p1(l[2], l[3]);
  const double length = (p1 - p0).norm();
  if (!(length >= 2)) return false;
  const Eigen::Vector2d t = (p1 - p0) / length;
  const Eigen::Vector2d n(-t.y(), t.x());
  // The gradient across the segment at (x, y), bilinear; NaN outside the image.
  const auto across = [&](const Eigen::Vector2d& q) {
    const double x = q.x(), y = q.y();
    if (!(x >= 0 && y >= 0 && x <= gx.cols - 1.001 && y <= gx.rows - 1.001)) return std::nan("");
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const double fx = x - x0, fy = y - y0;
    const auto at = [&](const cv::Mat& m) {
      const float* r0 = m.ptr<float>(y0);
      const float* r1 = m.ptr<float>(y0 + 1);
      return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
    };
    return at(gx) * n.x() + at(gy) * n.y();
  };
  constexpr double kStep = 0.5;  // pixels across
  constexpr int kHalf = 3;       // samples each side: +-1.5 px
  const int along = static_cast<int>(std::floor(length));
  // The edge's polarity: the sign of the summed gradient across the segment on LSD's line.
  double polarity = 0;
  for (int i = 0; i < along; ++i) {
    const double g = across(p0 + (i + 0.5) * (length / along) * t);
    if (std::isfinite(g)) polarity += g;
  }
  const double sign = polarity >= 0 ? 1.0 : -1.0;
  std::vector<Eigen::Vector2d> points;
  std::vector<double> weights;
  points.reserve(static_cast<size_t>(along));
  weights.reserve(static_cast<size_t>(along));
  for (int i = 0; i < along; ++i) {
    const Eigen::Vector2d c = p0 + (i + 0.5) * (length / along) * t;
    double g[2 * kHalf + 1];
    bool inside = true;
    int best = 0;
    for (int k = -kHalf; k <= kHalf; ++k) {
      g[k + kHalf] = sign * across(c + k * kStep * n);
      if (!std::isfinite(g[k + kHalf])) inside = false;
      if (inside && g[k + kHalf] > g[best]) best = k + kHalf;
    }
    // A peak inside the window, of the segment's polarity.
    if (!inside || best == 0 || best == 2 * kHalf || !(g[best] > 0)) continue;
    const double gm = g[best - 1], g0 = g[best], gp = g[best + 1];
    const double curvature = gm - 2 * g0 + gp;
    const double offset = curvature < 0 ? 0.5 * (gm - gp) / curvature : 0.0;  // in samples, |offset| <= 0.5
    points.push_back(c + ((best - kHalf) + offset) * kStep * n);
    weights.push_back(g0);
  }
  if (points.size() < std::max<size_t>(3, static_cast<size_t>(along) / 2)) return false;
  double wsum = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    mean += weights[i] * points[i];
    wsum += weights[i];
  }
  mean /= wsum;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d d = points[i] - mean;
    cov += weights[i] * d * d.transpose();
  }
  // The principal direction (the larger eigenvalue's eigenvector), turned like LSD's.
  const double angle = 0.5 * std::atan2(2 * cov(0, 1), cov(0, 0) - cov(1, 1));
  Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  if (d.dot(t) < 0) d = -d;
  if (d.dot(t) < std::cos(5 * kDegToRad)) return false;  // not the same edge
  const Eigen::Vector2d q0 = mean + (p0 - mean).dot(d) * d;
  const Eigen::Vector2d q1 = mean + (p1 - mean).dot(d) * d;
  *segment = cv::Vec4f(static_cast<float>(q0.x()), static_cast<float>(q0.y()), static_cast<float>(q1.x()),
                       static_cast<float>(q1.y()));
  return true;
}

int RefineSegments(const cv::Mat& grey, double sigma_px, std::vector<cv::Vec4f>* segments) {
  if (segments->empty()) return 0;
  cv::Mat smooth, gx, gy;
  grey.convertTo(smooth, CV_32F);
  cv::GaussianBlur(smooth, smooth, cv::Size(), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  cv::Sobel(smooth, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
  cv::Sobel(smooth, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REPLICATE);
  int refitted = 0;
  for (cv::Vec4f& l : *segments) refitted += RefineSegment(gx, gy, &l) ? 1 : 0;
  return refitted;
}

std::vector<ManhattanSegment> ExtractManhattanSegments(const cv::Mat& image, const PinholeCamera& camera,
                                                       const ManhattanOptions& options) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  double scale = 1.0;  // camera pixels per working pixel
  if (options.max_width > 0 && grey.cols > options.max_width) {
    const int factor = (grey.cols + options.max_width - 1) / options.max_width;
    cv::Mat small;
    cv::resize(grey, small, cv::Size(grey.cols / factor, grey.rows / factor), 0, 0, cv::INTER_AREA);
    grey = small;
    scale = factor;
  }
  std::vector<cv::Vec4f> found;
  for (const double lsd_scale : scale > 1 ? std::vector<double>{1.0} : options.lsd_scales) {
    std::vector<cv::Vec4f> at_scale;
    cv::createLineSegmentDetector(cv::LSD_REFINE_STD, lsd_scale)->detect(grey, at_scale);
    // LSD shrinks the image with cv::resize, whose pixel x' lies at (x' + 0.5) / s - 0.5 of
    // the image, and returns x' / s: every end point lies 0.5 (1 / s - 1) pixels up and to the
    // left of the edge (0.33 px at s = 0.6), which turns the rotation by about that over the
    // focal length (0.04 degrees at f = 500). Put back (docs/accuracy.md "LSD's half-pixel shift and
    // sub-pixel segments").
    const float shift = static_cast<float>(LsdScaleShiftPx(lsd_scale));
    for (cv::Vec4f& l : at_scale)
      for (int i = 0; i < 4; ++i) l[i] += shift;
    found.insert(found.end(), at_scale.begin(), at_scale.end());
  }
  // The refit fits straight lines in the image: with lens distortion a 3-D line's image is
  // a curve, whose fitted line leaves the end points off it (they are undone as points below).
  const bool distorted = !camera.distortion.IsZero();
  if (options.refine_sigma_px > 0 && !distorted) RefineSegments(grey, options.refine_sigma_px, &found);
  std::vector<ManhattanSegment> segments;
  for (cv::Vec4f l : found) {
    // Working pixel centres to camera pixel centres.
    for (int i = 0; i < 4; ++i) l[i] = static_cast<float>((l[i] + 0.5) * scale - 0.5);
    const double length = std::hypot(l[2] - l[0], l[3] - l[1]);
    if (!(length >= options.min_length_px)) continue;
    // Normalised image coordinates (distortion undone: a straight 3-D line is a curve in a
    // distorted image, which LSD cuts into shorter segments whose chords it then gives).
    const auto normalised = [&camera, distorted](double u, double v) -> Eigen::Vector2d {
      if (distorted) return camera.Unproject(Eigen::Vector2d(u, v), 1.0).head<2>();
      return Eigen::Vector2d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
    };
    const Eigen::Vector2d a = normalised(l[0], l[1]);
    const Eigen::Vector2d b = normalised(l[2], l[3]);
    ManhattanSegment s;
    s.midpoint = Eigen::Vector3d(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), 1.0);
    s.direction = (b - a).normalized();
    s.length_px = length;
    segments.push_back(s);
  }
  return segments;
}

double ManhattanScore(const std::vector<ManhattanSegment>& segments, const Eigen::Matrix3d& camera_from_world,
                      double axes_yaw_rad, double sigma_deg, double length_weight_exponent,
                      double segment_tolerance_px) {
  const Eigen::Matrix3d d = camera_from_world * AxesInWorld(axes_yaw_rad);  // columns: directions in camera
  const double s = sigma_deg * kDegToRad;
  double sum = 0, total = 0;
  for (const ManhattanSegment& g : segments) {
    const double own = segment_tolerance_px > 0 ? segment_tolerance_px / g.length_px : 0.0;  // radians
    const double inv = 1.0 / (2 * (s * s + own * own));
    double best = 0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d l = g.midpoint.cross(d.col(k));
      const double nn = l.x() * l.x() + l.y() * l.y();
      if (nn < 1e-24) continue;  // the midpoint is at the vanishing point
      const double sine = (g.direction.x() * l.x() + g.direction.y() * l.y()) / std::sqrt(nn);
      best = std::max(best, std::exp(-sine * sine * inv));
    }
    const double w = length_weight_exponent == 1 ? g.length_px : std::pow(g.length_px, length_weight_exponent);
    sum += w * best;
    total += w;
  }
  return total > 0 ? sum / total : 0.0;
}

ManhattanLocalizer::ManhattanLocalizer(const ManhattanOptions& options) : options_(options) {}

Result<LocalizationResult> ManhattanLocalizer::Localize(const Frame& frame, const Pose& initial,
                                                        Progress* progress) const {
  if (Status st = CheckFrame(frame); !st.ok()) return Result<LocalizationResult>::Error(st.message());
  if (!initial.IsFinite()) return Result<LocalizationResult>::Error("the initial pose is not finite");
  Timer total;
  LocalizationResult result;
  result.method = name();
  result.initial = initial;
  result.world_from_camera = initial;

  Timer segment_timer;
  const std::vector<ManhattanSegment> segments = ExtractManhattanSegments(frame.image, frame.camera, options_);
  const double segment_ms = segment_timer.Millis();
  const Eigen::Matrix3d r0 = initial.RotationMatrix();  // world_from_camera
  const auto rotation_at = [&](const Eigen::Vector3d& w) { return Eigen::Matrix3d(r0 * SmallRotation(w)); };
  const auto score_at = [&](const Eigen::Vector3d& w, double sigma) {
    return ManhattanScore(segments, rotation_at(w).transpose(), options_.axes_yaw_rad, sigma,
                          options_.length_weight_exponent, options_.segment_tolerance_px);
  };

  // One search per turn limit, each coarse to fine from its own previous level; a level
  // reports the better of them at its sigma (so that its first k levels alone give the same
  // trace, which the GUI's stepping relies on).
  std::vector<double> limits_deg{options_.max_correction_deg};
  if (options_.narrow_correction_deg > 0 && options_.narrow_correction_deg < options_.max_correction_deg)
    limits_deg.push_back(options_.narrow_correction_deg);
  std::vector<Eigen::Vector3d> ends(limits_deg.size(), Eigen::Vector3d::Zero());
  // With both searches, a turn beyond the narrow limit must score higher by
  // wide_turn_penalty per degree beyond it to be kept (a prior for the guess).
  const auto ranked = [&](const Eigen::Vector3d& w, double value) {
    if (limits_deg.size() < 2) return value;
    const double beyond_deg = std::max(0.0, w.norm() / kDegToRad - options_.narrow_correction_deg);
    return value / (1.0 + options_.wide_turn_penalty * beyond_deg);
  };
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  const int levels = static_cast<int>(options_.sigma_deg.size());
  const bool enough = static_cast<int>(segments.size()) >= options_.min_segments;
  for (int level = 0; level < levels; ++level) {
    Timer level_timer;
    const ManhattanOptions level_options = options_.Level(level);
    const double sigma = level_options.sigma_deg[0];
    const double step = level_options.step_deg * kDegToRad;
    IterationTrace tr;
    tr.pose_before = Pose(rotation_at(best), initial.translation());
    CandidateTrace start;
    start.world_from_camera = tr.pose_before;
    start.value = score_at(best, sigma);
    start.corrected = start.world_from_camera;
    tr.candidates.push_back(start);
    tr.chosen = 0;
    int evaluations = 1;
    double best_value = start.value, best_rank = ranked(best, start.value);
    Eigen::Vector3d level_best = best;
    for (size_t k = 0; k < limits_deg.size(); ++k) {
      double value = start.value;  // a search that begins at the level's start
      if (ends[k] != best) {
        value = score_at(ends[k], sigma);
        ++evaluations;
      }
      if (enough) {
        NelderMeadOptions nm;
        nm.max_evaluations = options_.max_evaluations_per_level;
        nm.f_tolerance = 1e-6;
        nm.x_tolerance = step * 0.02;
        const double limit = limits_deg[k] * kDegToRad;
        const Objective f = [&](const Eigen::VectorXd& x) {
          const Eigen::Vector3d w = x.head<3>();
          if (w.norm() > limit) return 1.0;  // outside the trusted region: worse than any score
          return -score_at(w, sigma);
        };
        const NelderMeadResult r = MinimizeNelderMead(f, ends[k], Eigen::Vector3d::Constant(step), nm);
        evaluations += r.evaluations;
        if (-r.f > value) {
          ends[k] = r.x.head<3>();
          value = -r.f;
        }
      }
      CandidateTrace c;
      c.world_from_camera = Pose(rotation_at(ends[k]), initial.translation());
      c.value = value;  // scored by the search already
      c.corrected = c.world_from_camera;
      tr.candidates.push_back(c);
      if (const double rank = ranked(ends[k], value); rank > best_rank) {
        best_rank = rank;
        best_value = value;
        level_best = ends[k];
        tr.chosen = static_cast<int>(tr.candidates.size()) - 1;
      }
    }
    best = level_best;
    tr.pose_after = tr.candidates[static_cast<size_t>(tr.chosen)].world_from_camera;
    tr.value = best_value;
    PoseStep(tr.pose_before, tr.pose_after, &tr.step_trans_m, &tr.step_rot_deg);
    tr.spread_rot_deg = step / kDegToRad;
    tr.predict_ms = level_timer.Millis() + (level == 0 ? segment_ms : 0);
    tr.total_ms = tr.predict_ms;
    result.evaluations += evaluations;
    result.iterations.push_back(tr);
    if (progress) {
      progress->Report(level + 1, levels, "manhattan");
      if (progress->Cancelled()) {
        result.stop_reason = StopReason::kCancelled;
        break;
      }
    }
  }
  result.world_from_camera = result.iterations.back().pose_after;
  result.value = kNoValue;
  if (result.stop_reason != StopReason::kCancelled) result.stop_reason = StopReason::kConverged;
  result.total_ms = total.Millis();
  return result;
}

}  // namespace camloc::localize
