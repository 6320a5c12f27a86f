// Cost landscapes around an extrinsic and automatic refinement by maximising the alignment
// score (alignment_score.h) with Nelder–Mead (localize/nelder_mead.h). Offsets are
// camera-frame corrections (extrinsic_editor.h): metres for x, y, z, degrees for roll,
// pitch, yaw.
#pragma once

#include <random>
#include <vector>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/calib/alignment_score.h"
#include "core/calib/extrinsic_editor.h"
#include "core/geometry/pose.h"

namespace camloc::calib {

struct Sweep1D {
  Axis axis = Axis::kX;
  std::vector<double> offsets;  // metres or degrees, increasing, 0 = the centre
  std::vector<double> scores;
  size_t best = 0;              // index of the highest score
};

struct Sweep2D {
  Axis axis_a = Axis::kX, axis_b = Axis::kY;
  std::vector<double> offsets_a, offsets_b;
  cv::Mat scores;  // CV_64FC1, rows = offsets_b, cols = offsets_a
};

// Scores `steps` (>= 2) evenly spaced offsets in [-half_range, +half_range] along `axis`
// around `center`. Progress counts poses; a cancel returns an error "cancelled".
Result<Sweep1D> SweepAxis(const AlignmentScorer& scorer, const Pose& center_camera_from_lidar, Axis axis,
                          double half_range, int steps, Progress* progress = nullptr, int threads = 0);
Result<Sweep2D> SweepAxes(const AlignmentScorer& scorer, const Pose& center_camera_from_lidar, Axis axis_a,
                          double half_range_a, Axis axis_b, double half_range_b, int steps,
                          Progress* progress = nullptr, int threads = 0);

struct RefineOptions {
  int max_evaluations = 400;     // per stage
  double step_trans_m = 0.05;    // initial simplex size
  double step_rot_deg = 1.0;
  bool refine_translation = true;  // false: rotation only (3 unknowns)
  // Before the 6-DoF search, a rotation-only search (the rotation is what a single scan
  // constrains best; translation errors of centimetres move distant points little).
  bool rotation_first = true;
  // Nelder-Mead is restarted from its best point with a fresh simplex of half the size
  // this many times (a collapsed simplex stalls on the score's small plateaus).
  int restarts = 2;
  // Trust region: candidates farther than this from the starting extrinsic score -inf. A
  // single scan's score can peak far from the truth; this keeps a refinement local.
  double max_change_trans_m = 0.25;
  double max_change_rot_deg = 4.0;
  // Coarse-to-fine: before the full-resolution stage, a stage on an image scaled by
  // coarse_scale with coarse_blur_px blur (0 = no coarse stage). Needs the image: set by
  // RefineExtrinsic's image overload.
  double coarse_scale = 0.0;
  double coarse_blur_px = 2.0;
  Status Check() const;
};

struct RefineResult {
  Pose initial, refined;       // camera_from_lidar
  double score_before = 0, score_after = 0;
  Correction change;           // refined = ApplyCorrection(initial, change)
  ExtrinsicError change_size;  // its size
  int evaluations = 0;
  bool converged = false;
  bool cancelled = false;
  double seconds = 0;
};

// Maximises scorer.Score from `initial`. Progress counts evaluations; a cancel returns the
// best so far with cancelled = true.
RefineResult RefineExtrinsic(const AlignmentScorer& scorer, const Pose& initial_camera_from_lidar,
                             const RefineOptions& options, Progress* progress = nullptr);
// Coarse-to-fine: builds a coarse scorer from the same inputs (image scaled by
// options.coarse_scale), refines with it, then with the full-resolution `score` options.
Result<RefineResult> RefineExtrinsic(const cv::Mat& image, const PointCloud& scan_lidar, const PinholeCamera& camera,
                                     const ScoreOptions& score, const Pose& initial_camera_from_lidar,
                                     const RefineOptions& options, Progress* progress = nullptr);

// A perturbation of known size for experiments: the translation keeps its length and the
// rotation its angle (deg), in a direction drawn from `rng` (uniform on the sphere).
Correction RandomCorrection(double trans_m, double rot_deg, std::mt19937_64& rng);

}  // namespace camloc::calib
