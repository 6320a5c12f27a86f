// How well a LiDAR scan projected with a camera_from_lidar extrinsic lines up with the
// camera image, for calibration debugging and auto-refinement. Two scores, larger = better:
//
//  * kNmi: normalised mutual information (H(A) + H(B)) / H(A, B) between the grey image and
//    the projected LiDAR intensity over the pixels the scan hits (localize::ImageMapNmi;
//    Pandey et al., JFR 2015). In [1, 2]; 0 when fewer than min_pixels are hit.
//  * kEdge: image gradient magnitude sampled at the scan's depth discontinuities (Levinson
//    & Thrun, "Automatic online calibration of cameras and lasers", RSS 2013). A projected
//    point is an edge point when a neighbour within edge_window_px along its row or column
//    of the z-buffer lies farther by more than max(edge_min_jump_m, edge_rel_jump * z); its
//    weight is sqrt(min(jump, 10 m)). The image side is the Sobel magnitude of the blurred
//    grey image, spread by a Gaussian of edge_spread_px so that near misses still score,
//    and divided by its image mean: 1 means "no better than random", more is better.
//  * kCombined: NMI - 1 + 0.1 * edge (both grow with alignment; the edge term's weight
//    makes it a tie-breaker of similar size).
//
// The scan is projected with render::RenderPoints (one pixel per point, z-buffer). The
// AlignmentScorer prepares the image once; Score is const and thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"

namespace camloc::calib {

enum class ScoreMethod { kNmi, kEdge, kCombined };
const char* ToString(ScoreMethod m);  // "nmi", "edge", "combined"
Result<ScoreMethod> ParseScoreMethod(const std::string& name);

struct ScoreOptions {
  ScoreMethod method = ScoreMethod::kNmi;
  int nmi_bins = 32;               // per channel, 2..256
  int min_pixels = 200;            // fewer hit pixels score 0
  double image_blur_sigma_px = 1.0;  // Gaussian blur of the grey image before scoring (0 = none)
  double near_m = 1.0;             // points nearer than this are ignored (metres, > 0)
  double far_m = 80.0;             // and farther than this
  // Image scale (0 < s <= 1): the image and the intrinsics are resized by s before scoring,
  // which widens the basin of the score and speeds it up.
  double image_scale = 1.0;
  // At most this many points are kept (an evenly strided subset); 0 = all.
  int64_t max_points = 0;
  // Edge score.
  int edge_window_px = 6;
  double edge_min_jump_m = 0.5;
  double edge_rel_jump = 0.1;
  double edge_spread_px = 2.0;

  Status Check() const;
};

struct ScoreDetails {
  double nmi = 0;          // when computed
  double edge = 0;         // when computed
  int64_t pixels = 0;      // pixels the scan hits
  int64_t edge_points = 0; // depth-discontinuity points used by the edge score
};

class AlignmentScorer {
 public:
  // `image`: 8-bit grey or BGR, of camera's size (CheckError otherwise: check the size with
  // calib::CheckImageSize first). `scan_lidar`: the scan in the LiDAR frame. The score uses
  // the scan's intensity (kNmi) and needs it: an error says so when it is missing.
  // `crop_camera_from_lidar` (optional): points behind that camera, or projecting far
  // outside the image (more than a third of its size), are dropped once here, since
  // scoring only looks at extrinsics near it.
  static Result<std::shared_ptr<const AlignmentScorer>> Create(const cv::Mat& image, const PointCloud& scan_lidar,
                                                               const PinholeCamera& camera, const ScoreOptions& options,
                                                               const Pose* crop_camera_from_lidar = nullptr);

  // Larger = better aligned (see above).
  double Score(const Pose& camera_from_lidar, ScoreDetails* details = nullptr) const;

  const ScoreOptions& options() const { return options_; }
  const PinholeCamera& camera() const { return camera_; }  // after image_scale
  size_t num_points() const { return scan_.size(); }
  const cv::Mat& gray() const { return gray_; }

 private:
  AlignmentScorer() = default;
  double EdgeScore(const cv::Mat& depth, int64_t* points) const;

  ScoreOptions options_;
  PinholeCamera camera_;
  PointCloud scan_;
  cv::Mat gray_;        // CV_8UC1, blurred
  cv::Mat edge_field_;  // CV_32FC1, spread gradient magnitude / its mean
  double intensity_min_ = 0, intensity_max_ = 1;
};

}  // namespace camloc::calib
