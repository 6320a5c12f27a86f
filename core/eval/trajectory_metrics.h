// Trajectory metrics with evo's definitions (github.com/MichaelGrupp/evo), so that
// `camloc-cli eval` and `evo_ape` / `evo_rpe` give the same numbers on the same files.
// Each function names the evo source it follows; the README, "Evaluation", lists them.
//
// Poses are world_from_body (TUM / KITTI / EuRoC convention); "ref" is the ground truth,
// "est" the estimate, as evo's traj_ref and traj_est.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "core/base/status.h"
#include "core/eval/statistics.h"
#include "core/geometry/pose.h"
#include "core/geometry/trajectory.h"

namespace camloc::eval {

// ---------------------------------------------------------------------------------------
// Association (evo/core/sync.py).

// Pairs of indices into the reference and the estimate.
struct Association {
  std::vector<size_t> ref_ids;
  std::vector<size_t> est_ids;
  bool by_index = false;     // true when a trajectory had no timestamps (KITTI)
  size_t max_pairs = 0;      // evo's "max. possible matching timestamps": the shorter size
  size_t size() const { return ref_ids.size(); }
};

// evo's matching_time_indices: for each stamp of `stamps_1`, in order, the index of the
// nearest stamp of `stamps_2 + offset_2` (numpy.argmin: the first index on ties and among
// duplicates), kept when |difference| <= max_diff. A stamp of `stamps_2` may be used by
// several stamps of `stamps_1`. Returns (ids into stamps_1, ids into stamps_2).
std::pair<std::vector<size_t>, std::vector<size_t>> MatchingTimeIndices(
    const std::vector<double>& stamps_1, const std::vector<double>& stamps_2,
    double max_diff = 0.01, double offset_2 = 0.0);

// evo's associate_trajectories(traj_ref, traj_est, max_diff, offset_2): the trajectory
// with fewer stamps (the estimate when both have as many) has each of its stamps matched
// to the nearest stamp of the other; `t_offset_s` is added to the estimate's stamps.
// Without timestamps on either side (KITTI) the poses are paired by index, as evo does for
// PosePath3D, which needs equal counts. Fails with a message when nothing matches, the
// counts differ without timestamps, or a stamp is not finite.
Result<Association> Associate(const Trajectory& ref, const Trajectory& est,
                              double t_max_diff_s = 0.01, double t_offset_s = 0.0);

// ---------------------------------------------------------------------------------------
// Alignment (evo/core/geometry.py umeyama_alignment, evo/core/trajectory.py align and
// align_origin).

enum class Alignment {
  kNone,    // compare as they are
  kSE3,     // evo -a: Umeyama on positions, rotation + translation
  kSim3,    // evo -a -s: Umeyama with scale
  kOrigin,  // evo --align_origin: est is moved so that its first pose equals ref's first
};
std::string ToString(Alignment a);  // "none", "se3", "sim3", "origin"
Result<Alignment> ParseAlignment(const std::string& name);

// A similarity transform p' = scale * rotation * p + translation (metres).
struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Matrix4d Matrix() const;  // [s R | t; 0 0 0 1], evo's lie.sim3
};

// Umeyama's least-squares y ~ c R x + t (Umeyama 1991, eqs. 34-43), line by line as evo
// computes it: covariance of y against x, its SVD, the reflection guard, scale = trace(D S)
// / variance(x) when `with_scale`, else 1. Fails when the points are degenerate (fewer
// than 2 singular values above machine epsilon: fewer than 3 distinct collinear points).
// Precondition: x.size() == y.size().
Result<Similarity> UmeyamaAlignment(const std::vector<Eigen::Vector3d>& x,
                                    const std::vector<Eigen::Vector3d>& y, bool with_scale);

// Applies a similarity to poses as evo does (scale the positions, then left-multiply the
// rigid part): R_i' = R R_i, t_i' = s R t_i + t.
std::vector<Pose> ApplySimilarity(const Similarity& s, const std::vector<Pose>& poses);

// Aligns `est` to `ref` (paired poses). `n_to_align` > 0 uses only the first n pairs for
// Umeyama (evo --n_to_align); -1 uses all. Writes the transform used to `*transform`
// (identity for kNone).
Result<std::vector<Pose>> AlignPoses(const std::vector<Pose>& ref, const std::vector<Pose>& est,
                                     Alignment alignment, int n_to_align = -1,
                                     Similarity* transform = nullptr);

// ---------------------------------------------------------------------------------------
// APE and RPE (evo/core/metrics.py, evo/core/filters.py).

enum class PoseRelation {
  kTranslation,     // evo "trans_part": |t_E| (m)
  kRotationDeg,     // evo "angle_deg": angle of R_E (deg)
  kRotationRad,     // evo "angle_rad": angle of R_E (rad)
  kRotationPart,    // evo "rot_part": ||R_E - I||_F (unitless)
  kFull,            // evo "full": ||E - I||_F of the 4x4 matrix (unitless)
  kPointDistance,   // evo "point_distance": APE as trans; RPE | |dp_ref| - |dp_est| | (m)
};
std::string ToString(PoseRelation r);  // "trans", "rot-deg", "rot-rad", "rot-part", "full", "point-distance"
Result<PoseRelation> ParsePoseRelation(const std::string& name);
std::string UnitOf(PoseRelation r);  // "m", "deg", "rad", ""

enum class DeltaUnit { kFrames, kMetres };
std::string ToString(DeltaUnit u);  // "frames", "m"
Result<DeltaUnit> ParseDeltaUnit(const std::string& name);

struct MetricOptions {
  PoseRelation relation = PoseRelation::kTranslation;
  Alignment alignment = Alignment::kNone;
  int n_to_align = -1;        // poses used for Umeyama, from the start; -1 = all
  double t_max_diff_s = 0.01; // association tolerance (evo --t_max_diff)
  double t_offset_s = 0.0;    // added to the estimate's stamps (evo --t_offset)
  // RPE only:
  double delta = 1.0;         // pair spacing, in delta_unit (integer for frames)
  DeltaUnit delta_unit = DeltaUnit::kFrames;
  double rel_delta_tol = 0.1; // all_pairs with metres: accepted |path - delta| / delta
  bool all_pairs = false;     // evo --all_pairs
  bool pairs_from_reference = false;  // evo --pairs_from_reference
  Status Check() const;
};

struct MetricResult {
  std::string title;               // "APE w.r.t. translation part (m), with SE(3) Umeyama alignment"
  Statistics stats;                // of `errors`; p95 is filled as well (not an evo statistic)
  std::vector<double> errors;      // one per pose pair (APE) or relative pair (RPE)
  std::vector<double> stamps;      // est stamps of the values (APE: each pose; RPE: the pair's second)
  Association association;
  std::vector<std::pair<size_t, size_t>> pairs;  // RPE: (i, j) into the associated poses
  Similarity alignment;            // transform applied to the estimate
  std::vector<Pose> ref_poses;     // associated reference poses
  std::vector<Pose> est_poses;     // associated, aligned estimated poses
};

// Associate, align, then the per-pair APE errors of evo's APE.process_data:
// translation: |p_est - p_ref|; otherwise E = est^-1 * ref (evo's ape_base).
Result<MetricResult> ComputeApe(const Trajectory& ref, const Trajectory& est, const MetricOptions& options);

// Associate, align, then evo's RPE.process_data: pairs (i, j) from the (aligned)
// estimate (or the reference with pairs_from_reference), and for each
// E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) with Q the reference and P the estimate.
Result<MetricResult> ComputeRpe(const Trajectory& ref, const Trajectory& est, const MetricOptions& options);

// Pair selection of evo/core/filters.py. Fail when no pair results.
Result<std::vector<std::pair<size_t, size_t>>> PairsByIndex(size_t num_poses, int delta, bool all_pairs);
Result<std::vector<std::pair<size_t, size_t>>> PairsByPath(const std::vector<Pose>& poses, double delta_m,
                                                           double tol_m, bool all_pairs);

// APE / RPE errors of already paired poses (no association, no alignment).
std::vector<double> ApeErrors(const std::vector<Pose>& ref, const std::vector<Pose>& est, PoseRelation relation);
std::vector<double> RpeErrors(const std::vector<Pose>& ref, const std::vector<Pose>& est,
                              const std::vector<std::pair<size_t, size_t>>& pairs, PoseRelation relation);

}  // namespace camloc::eval
