#include "core/map/manhattan_axes.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "core/base/mix64.h"
#include "core/map/grid_key.h"

namespace camloc::map {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// a wrapped into [-pi/4, pi/4): the axes repeat every 90 degrees.
double WrapQuarter(double a) {
  const double q = M_PI / 2;
  a = std::fmod(a + M_PI / 4, q);
  if (a < 0) a += q;
  return a - M_PI / 4;
}

struct Patch {
  Eigen::Vector3d normal;
  double weight;
};

std::string Percent(double share) {
  std::ostringstream s;
  s.precision(3);
  s << 100 * share << " %";
  return s.str();
}

}  // namespace

Status ManhattanAxesOptions::Check() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(patch_m)) return Status::Error("Manhattan axes: patch_m must be > 0");
  if (min_patch_points < 3) return Status::Error("Manhattan axes: min_patch_points must be >= 3");
  if (!positive(max_flatness) || max_flatness >= 1) return Status::Error("Manhattan axes: max_flatness must be in (0, 1)");
  if (!positive(min_spread) || min_spread > 1) return Status::Error("Manhattan axes: min_spread must be in (0, 1]");
  if (!(max_outlier_share >= 0 && max_outlier_share < 1))
    return Status::Error("Manhattan axes: max_outlier_share must be in [0, 1)");
  if (!positive(class_tolerance_deg) || class_tolerance_deg >= 45)
    return Status::Error("Manhattan axes: class_tolerance_deg must be in (0, 45)");
  if (!positive(inlier_deg) || inlier_deg > 45) return Status::Error("Manhattan axes: inlier_deg must be in (0, 45]");
  if (min_wall_patches < 1) return Status::Error("Manhattan axes: min_wall_patches must be >= 1");
  if (!(min_inlier_share >= 0 && min_inlier_share <= 1))
    return Status::Error("Manhattan axes: min_inlier_share must be in [0, 1]");
  if (!positive(max_tilt_deg)) return Status::Error("Manhattan axes: max_tilt_deg must be > 0");
  return Status::Ok();
}

Result<ManhattanAxes> EstimateManhattanAxes(const PointCloud& full_map, const ManhattanAxesOptions& options) {
  CAMLOC_RETURN_IF_ERROR(options.Check());
  if (full_map.empty()) return Result<ManhattanAxes>::Error("the map holds no points");
  PointCloud thinned;
  if (options.max_points > 0 && full_map.size() > options.max_points) {
    // Point i is kept when a hash of i falls below the wanted share (a stride would pick
    // single lasers out of a scan's interleaved order).
    const double share = static_cast<double>(options.max_points) / static_cast<double>(full_map.size());
    const uint64_t below = static_cast<uint64_t>(share * 18446744073709551615.0);
    thinned.xyz.reserve(options.max_points + options.max_points / 16);
    for (size_t i = 0; i < full_map.size(); ++i)
      if (Mix64(i) < below) thinned.xyz.push_back(full_map.xyz[i]);
    if (thinned.empty())
      return Result<ManhattanAxes>::Error("thinning the map to max_points (" + std::to_string(options.max_points) +
                                          ") kept no point");
  }
  const PointCloud& map = thinned.empty() ? full_map : thinned;
  // Patches are balls, weighted by their number of points. (Taking a patch as the points
  // inside a cube, or thinning the map by cubic voxels first, would select noisy points by
  // where they sit against the cube's faces, which turns a plane's fitted normal towards the
  // grid's axes by a few tenths of a degree; a ball has no preferred direction.)
  // Patch seeds: the centroids of the points in cubic cells of edge patch_m; a patch is
  // every point within patch_m / 2 of its seed (found in the seed's cell and its 26
  // neighbours).
  auto grid = internal::MakeGrid(map, options.patch_m, "Manhattan axes");
  if (!grid.ok()) return grid.status();
  std::vector<uint64_t> keys = internal::CellKeys(map, *grid);
  std::vector<uint32_t> order;
  internal::RadixSort(&keys, &order);
  const size_t n = static_cast<size_t>(grid->finite_points);
  std::unordered_map<uint64_t, std::pair<size_t, size_t>> cells;  // key -> [begin, end) in order
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && keys[j] == keys[i]) ++j;
    cells.emplace(keys[i], std::make_pair(i, j));
    i = j;
  }

  std::vector<Patch> walls, floors;
  std::vector<Eigen::Vector3d> ball;
  std::vector<double> distance, sorted;
  const double radius2 = 0.25 * options.patch_m * options.patch_m;
  const double wall_max_z = std::sin(options.class_tolerance_deg * kDegToRad);
  const double floor_min_z = std::cos(options.class_tolerance_deg * kDegToRad);
  for (size_t i = 0; i < n;) {
    const size_t begin = i;
    while (i < n && keys[i] == keys[begin]) ++i;
    if (i - begin < static_cast<size_t>(options.min_patch_points)) continue;
    Eigen::Vector3d seed = Eigen::Vector3d::Zero();
    for (size_t k = begin; k < i; ++k) seed += map.xyz[order[k]].cast<double>();
    seed /= static_cast<double>(i - begin);
    uint32_t cx, cy, cz;
    internal::UnpackKey(keys[begin], &cx, &cy, &cz);
    ball.clear();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const int64_t x = int64_t{cx} + dx, y = int64_t{cy} + dy, z = int64_t{cz} + dz;
          if (x < 0 || y < 0 || z < 0 || x >= grid->cells.x() || y >= grid->cells.y() || z >= grid->cells.z()) continue;
          const auto it = cells.find(internal::PackKey(static_cast<uint64_t>(x), static_cast<uint64_t>(y),
                                                       static_cast<uint64_t>(z)));
          if (it == cells.end()) continue;
          for (size_t k = it->second.first; k < it->second.second; ++k) {
            const Eigen::Vector3d p = map.xyz[order[k]].cast<double>();
            if ((p - seed).squaredNorm() <= radius2) ball.push_back(p);
          }
        }
    const size_t count = ball.size();
    if (count < static_cast<size_t>(options.min_patch_points)) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : ball) mean += p;
    mean /= static_cast<double>(count);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : ball) cov += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
    const Eigen::Vector3d lambda = eig.eigenvalues();
    const Eigen::Vector3d normal = eig.eigenvectors().col(0);
    // Planar, and spread in both directions of the plane (not a thin strip).
    if (!(lambda(1) > 0 && lambda(0) <= options.max_flatness * lambda(1) && lambda(1) >= options.min_spread * lambda(2)))
      continue;
    // A patch that holds a second surface (the floor at the foot of a wall, a corner) has a
    // tail of points far from the fitted plane, and its normal leans: it is left out.
    distance.clear();
    for (const auto& p : ball) distance.push_back(std::abs(normal.dot(p - mean)));
    sorted = distance;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(count / 2), sorted.end());
    const double robust_sigma = 1.4826 * sorted[count / 2];
    size_t far = 0;
    for (double d : distance) far += d > 3 * robust_sigma + 1e-4 * options.patch_m;
    if (static_cast<double>(far) > options.max_outlier_share * static_cast<double>(count)) continue;
    const double w = static_cast<double>(count);  // more points, a surer normal
    if (std::abs(normal.z()) <= wall_max_z)
      walls.push_back({normal, w});
    else if (std::abs(normal.z()) >= floor_min_z)
      floors.push_back({normal.z() < 0 ? -normal : normal, w});
  }

  ManhattanAxes axes;
  axes.points_used = map.size();
  axes.wall_patches = static_cast<int>(walls.size());
  axes.floor_patches = static_cast<int>(floors.size());
  if (axes.wall_patches < options.min_wall_patches)
    return Result<ManhattanAxes>::Error("only " + std::to_string(axes.wall_patches) + " planar wall patches found (at least " +
                                        std::to_string(options.min_wall_patches) +
                                        " needed): too few walls to find the map's axes");

  // First guess: the circular mean of four times the azimuth (90-degree symmetry).
  std::vector<double> azimuth(walls.size());
  double c = 0, s = 0, total = 0;
  for (size_t i = 0; i < walls.size(); ++i) {
    azimuth[i] = std::atan2(walls[i].normal.y(), walls[i].normal.x());
    c += walls[i].weight * std::cos(4 * azimuth[i]);
    s += walls[i].weight * std::sin(4 * azimuth[i]);
    total += walls[i].weight;
  }
  double yaw = WrapQuarter(std::atan2(s, c) / 4);
  // Refined on the walls near the axes: the mean of their offsets, in narrowing windows
  // (down to 1 degree, so that surfaces a little off the axes, such as the sides of parked
  // cars, do not pull the mean).
  for (const double window_deg : {10.0, 5.0, 2.0, 1.0, 1.0}) {
    double sum = 0, weight = 0;
    for (size_t i = 0; i < walls.size(); ++i) {
      const double r = WrapQuarter(azimuth[i] - yaw);
      if (std::abs(r) <= window_deg * kDegToRad) {
        sum += walls[i].weight * r;
        weight += walls[i].weight;
      }
    }
    if (weight > 0) yaw = WrapQuarter(yaw + sum / weight);
  }
  double on_axes = 0;
  for (size_t i = 0; i < walls.size(); ++i)
    if (std::abs(WrapQuarter(azimuth[i] - yaw)) <= options.inlier_deg * kDegToRad) on_axes += walls[i].weight;
  axes.yaw_rad = yaw;
  axes.inlier_share = on_axes / total;
  if (axes.inlier_share < options.min_inlier_share)
    return Result<ManhattanAxes>::Error("the map is not built along two orthogonal horizontal directions: only " +
                                        Percent(axes.inlier_share) + " of its wall points lie within " +
                                        std::to_string(static_cast<int>(std::lround(options.inlier_deg))) +
                                        " deg of the best pair of axes (at least " + Percent(options.min_inlier_share) +
                                        " needed)");

  if (floors.empty()) {
    axes.tilt_deg = std::numeric_limits<double>::quiet_NaN();
  } else {
    Eigen::Vector3d up = Eigen::Vector3d::Zero();
    for (const Patch& f : floors) up += f.weight * f.normal;
    axes.tilt_deg = std::acos(std::min(1.0, up.normalized().z())) / kDegToRad;
    if (axes.tilt_deg > options.max_tilt_deg) {
      std::ostringstream m;
      m.precision(3);
      m << "the map's floors are tilted " << axes.tilt_deg << " deg from its xy plane (at most " << options.max_tilt_deg
        << " deg): its z axis is not up";
      return Result<ManhattanAxes>::Error(m.str());
    }
  }
  return axes;
}

}  // namespace camloc::map
