// Rotation from the structure of a Manhattan world (no learning, no map rendering).
//
// Parking garages are built along three orthogonal directions: vertical pillars and walls,
// beams, lane lines and wall-floor edges along two horizontal axes. An image edge that lies
// on a 3D line of direction a (an axis, in the world frame) points at that direction's
// vanishing point K * R_cw * a, so the camera's rotation can be read off the orientations
// of the image edges (the "Manhattan world" compass of Coughlan & Yuille, ICCV 1999). The
// estimate keeps its camera centre; only its rotation moves, within a few degrees of the
// guess (the symmetry of the axes makes a rotation by 90 degrees look the same).
//
// The image's straight edges are line segments (LSD, von Gioi et al., IPOL 2012). Score of
// a rotation: for every segment (midpoint m, direction u, both in normalised image
// coordinates) and every axis k, the image line through m towards vanishing point
// d_k = R_cw * a_k has unit normal n_k (from m × d_k); the segment counts
// exp(-(u·n_k)² / 2σ²) for its best axis (u·n_k is the sine of the angle between the
// segment and that line), weighted by its length to the power 1.5 (length_weight_exponent). The
// score is the weighted mean, in
// [0, 1]. Maximised by Nelder–Mead over a rotation vector in the camera frame, coarse
// (wide σ) to fine.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "core/localize/localizer.h"

namespace camloc::localize {

struct ManhattanOptions {
  // The world's axes: z, and x and y turned by this angle about z (radians). 0 for
  // camloc's synthetic garages; map::EstimateManhattanAxes (core/map/manhattan_axes.h)
  // finds it from a map.
  double axes_yaw_rad = 0;
  // Segments are found at this width (pixels; the image is shrunk by an integer factor so
  // as not to exceed it, and LSD's own scaling, lsd_scales, is then left out). 0 = the camera's own
  // size.
  int max_width = 0;
  // LSD runs at each of these scales at the camera's size, and every segment found counts.
  // Its Gaussian subsampling, sigma 0.6 / scale, smooths the image noise before the
  // gradients are taken, so that the noise of darker images stays out of the segments
  // (OpenCV's default is 0.8; docs/accuracy.md "LSD's smoothing in the Manhattan stage"). With the
  // segments refitted (refine_sigma_px) the scales 0.5 and 0.6 did best (docs/accuracy.md "LSD's
  // half-pixel shift and sub-pixel segments"; before, 0.6 and 0.8: "Both LSD scales again").
  // Not used when max_width shrinks the image (then LSD runs once at scale 1).
  std::vector<double> lsd_scales{0.5, 0.6};
  // Segments shorter than this (pixels of the camera image) are left out: their direction
  // is too uncertain.
  double min_length_px = 15;
  // A segment weighs its length to this power in the score (a longer segment's direction is
  // surer; 1.5 was chosen on frames 20-49 of the seed-3 garages and the demo garage: docs/accuracy.md
  // "The Manhattan stage").
  double length_weight_exponent = 1.5;
  // A segment's direction is trusted to within this many pixels over its length: at a level
  // of tolerance sigma its own tolerance is sqrt(sigma^2 + (segment_tolerance_px / length)^2)
  // radians, so at the fine levels a short segment, whose direction the image's noise turns
  // most, pulls the rotation less than a long one (0: sigma for every segment). 0.5 was
  // chosen on frames 20-49 of the seed-3 garages: docs/accuracy.md "Each segment's own tolerance".
  double segment_tolerance_px = 0.5;
  // Each segment's line refitted to the image's edge at sub-pixel precision (0 = LSD's line
  // as it is): along the segment, every pixel, the edge's position across it is the peak of
  // the gradient across it (the image smoothed by a Gaussian of this sigma, pixels; peak
  // within 1.5 px of LSD's line, parabola through the three samples about it), and the line
  // is the gradient-weighted total least-squares fit of those positions (RefineSegment).
  // 0.7 was chosen on the tuning frames (docs/accuracy.md "LSD's half-pixel shift and sub-pixel
  // segments"). Not done for a camera with lens distortion (its straight 3-D lines are
  // curves in the image).
  double refine_sigma_px = 0.7;
  int min_segments = 10;  // fewer: the guess is returned unchanged (nothing to measure)
  // Angular tolerance of the score, degrees, one entry per coarse-to-fine level (the first,
  // 4 degrees, for the wide search below; WithNarrowSearch() gives {2, 0.5}).
  std::vector<double> sigma_deg{4.0, 2.0, 0.5};
  double step_deg = 1.0;              // first level's simplex step; later levels a third
  int max_evaluations_per_level = 120;
  // No turn larger than this (degrees, from the guess) is searched: the axes repeat every
  // 90 degrees, and an image with few lines can be fitted by a wrong turn. The learned
  // stages leave a few frames 2-6 degrees off, which the wide search brings back; it used to
  // turn some frames of dark, noisy images the wrong way, and since each segment has its own
  // tolerance and LSD runs at two scales it gains on the garages never seen too (docs/accuracy.md "A
  // wider Manhattan search", "The wider search again"). WithNarrowSearch(): 1.5 degrees.
  double max_correction_deg = 6;
  // When max_correction_deg is larger than this, a second search runs within this smaller
  // turn (0: none), from the same guess, and at each level the end with the higher score
  // is kept: a search is local, and the wide one can settle on a lower maximum than the
  // narrow one finds.
  double narrow_correction_deg = 1.5;
  // With both searches, an end turned beyond narrow_correction_deg must score higher by
  // this fraction per degree beyond it to be kept (0: the higher score wins). 0.02 was
  // chosen on the tuning frames: docs/accuracy.md "A wider Manhattan search".
  double wide_turn_penalty = 0.02;

  Status Check() const;
  // The options of level `level` alone (0-based, < sigma_deg.size()): its σ and its simplex
  // step (step_deg / 3^level), so that a viewer can run the levels one at a time.
  ManhattanOptions Level(int level) const;
  // These options with the wider search of docs/accuracy.md "A wider Manhattan search" (the default):
  // turns up to 6 degrees, a sigma = 4 degree level first ({4, 2, 0.5}); the narrow search
  // and the penalty as set. camloc-cli localize --manhattan-max-correction 6
  // --manhattan-sigma 4 2 0.5; the GUI's "up to 6°".
  ManhattanOptions WithWideSearch() const;
  // These options with the narrow search alone (the default until "The wider search
  // again"): turns up to 1.5 degrees, levels {2, 0.5}. camloc-cli localize
  // --manhattan-max-correction 1.5 --manhattan-sigma 2 0.5; the GUI's "up to 6°" unticked.
  ManhattanOptions WithNarrowSearch() const;
};

// One straight edge: its midpoint (x, y, 1) and unit direction in normalised image
// coordinates, and its length in pixels (its weight).
struct ManhattanSegment {
  Eigen::Vector3d midpoint;
  Eigen::Vector2d direction;
  double length_px = 0;
};

// What OpenCV's LSD at `lsd_scale` (< 1: it shrinks the image first) leaves out of its end
// points, pixels in x and in y: 0.5 (1 / lsd_scale - 1), 0 at 1. ExtractManhattanSegments adds it.
double LsdScaleShiftPx(double lsd_scale);

// The edge along segment (x0, y0, x1, y1) (pixel centres at integers) refitted in
// `gx`, `gy` (CV_32FC1 gradients of the smoothed image): ManhattanOptions::refine_sigma_px.
// Returns false, leaving `segment` as it was, where it is shorter than 2 px, where fewer than
// half of its pixels find an edge of its polarity within 1.5 px, or where the fitted line
// turns more than 5 degrees from it (another edge).
bool RefineSegment(const cv::Mat& gx, const cv::Mat& gy, cv::Vec4f* segment);
// Every segment refitted in `grey` (8-bit, one channel) smoothed by a Gaussian of sigma_px:
// the gradients (Sobel, 3x3) and RefineSegment. Returns how many were refitted.
int RefineSegments(const cv::Mat& grey, double sigma_px, std::vector<cv::Vec4f>* segments);

// The line segments of an image (8-bit grey or BGR, the camera's size) at least
// options.min_length_px long. Lens distortion is undone at the segments' end points.
std::vector<ManhattanSegment> ExtractManhattanSegments(const cv::Mat& image, const PinholeCamera& camera,
                                                       const ManhattanOptions& options);

// Score in [0, 1] (higher is better) of a camera rotation R_cw (camera_from_world); 0
// without segments.
double ManhattanScore(const std::vector<ManhattanSegment>& segments, const Eigen::Matrix3d& camera_from_world,
                      double axes_yaw_rad, double sigma_deg,
                      double length_weight_exponent = ManhattanOptions{}.length_weight_exponent,
                      double segment_tolerance_px = ManhattanOptions{}.segment_tolerance_px);

class ManhattanLocalizer : public Localizer {
 public:
  explicit ManhattanLocalizer(const ManhattanOptions& options = {});  // precondition: Check()

  // One trace iteration per level (candidates: the level's start and its best, with their
  // ManhattanScore at the level's σ). The result has no value (kNoValue): the score is not
  // comparable across images, and in a chain the value of the stage before stays.
  Result<LocalizationResult> Localize(const Frame& frame, const Pose& initial,
                                      Progress* progress = nullptr) const override;
  std::string name() const override { return "manhattan"; }
  const ManhattanOptions& options() const { return options_; }

 private:
  ManhattanOptions options_;
};

}  // namespace camloc::localize
