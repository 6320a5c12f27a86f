#include "app/calib_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "app/overlay.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/render/depth_renderer.h"

namespace camloc::app {

namespace fs = std::filesystem;

calib::NudgeSteps DebuggerSteps() {
  calib::NudgeSteps s;
  s.fine_trans_m = 0.01;
  s.coarse_trans_m = 0.10;
  s.fine_rot_deg = 0.1;
  s.coarse_rot_deg = 1.0;
  return s;
}

Result<CalibRigData> LoadCalibRig(const CalibRigPaths& paths) {
  using R = Result<CalibRigData>;
  if (paths.image.empty()) return R::Error("no camera image given (--calib-image PNG/JPG)");
  if (paths.scan.empty()) return R::Error("no LiDAR scan given (--calib-scan .bin/.pcd/.ply)");
  if (paths.calib.empty()) return R::Error("no calibration given (--calib calib.yaml | calib.txt | *-intrinsic.json)");
  for (const std::string* p : {&paths.image, &paths.scan, &paths.calib, &paths.extrinsic}) {
    std::error_code ec;
    if (!p->empty() && !fs::exists(*p, ec)) return R::Error(*p + ": no such file");
  }
  CalibRigData d;
  d.paths = paths;
  auto img = io::ReadColorImage(paths.image);
  if (!img.ok()) return R::Error(paths.image + ": " + img.message());
  d.image = *img;
  auto scan = io::ReadPointCloud(paths.scan);
  if (!scan.ok()) return R::Error(paths.scan + ": " + scan.message());
  if (scan->empty()) return R::Error(paths.scan + ": the scan has no points");
  d.scan = std::move(*scan);
  auto rig = paths.extrinsic.empty() ? calib::ReadRigCalibration(paths.calib, paths.kitti_camera)
                                     : calib::ReadOpenCalib(paths.calib, paths.extrinsic);
  if (!rig.ok()) return rig.status();
  d.rig = std::move(*rig);
  return d;
}

const char* ToString(SweepShape shape) {
  switch (shape) {
    case SweepShape::kSharp: return "sharp";
    case SweepShape::kFlat: return "flat";
    case SweepShape::kAmbiguous: return "ambiguous";
  }
  return "?";
}

double ScoreBaseline(calib::ScoreMethod method) {
  switch (method) {
    case calib::ScoreMethod::kNmi: return 1.0;
    case calib::ScoreMethod::kEdge: return 1.0;
    case calib::ScoreMethod::kCombined: return 0.1;
  }
  return 0.0;
}

SweepVerdict ClassifySweep(const calib::Sweep1D& s, double baseline, double flat_below, double ambiguous_above) {
  SweepVerdict v;
  const size_t n = s.scores.size();
  if (n == 0) {
    v.shape = SweepShape::kFlat;
    v.text = "empty sweep";
    return v;
  }
  const auto [lo_it, hi_it] = std::minmax_element(s.scores.begin(), s.scores.end());
  const double lo = *lo_it, hi = *hi_it;
  const size_t best = static_cast<size_t>(hi_it - s.scores.begin());
  v.best_offset = s.offsets[best];
  v.relative_range = hi > baseline ? (hi - lo) / (hi - baseline) : 0;
  const double span = s.offsets.back() - s.offsets.front();
  // The highest other local maximum, more than a fifth of the range from the best.
  double runner = -1;
  for (size_t i = 0; i < n; ++i) {
    if (i == best || std::abs(s.offsets[i] - s.offsets[best]) <= 0.2 * span) continue;
    const bool left_ok = i == 0 || s.scores[i] >= s.scores[i - 1];
    const bool right_ok = i + 1 == n || s.scores[i] >= s.scores[i + 1];
    if (left_ok && right_ok) runner = std::max(runner, s.scores[i]);
  }
  v.runner_up_ratio = runner >= 0 && hi > lo ? (runner - lo) / (hi - lo) : 0;
  const char* unit = calib::IsRotation(s.axis) ? "deg" : "m";
  char buf[256];
  if (v.relative_range < flat_below) {
    v.shape = SweepShape::kFlat;
    std::snprintf(buf, sizeof buf, "%s: flat (the score varies by %.1f %% of its height above chance): this axis is poorly constrained here",
                  calib::ToString(s.axis), 100 * v.relative_range);
  } else if (v.runner_up_ratio >= ambiguous_above) {
    v.shape = SweepShape::kAmbiguous;
    std::snprintf(buf, sizeof buf, "%s: ambiguous (best at %+.3g %s, another peak reaches %.0f %% of it)",
                  calib::ToString(s.axis), v.best_offset, unit, 100 * v.runner_up_ratio);
  } else {
    v.shape = SweepShape::kSharp;
    std::snprintf(buf, sizeof buf, "%s: sharp optimum at %+.3g %s (the score varies by %.0f %% of its height above chance)", calib::ToString(s.axis),
                  v.best_offset, unit, 100 * v.relative_range);
  }
  v.text = buf;
  return v;
}

CalibSession::CalibSession() : editor_(Pose(), DebuggerSteps()) {}
CalibSession::~CalibSession() = default;

namespace {
calib::ScoreOptions LiveScoreOptions(bool has_intensity) {
  calib::ScoreOptions o;
  o.method = has_intensity ? calib::ScoreMethod::kCombined : calib::ScoreMethod::kEdge;
  return o;
}
}  // namespace

Status CalibSession::Open(CalibRigData d) {
  if (d.image.empty() || d.image.type() != CV_8UC3)
    return Status::Error(d.paths.image + ": expected an 8-bit colour image");
  const std::string calib_name = d.paths.calib.empty() ? "the calibration" : d.paths.calib;
  if (Status s = calib::ApplyImageSize(&d.rig, d.image.cols, d.image.rows, d.paths.image.empty() ? "the image" : d.paths.image);
      !s.ok())
    return Status::Error(s.message() + " (give the image this calibration was made for, or a calibration for " +
                         std::to_string(d.image.cols) + "x" + std::to_string(d.image.rows) + " images)");
  if (Status s = d.rig.camera().Check(); !s.ok()) return Status::Error(calib_name + ": " + s.message());
  const Pose original = d.rig.camera_from_lidar();
  auto scorer = calib::AlignmentScorer::Create(d.image, d.scan, d.rig.camera(), LiveScoreOptions(d.scan.has_intensity()),
                                               &original);
  if (!scorer.ok()) return Status::Error(d.paths.scan + ": " + scorer.message());
  data_ = std::make_shared<const CalibRigData>(std::move(d));
  scorer_ = *scorer;
  editor_ = calib::ExtrinsicEditor(original, DebuggerSteps());
  history_.clear();
  next_sample_ = 0;
  original_scores_ = Score(original);
  Record("open");
  return Status::Ok();
}

CalibScores CalibSession::Score(const Pose& camera_from_lidar) const {
  CalibScores s;
  if (scorer_) scorer_->Score(camera_from_lidar, &s);
  return s;
}

void CalibSession::Record(const std::string& label) {
  if (history_.size() >= kMaxHistory) history_.erase(history_.begin());
  history_.push_back({next_sample_++, label, Score(edited())});
}

void CalibSession::Nudge(calib::Axis axis, int steps, bool coarse) {
  if (!is_open() || steps == 0) return;
  editor_.Nudge(axis, steps, coarse);
  Record(editor_.UndoLabel());
}

void CalibSession::SetAxis(calib::Axis axis, double value, bool merge) {
  if (!is_open()) return;
  editor_.SetAxis(axis, value, merge);
  Record(editor_.UndoLabel());
}

void CalibSession::SetEdited(const Pose& camera_from_lidar, const std::string& label) {
  if (!is_open()) return;
  editor_.SetEdited(camera_from_lidar, label);
  Record(label);
}

bool CalibSession::Undo() {
  if (!is_open() || !editor_.Undo()) return false;
  Record("undo");
  return true;
}

bool CalibSession::Redo() {
  if (!is_open() || !editor_.Redo()) return false;
  Record("redo");
  return true;
}

void CalibSession::Reset() {
  if (!is_open() || !editor_.modified()) return;
  editor_.Reset();
  Record("reset");
}

cv::Mat CalibSession::RenderOverlay() const { return RenderOverlay(shown()); }

cv::Mat CalibSession::RenderOverlay(const Pose& camera_from_lidar) const {
  if (!is_open()) return {};
  const CalibOverlayOptions& o = overlay_options_;
  render::RenderOptions ro;
  ro.near_m = 0.5;
  ro.far_m = 200.0;
  ro.intensity = o.color == PointColor::kIntensity && data_->scan.has_intensity();
  ro.splat_radius_px = std::clamp(o.point_radius_px, 0, 8);
  ro.splat_shape = render::SplatShape::kSquare;
  ro.occlusion_filter = o.occlusion_filter;
  auto r = render::RenderPoints(data_->scan, camera(), camera_from_lidar, ro);
  if (!r.ok()) {
    last_points_drawn_ = 0;
    return data_->image.clone();
  }
  last_points_drawn_ = r->points_drawn;
  const cv::Mat& rgb = data_->image;
  if (!ro.intensity) {
    OverlayOptions oo;
    oo.mode = OverlayMode::kPoints;
    oo.alpha = o.alpha;
    oo.min_depth_m = o.min_depth_m;
    oo.max_depth_m = o.max_depth_m;
    cv::Mat out = ComposeOverlay(rgb, r->depth, cv::Mat(), oo);
    return o.depth_scale ? AddDepthScale(out, o.min_depth_m, o.max_depth_m) : out;
  }
  // Intensity: scaled by the 2nd and 98th percentiles of what is drawn, plasma colours.
  const cv::Mat has = r->depth > 0;
  std::vector<float> values;
  values.reserve(static_cast<size_t>(cv::countNonZero(has)));
  for (int y = 0; y < has.rows; ++y) {
    const uint8_t* m = has.ptr<uint8_t>(y);
    const float* v = r->intensity.ptr<float>(y);
    for (int x = 0; x < has.cols; ++x)
      if (m[x]) values.push_back(v[x]);
  }
  double lo = 0, hi = 1;
  if (values.size() > 10) {
    auto at = [&](double q) {
      const size_t k = std::min(values.size() - 1, static_cast<size_t>(q * (values.size() - 1)));
      std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
      return static_cast<double>(values[k]);
    };
    lo = at(0.02);
    hi = at(0.98);
    if (hi <= lo) hi = lo + 1e-6;
  }
  cv::Mat scaled;
  r->intensity.convertTo(scaled, CV_8U, 255.0 / (hi - lo), -255.0 * lo / (hi - lo));
  cv::Mat color;
  cv::applyColorMap(scaled, color, cv::COLORMAP_PLASMA);
  cv::Mat blended, out = rgb.clone();
  cv::addWeighted(color, o.alpha, rgb, 1.0 - o.alpha, 0.0, blended);
  blended.copyTo(out, has);
  return out;
}

Status CalibSession::Save(const std::string& path, calib::CalibFormat format, std::vector<std::string>* written) const {
  if (!is_open()) return Status::Error("nothing to save: no rig is open");
  if (path.empty()) return Status::Error("no file name to save the calibration to");
  calib::RigCalibration rig = data_->rig;
  rig.calib.camera_from_lidar = edited();
  return calib::WriteRigCalibration(path, rig, format, written);
}

CalibSession::RefineRequest CalibSession::MakeRefineRequest(calib::ScoreMethod method) const {
  RefineRequest r;
  r.data = data_;
  r.start = edited();
  r.score.method = method;
  if (data_ && !data_->scan.has_intensity()) r.score.method = calib::ScoreMethod::kEdge;
  r.refine.coarse_scale = 0.5;  // as camloc-cli calibrate
  return r;
}

Result<calib::RefineResult> CalibSession::RunRefine(const RefineRequest& q, Progress* progress) {
  if (!q.data) return Result<calib::RefineResult>::Error("no rig is open");
  return calib::RefineExtrinsic(q.data->image, q.data->scan, q.data->rig.camera(), q.score, q.start, q.refine, progress);
}

void CalibSession::ApplyRefinement(const calib::RefineResult& result) { SetEdited(result.refined, "auto-refine"); }

Result<CalibSession::SweepRequest> CalibSession::MakeSweepRequest(calib::ScoreMethod method) const {
  using R = Result<SweepRequest>;
  if (!is_open()) return R::Error("no rig is open");
  SweepRequest q;
  q.center = edited();
  if (method == calib::ScoreMethod::kCombined && scorer_->options().method == method) {
    q.scorer = scorer_;
  } else {
    calib::ScoreOptions so;
    so.method = method;
    if (!data_->scan.has_intensity() && method != calib::ScoreMethod::kEdge)
      return R::Error(data_->paths.scan + ": the scan has no intensity; sweep with the edge score");
    const Pose crop = original();
    auto s = calib::AlignmentScorer::Create(data_->image, data_->scan, camera(), so, &crop);
    if (!s.ok()) return s.status();
    q.scorer = *s;
  }
  return q;
}

Result<CalibSession::SweepResult> CalibSession::RunSweep(const SweepRequest& q, Progress* progress) {
  using R = Result<SweepResult>;
  if (!q.scorer) return R::Error("no scorer");
  SweepResult out;
  out.two_axes = q.two_axes;
  if (!q.two_axes) {
    auto s = calib::SweepAxis(*q.scorer, q.center, q.axis_a, q.half_range_a, q.steps, progress);
    if (!s.ok()) return s.status();
    out.sweep = std::move(*s);
  } else {
    if (q.axis_a == q.axis_b) return R::Error("a two-axis sweep needs two different axes");
    auto s = calib::SweepAxes(*q.scorer, q.center, q.axis_a, q.half_range_a, q.axis_b, q.half_range_b, q.steps,
                              progress);
    if (!s.ok()) return s.status();
    out.sweep2d = std::move(*s);
  }
  return out;
}

}  // namespace camloc::app
