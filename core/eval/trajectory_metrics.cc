#include "core/eval/trajectory_metrics.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/base/enum_names.h"

namespace camloc::eval {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// First index of the minimum of |shifted[k] - t| (numpy.argmin of the evo diffs), for
// non-decreasing `shifted`. g(k) = fl(shifted[k] - t) is non-decreasing in k because
// rounding is monotone, so |g| falls then rises and the minimum lies at the sign change.
size_t ArgminSorted(const std::vector<double>& shifted, double t) {
  const auto first_non_negative = std::partition_point(
      shifted.begin(), shifted.end(), [t](double s) { return s - t < 0; });
  const size_t j = static_cast<size_t>(first_non_negative - shifted.begin());
  const size_t n = shifted.size();
  if (j == 0) return 0;  // all at or after t: the first has the least difference
  // Left side: the largest negative g is at j-1; among equal values take the first.
  const double g_left = shifted[j - 1] - t;
  const size_t left = static_cast<size_t>(
      std::partition_point(shifted.begin(), shifted.begin() + j,
                           [t, g_left](double s) { return s - t < g_left; }) -
      shifted.begin());
  if (j == n) return left;
  const double d_left = std::abs(g_left);
  const double d_right = std::abs(shifted[j] - t);
  return d_left <= d_right ? left : j;  // ties: the lower index, as numpy.argmin
}

size_t ArgminLinear(const std::vector<double>& shifted, double t) {
  size_t best = 0;
  double best_d = std::abs(shifted[0] - t);
  for (size_t k = 1; k < shifted.size(); ++k) {
    const double d = std::abs(shifted[k] - t);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

Status CheckStamps(const Trajectory& t, const char* name) {
  if (t.stamps.size() != t.poses.size())
    return Status::Error(std::string(name) + " trajectory has " + std::to_string(t.stamps.size()) +
                         " timestamps for " + std::to_string(t.poses.size()) + " poses");
  for (size_t i = 0; i < t.stamps.size(); ++i)
    if (!std::isfinite(t.stamps[i]))
      return Status::Error(std::string(name) + " trajectory: timestamp of pose " + std::to_string(i) +
                           " is not finite");
  return Status::Ok();
}

double FrobeniusFromIdentity(const Eigen::Matrix4d& E) {
  return (E - Eigen::Matrix4d::Identity()).norm();
}

double RelationError(const Pose& E, PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslation:
    case PoseRelation::kPointDistance:
      return E.translation().norm();
    case PoseRelation::kRotationDeg:
      return RadToDeg(RotationAngle(E.rotation()));
    case PoseRelation::kRotationRad:
      return RotationAngle(E.rotation());
    case PoseRelation::kRotationPart:
      return (E.RotationMatrix() - Eigen::Matrix3d::Identity()).norm();
    case PoseRelation::kFull:
      return FrobeniusFromIdentity(E.Matrix());
  }
  return 0;
}

std::string RelationTitle(PoseRelation r) {
  switch (r) {
    case PoseRelation::kTranslation: return "translation part (m)";
    case PoseRelation::kRotationDeg: return "rotation angle in degrees (deg)";
    case PoseRelation::kRotationRad: return "rotation angle in radians (rad)";
    case PoseRelation::kRotationPart: return "rotation part (unit-less)";
    case PoseRelation::kFull: return "full transformation (unit-less)";
    case PoseRelation::kPointDistance: return "point distance (m)";
  }
  return "";
}

std::string AlignmentTitle(Alignment a, int n_to_align) {
  std::string s;
  switch (a) {
    case Alignment::kNone: return "not aligned";
    case Alignment::kSE3: s = "with SE(3) Umeyama alignment"; break;
    case Alignment::kSim3: s = "with Sim(3) Umeyama alignment"; break;
    case Alignment::kOrigin: return "with origin alignment";
  }
  if (n_to_align != -1) s += " (aligned poses: " + std::to_string(n_to_align) + ")";
  return s;
}

struct Prepared {
  Association association;
  std::vector<Pose> ref, est;
  std::vector<double> est_stamps;
  Similarity transform;
};

Result<Prepared> Prepare(const Trajectory& ref, const Trajectory& est, const MetricOptions& options) {
  CAMLOC_RETURN_IF_ERROR(options.Check());
  auto association = Associate(ref, est, options.t_max_diff_s, options.t_offset_s);
  if (!association.ok()) return association.status();
  Prepared p;
  p.association = std::move(*association);
  for (size_t k = 0; k < p.association.size(); ++k) {
    p.ref.push_back(ref.poses[p.association.ref_ids[k]]);
    p.est.push_back(est.poses[p.association.est_ids[k]]);
    p.est_stamps.push_back(est.has_stamps && est.stamps.size() == est.poses.size()
                               ? est.stamps[p.association.est_ids[k]]
                               : static_cast<double>(p.association.est_ids[k]));
  }
  auto aligned = AlignPoses(p.ref, p.est, options.alignment, options.n_to_align, &p.transform);
  if (!aligned.ok()) return aligned.status();
  p.est = std::move(*aligned);
  return p;
}

}  // namespace

// --- association --------------------------------------------------------------------------

std::pair<std::vector<size_t>, std::vector<size_t>> MatchingTimeIndices(
    const std::vector<double>& stamps_1, const std::vector<double>& stamps_2, double max_diff,
    double offset_2) {
  std::pair<std::vector<size_t>, std::vector<size_t>> out;
  if (stamps_2.empty()) return out;
  std::vector<double> shifted(stamps_2.size());
  for (size_t k = 0; k < stamps_2.size(); ++k) shifted[k] = stamps_2[k] + offset_2;
  const bool sorted = std::is_sorted(shifted.begin(), shifted.end());
  for (size_t i = 0; i < stamps_1.size(); ++i) {
    const double t = stamps_1[i];
    const size_t k = sorted ? ArgminSorted(shifted, t) : ArgminLinear(shifted, t);
    if (std::abs(shifted[k] - t) <= max_diff) {
      out.first.push_back(i);
      out.second.push_back(k);
    }
  }
  return out;
}

Result<Association> Associate(const Trajectory& ref, const Trajectory& est, double t_max_diff_s,
                              double t_offset_s) {
  if (ref.empty()) return Result<Association>::Error("reference trajectory is empty");
  if (est.empty()) return Result<Association>::Error("estimated trajectory is empty");
  Association a;
  if (!ref.has_stamps || !est.has_stamps) {
    // evo pairs PosePath3D objects (KITTI files) by index and needs equal counts.
    if (ref.size() != est.size()) {
      return Result<Association>::Error(
          "without timestamps (" + std::string(!ref.has_stamps ? "reference" : "estimate") +
          ") poses are paired by index, which needs equal counts, but the reference has " +
          std::to_string(ref.size()) + " poses and the estimate " + std::to_string(est.size()) +
          " (give KITTI poses a times file to associate by time)");
    }
    a.by_index = true;
    a.max_pairs = ref.size();
    for (size_t i = 0; i < ref.size(); ++i) {
      a.ref_ids.push_back(i);
      a.est_ids.push_back(i);
    }
    return a;
  }
  CAMLOC_RETURN_IF_ERROR(CheckStamps(ref, "reference"));
  CAMLOC_RETURN_IF_ERROR(CheckStamps(est, "estimated"));
  if (!(t_max_diff_s >= 0))
    return Result<Association>::Error("t_max_diff must be >= 0 s, got " + Num(t_max_diff_s));
  // evo: the shorter one is matched against the longer one; equal counts: est against ref.
  const bool est_longer = est.stamps.size() > ref.stamps.size();
  a.max_pairs = std::min(ref.size(), est.size());
  if (est_longer) {
    auto [ids_ref, ids_est] = MatchingTimeIndices(ref.stamps, est.stamps, t_max_diff_s, t_offset_s);
    a.ref_ids = std::move(ids_ref);
    a.est_ids = std::move(ids_est);
  } else {
    auto [ids_est, ids_ref] = MatchingTimeIndices(est.stamps, ref.stamps, t_max_diff_s, -t_offset_s);
    a.ref_ids = std::move(ids_ref);
    a.est_ids = std::move(ids_est);
  }
  if (a.size() == 0) {
    std::ostringstream s;
    s.precision(17);
    s << "found no matching timestamps between the reference [" << ref.stamps.front() << ", "
      << ref.stamps.back() << "] s and the estimate [" << est.stamps.front() << ", " << est.stamps.back()
      << "] s with max. time diff " << t_max_diff_s << " s and time offset " << t_offset_s << " s";
    return Result<Association>::Error(s.str());
  }
  return a;
}

// --- alignment ----------------------------------------------------------------------------

constexpr EnumName<Alignment> kAlignmentNames[] = {
    {Alignment::kNone, "none"}, {Alignment::kSE3, "se3"}, {Alignment::kSim3, "sim3"}, {Alignment::kOrigin, "origin"}};

std::string ToString(Alignment a) { return NameOf(kAlignmentNames, a); }

Result<Alignment> ParseAlignment(const std::string& name) { return ParseName(kAlignmentNames, name, "alignment"); }

Eigen::Matrix4d Similarity::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Result<Similarity> UmeyamaAlignment(const std::vector<Eigen::Vector3d>& x,
                                    const std::vector<Eigen::Vector3d>& y, bool with_scale) {
  CAMLOC_CHECK(x.size() == y.size(), "Umeyama alignment of ", x.size(), " and ", y.size(), " points");
  const size_t n = x.size();
  if (n == 0) return Result<Similarity>::Error("Umeyama alignment needs at least one point pair");
  const double inv_n = 1.0 / static_cast<double>(n);
  // Means, eqs. 34 and 35.
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_y = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    mean_x += x[i];
    mean_y += y[i];
  }
  mean_x *= inv_n;
  mean_y *= inv_n;
  // Variance, eq. 36, and covariance, eq. 38.
  double sigma_x = 0;
  Eigen::Matrix3d outer_sum = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    sigma_x += (x[i] - mean_x).squaredNorm();
    outer_sum += (y[i] - mean_y) * (x[i] - mean_x).transpose();
  }
  sigma_x *= inv_n;
  const Eigen::Matrix3d cov_xy = inv_n * outer_sum;
  // SVD (between eqs. 38 and 39): cov = U diag(d) V^T.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < 3; ++i) rank += d[i] > std::numeric_limits<double>::epsilon();
  if (rank < 2) {
    return Result<Similarity>::Error(
        "degenerate covariance rank, Umeyama alignment is not possible (" + std::to_string(n) +
        " positions that are all equal or collinear)");
  }
  // S, eq. 43: guard against a reflection.
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1;
  Similarity out;
  out.rotation = svd.matrixU() * S * svd.matrixV().transpose();  // eq. 40
  out.scale = with_scale ? (d.asDiagonal() * S).trace() / sigma_x : 1.0;  // eq. 42
  out.translation = mean_y - out.scale * out.rotation * mean_x;  // eq. 41
  return out;
}

std::vector<Pose> ApplySimilarity(const Similarity& s, const std::vector<Pose>& poses) {
  std::vector<Pose> out;
  out.reserve(poses.size());
  for (const Pose& p : poses)
    out.emplace_back(Eigen::Matrix3d(s.rotation * p.RotationMatrix()),
                     Eigen::Vector3d(s.scale * (s.rotation * p.translation()) + s.translation));
  return out;
}

Result<std::vector<Pose>> AlignPoses(const std::vector<Pose>& ref, const std::vector<Pose>& est,
                                     Alignment alignment, int n_to_align, Similarity* transform) {
  CAMLOC_CHECK(ref.size() == est.size(), "alignment of ", est.size(), " poses to ", ref.size());
  Similarity s;
  switch (alignment) {
    case Alignment::kNone:
      break;
    case Alignment::kSE3:
    case Alignment::kSim3: {
      size_t n = est.size();
      if (n_to_align >= 0) n = std::min(n, static_cast<size_t>(n_to_align));
      std::vector<Eigen::Vector3d> x, y;
      for (size_t i = 0; i < n; ++i) {
        x.push_back(est[i].translation());
        y.push_back(ref[i].translation());
      }
      auto u = UmeyamaAlignment(x, y, alignment == Alignment::kSim3);
      if (!u.ok()) return u.status();
      s = *u;
      break;
    }
    case Alignment::kOrigin: {
      if (est.empty()) return Result<std::vector<Pose>>::Error("can't align an empty trajectory");
      // evo: to_ref_origin = ref_0 * est_0^-1, applied on the left of every pose.
      const Pose t = ref.front() * est.front().Inverse();
      s.rotation = t.RotationMatrix();
      s.translation = t.translation();
      break;
    }
  }
  if (transform) *transform = s;
  if (alignment == Alignment::kNone) return est;
  if (alignment == Alignment::kOrigin) {
    const Pose t(Eigen::Matrix3d(s.rotation), s.translation);
    std::vector<Pose> out;
    for (const Pose& p : est) out.push_back(t * p);
    return out;
  }
  return ApplySimilarity(s, est);
}

// --- relations and units ------------------------------------------------------------------

constexpr EnumName<PoseRelation> kRelationNames[] = {
    {PoseRelation::kTranslation, "trans"},   {PoseRelation::kRotationDeg, "rot-deg"},
    {PoseRelation::kRotationRad, "rot-rad"}, {PoseRelation::kRotationPart, "rot-part"},
    {PoseRelation::kFull, "full"},           {PoseRelation::kPointDistance, "point-distance"}};

std::string ToString(PoseRelation r) { return NameOf(kRelationNames, r); }

Result<PoseRelation> ParsePoseRelation(const std::string& name) {
  return ParseName(kRelationNames, name, "pose relation");
}

std::string UnitOf(PoseRelation r) {
  switch (r) {
    case PoseRelation::kTranslation:
    case PoseRelation::kPointDistance: return "m";
    case PoseRelation::kRotationDeg: return "deg";
    case PoseRelation::kRotationRad: return "rad";
    default: return "";
  }
}

constexpr EnumName<DeltaUnit> kDeltaUnitNames[] = {{DeltaUnit::kFrames, "frames"},
                                                   {DeltaUnit::kMetres, "m"},
                                                   {DeltaUnit::kFrames, "f"},
                                                   {DeltaUnit::kMetres, "metres"},
                                                   {DeltaUnit::kMetres, "meters"}};

std::string ToString(DeltaUnit u) { return NameOf(kDeltaUnitNames, u); }

Result<DeltaUnit> ParseDeltaUnit(const std::string& name) { return ParseName(kDeltaUnitNames, name, "delta unit"); }

Status MetricOptions::Check() const {
  if (!(t_max_diff_s >= 0)) return Status::Error("t_max_diff must be >= 0 s, got " + Num(t_max_diff_s));
  if (!std::isfinite(t_offset_s)) return Status::Error("t_offset must be finite");
  if (n_to_align == 0 || n_to_align < -1)
    return Status::Error("n_to_align must be a positive count or -1 (all), got " + std::to_string(n_to_align));
  if (!(delta > 0) || !std::isfinite(delta)) return Status::Error("delta must be > 0, got " + Num(delta));
  if (delta_unit == DeltaUnit::kFrames && delta != std::floor(delta))
    return Status::Error("delta must be an integer for delta unit frames, got " + Num(delta));
  if (!(rel_delta_tol >= 0)) return Status::Error("rel_delta_tol must be >= 0, got " + Num(rel_delta_tol));
  return Status::Ok();
}

// --- pairs --------------------------------------------------------------------------------

Result<std::vector<std::pair<size_t, size_t>>> PairsByIndex(size_t num_poses, int delta, bool all_pairs) {
  using Pairs = std::vector<std::pair<size_t, size_t>>;
  if (delta < 1) return Result<Pairs>::Error("delta must be >= 1 frame, got " + std::to_string(delta));
  Pairs pairs;
  const size_t d = static_cast<size_t>(delta);
  if (all_pairs) {
    for (size_t i = 0; i + d < num_poses; ++i) pairs.emplace_back(i, i + d);
  } else {
    for (size_t i = 0; i + d < num_poses; i += d) pairs.emplace_back(i, i + d);
  }
  if (pairs.empty())
    return Result<Pairs>::Error("delta = " + std::to_string(delta) + " (frames) produced an empty index list among " +
                                std::to_string(num_poses) + " poses - try lower values");
  return pairs;
}

Result<std::vector<std::pair<size_t, size_t>>> PairsByPath(const std::vector<Pose>& poses, double delta_m,
                                                           double tol_m, bool all_pairs) {
  using Pairs = std::vector<std::pair<size_t, size_t>>;
  Pairs pairs;
  if (!poses.empty()) {
    if (all_pairs) {
      // evo: accumulated distances; for each i the later pose whose path from i is nearest
      // delta (first on ties), kept within tol.
      std::vector<double> dist(poses.size(), 0.0);
      for (size_t i = 1; i < poses.size(); ++i)
        dist[i] = dist[i - 1] + (poses[i - 1].translation() - poses[i].translation()).norm();
      for (size_t i = 0; i + 1 < dist.size(); ++i) {
        size_t best = i + 1;
        double best_d = std::abs((dist[i + 1] - dist[i]) - delta_m);
        for (size_t j = i + 2; j < dist.size(); ++j) {
          const double dd = std::abs((dist[j] - dist[i]) - delta_m);
          if (dd < best_d) {
            best_d = dd;
            best = j;
          }
        }
        if (best_d > tol_m) continue;
        pairs.emplace_back(i, best);
      }
    } else {
      // evo: indices at which the path travelled since the last kept index reaches delta;
      // consecutive kept indices form the pairs (the first kept index is not 0 in general).
      std::vector<size_t> ids;
      double current_path = 0.0;
      Eigen::Vector3d previous = poses.front().translation();
      for (size_t i = 0; i < poses.size(); ++i) {
        current_path += (poses[i].translation() - previous).norm();
        previous = poses[i].translation();
        if (current_path >= delta_m) {
          ids.push_back(i);
          current_path = 0.0;
        }
      }
      for (size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
    }
  }
  if (pairs.empty())
    return Result<Pairs>::Error("delta = " + Num(delta_m) + " (m) produced an empty index list among " +
                                std::to_string(poses.size()) +
                                " poses - try lower values or a less strict tolerance");
  return pairs;
}

// --- metrics ------------------------------------------------------------------------------

std::vector<double> ApeErrors(const std::vector<Pose>& ref, const std::vector<Pose>& est, PoseRelation relation) {
  CAMLOC_CHECK(ref.size() == est.size(), "APE of ", est.size(), " estimates and ", ref.size(), " references");
  std::vector<double> e;
  e.reserve(ref.size());
  for (size_t i = 0; i < ref.size(); ++i) {
    if (relation == PoseRelation::kTranslation || relation == PoseRelation::kPointDistance) {
      e.push_back((est[i].translation() - ref[i].translation()).norm());
    } else {
      e.push_back(RelationError(est[i].Inverse() * ref[i], relation));  // evo ape_base
    }
  }
  return e;
}

std::vector<double> RpeErrors(const std::vector<Pose>& ref, const std::vector<Pose>& est,
                              const std::vector<std::pair<size_t, size_t>>& pairs, PoseRelation relation) {
  CAMLOC_CHECK(ref.size() == est.size(), "RPE of ", est.size(), " estimates and ", ref.size(), " references");
  std::vector<double> e;
  e.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    CAMLOC_CHECK(i < ref.size() && j < ref.size(), "RPE pair (", i, ", ", j, ") out of range");
    if (relation == PoseRelation::kPointDistance) {
      const double dr = (ref[i].translation() - ref[j].translation()).norm();
      const double de = (est[i].translation() - est[j].translation()).norm();
      e.push_back(std::abs(dr - de));
      continue;
    }
    const Pose q_rel = ref[i].Inverse() * ref[j];
    const Pose p_rel = est[i].Inverse() * est[j];
    e.push_back(RelationError(q_rel.Inverse() * p_rel, relation));  // evo rpe_base
  }
  return e;
}

Result<MetricResult> ComputeApe(const Trajectory& ref, const Trajectory& est, const MetricOptions& options) {
  auto prepared = Prepare(ref, est, options);
  if (!prepared.ok()) return prepared.status();
  Prepared& p = *prepared;
  MetricResult r;
  r.title = "APE w.r.t. " + RelationTitle(options.relation) + ", " +
            AlignmentTitle(options.alignment, options.n_to_align);
  r.errors = ApeErrors(p.ref, p.est, options.relation);
  r.stats = ComputeStatistics(r.errors);
  r.stamps = p.est_stamps;
  r.association = std::move(p.association);
  r.alignment = p.transform;
  r.ref_poses = std::move(p.ref);
  r.est_poses = std::move(p.est);
  return r;
}

Result<MetricResult> ComputeRpe(const Trajectory& ref, const Trajectory& est, const MetricOptions& options) {
  auto prepared = Prepare(ref, est, options);
  if (!prepared.ok()) return prepared.status();
  Prepared& p = *prepared;
  const std::vector<Pose>& pair_source = options.pairs_from_reference ? p.ref : p.est;
  Result<std::vector<std::pair<size_t, size_t>>> pairs =
      options.delta_unit == DeltaUnit::kFrames
          ? PairsByIndex(pair_source.size(), static_cast<int>(options.delta), options.all_pairs)
          : PairsByPath(pair_source, options.delta, options.delta * options.rel_delta_tol, options.all_pairs);
  if (!pairs.ok()) return pairs.status();
  MetricResult r;
  r.title = "RPE w.r.t. " + RelationTitle(options.relation) + " for delta = " + Num(options.delta) + " (" +
            ToString(options.delta_unit) + ") using " + (options.all_pairs ? "all" : "consecutive") +
            " pairs, " + AlignmentTitle(options.alignment, options.n_to_align);
  r.pairs = std::move(*pairs);
  r.errors = RpeErrors(p.ref, p.est, r.pairs, options.relation);
  r.stats = ComputeStatistics(r.errors);
  for (const auto& ij : r.pairs) r.stamps.push_back(p.est_stamps[ij.second]);
  r.association = std::move(p.association);
  r.alignment = p.transform;
  r.ref_poses = std::move(p.ref);
  r.est_poses = std::move(p.est);
  return r;
}

}  // namespace camloc::eval
