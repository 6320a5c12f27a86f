#include "core/calib/alignment_score.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/base/enum_names.h"
#include "core/localize/nmi.h"
#include "core/render/depth_renderer.h"

namespace camloc::calib {

constexpr EnumName<ScoreMethod> kMethodNames[] = {
    {ScoreMethod::kNmi, "nmi"}, {ScoreMethod::kEdge, "edge"}, {ScoreMethod::kCombined, "combined"}};

const char* ToString(ScoreMethod m) { return NameOf(kMethodNames, m); }

Result<ScoreMethod> ParseScoreMethod(const std::string& name) { return ParseName(kMethodNames, name, "score method"); }

Status ScoreOptions::Check() const {
  if (nmi_bins < 2 || nmi_bins > 256) return Status::Error("score: nmi_bins must be in 2..256");
  if (min_pixels < 1) return Status::Error("score: min_pixels must be >= 1");
  if (!(image_blur_sigma_px >= 0) || !std::isfinite(image_blur_sigma_px))
    return Status::Error("score: image_blur_sigma_px must be >= 0");
  if (!(near_m > 0) || !(far_m > near_m)) return Status::Error("score: need 0 < near_m < far_m");
  if (!(image_scale > 0 && image_scale <= 1)) return Status::Error("score: image_scale must be in (0, 1]");
  if (max_points < 0) return Status::Error("score: max_points must be >= 0");
  if (edge_window_px < 1 || edge_window_px > 64) return Status::Error("score: edge_window_px must be in 1..64");
  if (!(edge_min_jump_m > 0) || !(edge_rel_jump >= 0)) return Status::Error("score: edge jumps must be positive");
  if (!(edge_spread_px >= 0)) return Status::Error("score: edge_spread_px must be >= 0");
  return Status::Ok();
}

Result<std::shared_ptr<const AlignmentScorer>> AlignmentScorer::Create(const cv::Mat& image, const PointCloud& scan,
                                                                       const PinholeCamera& camera,
                                                                       const ScoreOptions& options,
                                                                       const Pose* crop) {
  using R = Result<std::shared_ptr<const AlignmentScorer>>;
  CAMLOC_RETURN_IF_ERROR(options.Check());
  CAMLOC_RETURN_IF_ERROR(camera.Check());
  CAMLOC_CHECK(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3), "image must be 8-bit grey or BGR");
  CAMLOC_CHECK(image.cols == camera.width && image.rows == camera.height, "image is ", image.cols, "x", image.rows,
               ", camera ", camera.width, "x", camera.height);
  if (scan.empty()) return R::Error("score: the scan has no points");
  if (options.method != ScoreMethod::kEdge && !scan.has_intensity())
    return R::Error("score: the scan has no intensity, which the NMI score needs (use the edge score)");

  std::shared_ptr<AlignmentScorer> s(new AlignmentScorer());
  s->options_ = options;
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else
    gray = image.clone();
  s->camera_ = camera;
  if (options.image_scale < 1) {
    const int w = std::max(8, static_cast<int>(std::lround(camera.width * options.image_scale)));
    const int h = std::max(8, static_cast<int>(std::lround(camera.height * options.image_scale)));
    cv::resize(gray, gray, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    s->camera_ = camera.Rescaled(w, h);
  }
  if (options.image_blur_sigma_px > 0) cv::GaussianBlur(gray, gray, cv::Size(), options.image_blur_sigma_px);
  s->gray_ = gray;

  // Edge field: spread gradient magnitude, normalised by its mean.
  if (options.method != ScoreMethod::kNmi) {
    cv::Mat mag = localize::ImageEdges(gray);
    if (options.edge_spread_px > 0) cv::GaussianBlur(mag, mag, cv::Size(), options.edge_spread_px);
    const double mean = cv::mean(mag)[0];
    s->edge_field_ = mag / std::max(mean, 1e-9);
  }

  // Points: optional crop, then an even stride down to max_points.
  const PinholeCamera& cam = s->camera_;
  const double mx = cam.width / 3.0, my = cam.height / 3.0;
  std::vector<size_t> keep;
  keep.reserve(scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d p = scan.xyz[i].cast<double>();
    if (!p.allFinite()) continue;
    if (crop) {
      const Eigen::Vector3d q = *crop * p;
      if (q.z() < options.near_m * 0.5 || q.z() > options.far_m * 1.5) continue;
      const double u = cam.fx * q.x() / q.z() + cam.cx, v = cam.fy * q.y() / q.z() + cam.cy;
      if (u < -mx || v < -my || u > cam.width + mx || v > cam.height + my) continue;
    }
    keep.push_back(i);
  }
  if (keep.empty()) return R::Error("score: no scan point lies in front of the camera");
  const size_t stride =
      options.max_points > 0 ? std::max<size_t>(1, (keep.size() + options.max_points - 1) / options.max_points) : 1;
  const bool with_i = scan.has_intensity();
  s->scan_.reserve(keep.size() / stride + 1, with_i);
  for (size_t k = 0; k < keep.size(); k += stride) {
    s->scan_.xyz.push_back(scan.xyz[keep[k]]);
    if (with_i) s->scan_.intensity.push_back(scan.intensity[keep[k]]);
  }
  if (with_i) localize::MapIntensityRange(s->scan_, &s->intensity_min_, &s->intensity_max_);
  if (!(s->intensity_max_ > s->intensity_min_)) s->intensity_max_ = s->intensity_min_ + 1;
  return std::shared_ptr<const AlignmentScorer>(std::move(s));
}

double AlignmentScorer::EdgeScore(const cv::Mat& depth, int64_t* points) const {
  const int W = depth.cols, H = depth.rows, win = options_.edge_window_px;
  double sum_w = 0, sum = 0;
  int64_t n = 0;
  for (int r = 0; r < H; ++r) {
    const float* d = depth.ptr<float>(r);
    for (int c = 0; c < W; ++c) {
      const float z = d[c];
      if (!(z > 0)) continue;
      const double thr = std::max(options_.edge_min_jump_m, options_.edge_rel_jump * z);
      double jump = 0;
      // Nearest return in each of the four directions along the row and the column.
      const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& dir : dirs) {
        for (int k = 1; k <= win; ++k) {
          const int cc = c + dir[0] * k, rr = r + dir[1] * k;
          if (cc < 0 || rr < 0 || cc >= W || rr >= H) break;
          const float zn = depth.ptr<float>(rr)[cc];
          if (zn > 0) {
            if (zn - z > thr) jump = std::max(jump, static_cast<double>(zn - z));
            break;
          }
        }
      }
      if (jump <= 0) continue;
      const double w = std::sqrt(std::min(jump, 10.0));
      sum_w += w;
      sum += w * edge_field_.ptr<float>(r)[c];
      ++n;
    }
  }
  if (points) *points = n;
  if (n < 10) return 0;
  return sum / sum_w;
}

double AlignmentScorer::Score(const Pose& camera_from_lidar, ScoreDetails* details) const {
  render::RenderOptions ro;
  ro.near_m = options_.near_m;
  ro.far_m = options_.far_m;
  ro.intensity = options_.method != ScoreMethod::kEdge;
  ro.threads = 1;  // callers parallelise over poses
  auto r = render::RenderPoints(scan_, camera_, camera_from_lidar, ro);
  ScoreDetails local;
  ScoreDetails& det = details ? *details : local;
  det = {};
  if (!r.ok()) return 0;
  det.pixels = cv::countNonZero(r->depth > 0);
  if (det.pixels < options_.min_pixels) return 0;
  double score = 0;
  if (options_.method != ScoreMethod::kEdge) {
    localize::NmiOptions no;
    no.bins = options_.nmi_bins;
    no.a_min = 0;
    no.a_max = 256;
    no.b_min = intensity_min_;
    no.b_max = intensity_max_;
    no.min_pixels = options_.min_pixels;
    det.nmi = localize::ImageMapNmi(gray_, r->intensity, r->depth, no);
    score = det.nmi;
  }
  if (options_.method != ScoreMethod::kNmi) {
    det.edge = EdgeScore(r->depth, &det.edge_points);
    score = options_.method == ScoreMethod::kEdge ? det.edge : (det.nmi > 0 ? det.nmi - 1 + 0.1 * det.edge : 0);
  }
  return score;
}

}  // namespace camloc::calib
