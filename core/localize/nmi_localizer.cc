#include "core/localize/nmi_localizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "core/base/enum_names.h"
#include "core/base/timer.h"

namespace camloc::localize {

constexpr EnumName<NmiChannel> kChannelNames[] = {{NmiChannel::kAuto, "auto"},
                                                   {NmiChannel::kIntensity, "intensity"},
                                                   {NmiChannel::kDepthEdges, "depth-edges"},
                                                   {NmiChannel::kBoth, "both"}};

std::string ToString(NmiChannel c) { return NameOf(kChannelNames, c); }

Result<NmiChannel> ParseNmiChannel(const std::string& name) { return ParseName(kChannelNames, name, "NMI channel"); }

render::RenderOptions NmiLocalizerOptions::DefaultRenderOptions() {
  render::RenderOptions r;
  r.splat_radius_px = 1;
  return r;
}

Status NmiLocalizerOptions::Check() const {
  auto err = [](const std::string& m) { return Status::Error("nmi localizer options: " + m); };
  if (bins < 2 || bins > 256) return err("bins must be in 2..256, got " + std::to_string(bins));
  if (compare_width < 0) return err("compare_width must be >= 0");
  if (levels < 1 || levels > 10) return err("levels must be in 1..10, got " + std::to_string(levels));
  if (!(step_trans_m > 0) || !std::isfinite(step_trans_m)) return err("step_trans_m must be finite and > 0");
  if (!(step_rot_deg > 0) || !(step_rot_deg <= 90)) return err("step_rot_deg must be in (0, 90]");
  if (!(level_shrink > 0) || !(level_shrink <= 1)) return err("level_shrink must be in (0, 1]");
  if (max_evaluations_per_level < 7) return err("max_evaluations_per_level must be >= 7 (one simplex)");
  if (!(f_tolerance >= 0) || !std::isfinite(f_tolerance)) return err("f_tolerance must be finite and >= 0");
  if (!(x_tolerance_fraction >= 0) || !std::isfinite(x_tolerance_fraction)) return err("x_tolerance_fraction must be finite and >= 0");
  if (min_pixels < 1) return err("min_pixels must be >= 1");
  if (!(max_offset_trans_m >= 0) || !std::isfinite(max_offset_trans_m)) return err("max_offset_trans_m must be finite and >= 0");
  if (!(max_offset_rot_deg >= 0) || !(max_offset_rot_deg <= 180)) return err("max_offset_rot_deg must be in [0, 180]");
  const Status r = render.Check();
  if (!r.ok()) return err("render: " + r.message());
  return Status::Ok();
}

struct NmiLocalizer::Prepared {
  PinholeCamera camera;  // at the comparison size
  cv::Mat gray;          // CV_8UC1 at the comparison size
  cv::Mat edges;         // ImageEdges(gray) when depth edges are used
  render::RenderOptions render;
  NmiOptions intensity_nmi, edge_nmi;
};

NmiLocalizer::NmiLocalizer(std::shared_ptr<const render::DepthRenderer> renderer,
                           const NmiLocalizerOptions& options)
    : renderer_(std::move(renderer)), options_(options) {
  CAMLOC_CHECK(renderer_ != nullptr, "NmiLocalizer needs a renderer");
  const Status st = options_.Check();
  CAMLOC_CHECK(st.ok(), st.message());
  const PointCloud& points = renderer_->index().points();
  MapIntensityRange(points, &intensity_min_, &intensity_max_);
  channel_ = options_.channel;
  if (channel_ == NmiChannel::kAuto)
    channel_ = points.has_intensity() ? NmiChannel::kIntensity : NmiChannel::kDepthEdges;
}

Result<NmiLocalizer::Prepared> NmiLocalizer::Prepare(const Frame& frame) const {
  CAMLOC_RETURN_IF_ERROR(CheckFrame(frame));
  if (!renderer_->index_status().ok())
    return Result<Prepared>::Error("the map cannot be rendered: " + renderer_->index_status().message());
  if (renderer_->index().empty()) return Result<Prepared>::Error("the map is empty: it has no points to render");
  const bool need_intensity = channel_ == NmiChannel::kIntensity || channel_ == NmiChannel::kBoth;
  if (need_intensity && !renderer_->index().points().has_intensity())
    return Result<Prepared>::Error("NMI channel '" + ToString(channel_) +
                                   "' needs map intensity, but the map has none (use depth-edges)");
  Prepared p;
  int w = frame.camera.width, h = frame.camera.height;
  if (options_.compare_width > 0 && options_.compare_width < w) {
    h = std::max(1, static_cast<int>(std::lround(static_cast<double>(h) * options_.compare_width / w)));
    w = options_.compare_width;
  }
  p.camera = frame.camera.Rescaled(w, h);
  cv::Mat gray;
  if (frame.image.channels() == 3)
    cv::cvtColor(frame.image, gray, cv::COLOR_BGR2GRAY);
  else
    gray = frame.image;
  if (gray.cols != w || gray.rows != h)
    cv::resize(gray, p.gray, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  else
    p.gray = gray;
  if (channel_ == NmiChannel::kDepthEdges || channel_ == NmiChannel::kBoth) p.edges = ImageEdges(p.gray);
  p.render = options_.render;
  p.render.intensity = need_intensity;
  p.intensity_nmi.bins = p.edge_nmi.bins = options_.bins;
  p.intensity_nmi.min_pixels = p.edge_nmi.min_pixels = options_.min_pixels;
  p.intensity_nmi.a_min = 0;
  p.intensity_nmi.a_max = 256;
  p.intensity_nmi.b_min = intensity_min_;
  p.intensity_nmi.b_max = intensity_max_;
  // Gradient magnitudes: 8-bit Sobel up to ~1020; inverse-depth Sobel in 1/m per pixel.
  p.edge_nmi.a_min = 0;
  p.edge_nmi.a_max = 400;
  p.edge_nmi.b_min = 0;
  p.edge_nmi.b_max = 0.5;
  return p;
}

Result<double> NmiLocalizer::ScorePrepared(const Prepared& p, const Pose& world_from_camera,
                                           double* render_ms) const {
  const Timer t;
  auto r = renderer_->Render(p.camera, world_from_camera.Inverse(), p.render);
  if (render_ms) *render_ms += t.Millis();
  if (!r.ok()) return r.status();
  double score = 0;
  int parts = 0;
  if (channel_ == NmiChannel::kIntensity || channel_ == NmiChannel::kBoth) {
    if (r->intensity.empty()) return Result<double>::Error("the renderer produced no intensity image");
    score += ImageMapNmi(p.gray, r->intensity, r->depth, p.intensity_nmi);
    ++parts;
  }
  if (channel_ == NmiChannel::kDepthEdges || channel_ == NmiChannel::kBoth) {
    cv::Mat valid;
    const cv::Mat map_edges = InverseDepthEdges(r->depth, &valid);
    score += NormalizedMutualInformation(p.edges, map_edges, valid, p.edge_nmi);
    ++parts;
  }
  return score / parts;
}

Result<double> NmiLocalizer::Score(const Frame& frame, const Pose& world_from_camera) const {
  if (!world_from_camera.IsFinite()) return Result<double>::Error("the pose is not finite");
  auto p = Prepare(frame);
  if (!p.ok()) return p.status();
  return ScorePrepared(*p, world_from_camera, nullptr);
}

namespace {
Pose PoseAt(const Pose& origin, const Eigen::VectorXd& y, const Eigen::VectorXd& unit) {
  const Eigen::VectorXd x = y.cwiseProduct(unit);
  return origin * Pose::FromRotationVector(x.tail<3>(), x.head<3>());
}
}  // namespace

Result<LocalizationResult> NmiLocalizer::Localize(const Frame& frame, const Pose& initial,
                                                  Progress* progress) const {
  const Timer total;
  if (!initial.IsFinite())
    return Result<LocalizationResult>::Error("frame " + std::to_string(frame.index) +
                                             ": the initial pose is not finite (NaN or infinite values)");
  auto prepared = Prepare(frame);
  if (!prepared.ok()) return prepared.status();
  const Prepared& p = *prepared;

  // Variables in units of the first level's steps, so one tolerance fits all six.
  Eigen::VectorXd unit(6);
  unit << options_.step_trans_m, options_.step_trans_m, options_.step_trans_m, DegToRad(options_.step_rot_deg),
      DegToRad(options_.step_rot_deg), DegToRad(options_.step_rot_deg);

  LocalizationResult res;
  res.method = name();
  res.initial = initial;
  res.stop_reason = StopReason::kMaxIterations;
  double render_ms = 0, score_ms = 0, render_mark = 0, score_mark = 0;
  Timer iter_timer;
  std::string error;
  auto objective = [&](const Eigen::VectorXd& y) {
    const Eigen::VectorXd x = y.cwiseProduct(unit);
    if ((options_.max_offset_trans_m > 0 && x.head<3>().norm() > options_.max_offset_trans_m) ||
        (options_.max_offset_rot_deg > 0 && RadToDeg(x.tail<3>().norm()) > options_.max_offset_rot_deg)) {
      ++res.evaluations;
      return -kNmiNoOverlap;
    }
    const Timer t;
    double r_ms = 0;
    auto s = ScorePrepared(p, PoseAt(initial, y, unit), &r_ms);
    render_ms += r_ms;
    score_ms += t.Millis() - r_ms;
    ++res.evaluations;
    if (!s.ok()) {
      if (error.empty()) error = s.message();
      return std::numeric_limits<double>::infinity();
    }
    return -*s;  // minimise the negative score
  };

  Eigen::VectorXd y = Eigen::VectorXd::Zero(6);
  Pose best = initial;
  double best_score = kNoValue;
  const int total_evals = options_.levels * options_.max_evaluations_per_level;
  bool converged_last = false;
  Eigen::VectorXd traced_y;  // variables of the last trace entry's pose_after
  for (int level = 0; level < options_.levels; ++level) {
    const double scale = std::pow(options_.level_shrink, level);
    NelderMeadOptions nm;
    nm.max_evaluations = options_.max_evaluations_per_level;
    nm.f_tolerance = options_.f_tolerance;
    nm.x_tolerance = options_.x_tolerance_fraction * scale;
    const Eigen::VectorXd step = Eigen::VectorXd::Constant(6, scale);
    Pose before = best;
    auto callback = [&](const NelderMeadState& s) {
      IterationTrace tr;
      tr.pose_before = before;
      tr.candidates.resize(s.vertices.cols());
      for (int i = 0; i < s.vertices.cols(); ++i) {
        tr.candidates[i].world_from_camera = PoseAt(initial, s.vertices.col(i), unit);
        tr.candidates[i].corrected = tr.candidates[i].world_from_camera;
        tr.candidates[i].value = std::isfinite(s.values[i]) ? -s.values[i] : kNoValue;
      }
      tr.chosen = 0;
      tr.pose_after = tr.candidates[0].world_from_camera;
      traced_y = s.vertices.col(0);
      tr.value = tr.candidates[0].value;
      PoseStep(tr.pose_before, tr.pose_after, &tr.step_trans_m, &tr.step_rot_deg);
      tr.spread_trans_m = options_.step_trans_m * scale;
      tr.spread_rot_deg = options_.step_rot_deg * scale;
      tr.render_ms = render_ms - render_mark;
      tr.predict_ms = score_ms - score_mark;
      tr.total_ms = iter_timer.Millis();
      render_mark = render_ms;
      score_mark = score_ms;
      iter_timer.Restart();
      before = tr.pose_after;
      res.iterations.push_back(std::move(tr));
      if (progress) {
        progress->Report(std::min(level * options_.max_evaluations_per_level + s.evaluations, total_evals),
                         total_evals, "nmi");
        if (progress->Cancelled()) return false;
      }
      return error.empty();
    };
    const NelderMeadResult r = MinimizeNelderMead(objective, y, step, nm, callback);
    if (!error.empty())
      return Result<LocalizationResult>::Error("frame " + std::to_string(frame.index) + ": " + error);
    if (r.f <= (std::isfinite(best_score) ? -best_score : std::numeric_limits<double>::infinity())) {
      y = r.x;
      best = PoseAt(initial, y, unit);
      best_score = std::isfinite(r.f) ? -r.f : kNoValue;
    }
    converged_last = r.converged;
    if (r.stopped) {
      res.stop_reason = StopReason::kCancelled;
      break;
    }
  }
  if (res.stop_reason != StopReason::kCancelled && converged_last) res.stop_reason = StopReason::kConverged;
  // The trace ends at the estimate (a level may end without a simplex update).
  if (res.iterations.empty() || traced_y.size() != y.size() || traced_y != y) {
    IterationTrace tr;
    tr.pose_before = res.iterations.empty() ? initial : res.iterations.back().pose_after;
    tr.candidates.push_back({best, best_score, Pose(), best});
    tr.pose_after = best;
    tr.value = best_score;
    PoseStep(tr.pose_before, tr.pose_after, &tr.step_trans_m, &tr.step_rot_deg);
    res.iterations.push_back(std::move(tr));
    traced_y = y;
  }
  res.world_from_camera = best;
  res.value = best_score;
  res.total_ms = total.Millis();
  return res;
}

}  // namespace camloc::localize
