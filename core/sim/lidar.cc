#include "core/sim/lidar.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>

#include "core/base/parallel.h"
#include "core/sim/paths.h"
#include "core/sim/random.h"
#include "core/sim/surface.h"

namespace camloc::sim {

Status LidarOptions::Check() const {
  std::ostringstream e;
  if (beams < 1 || beams > 128) e << "beams: expected 1..128, got " << beams;
  else if (!(min_elevation_deg <= max_elevation_deg) || std::abs(min_elevation_deg) > 89 || std::abs(max_elevation_deg) > 89)
    e << "elevation: expected -89 <= min <= max <= 89 degrees, got [" << min_elevation_deg << ", " << max_elevation_deg << "]";
  else if (!(azimuth_step_deg >= 0.01 && azimuth_step_deg <= 45)) e << "azimuth step: expected 0.01..45 degrees, got " << azimuth_step_deg;
  else if (!(rate_hz > 0)) e << "rate: expected > 0 Hz, got " << rate_hz;
  else if (!(min_range_m >= 0 && max_range_m > min_range_m)) e << "range: expected 0 <= min < max, got [" << min_range_m << ", " << max_range_m << "] m";
  else if (!(range_noise_m >= 0)) e << "range noise: expected >= 0 m, got " << range_noise_m;
  else if (!(dropout >= 0 && dropout < 1)) e << "dropout: expected a probability in [0, 1), got " << dropout;
  return e.str().empty() ? Status::Ok() : Status::Error("lidar options: " + e.str());
}

int LidarOptions::firings() const { return std::max(1, static_cast<int>(std::lround(360.0 / azimuth_step_deg))); }

Status SurveyOptions::Check() const {
  CAMLOC_RETURN_IF_ERROR(lidar.Check());
  std::ostringstream e;
  if (!(speed_mps > 0)) e << "speed: expected > 0 m/s, got " << speed_mps;
  else if (!(scan_spacing_m > 0)) e << "scan spacing: expected > 0 m, got " << scan_spacing_m;
  else if (!(pose_noise_m >= 0 && pose_noise_deg >= 0)) e << "pose noise: expected >= 0";
  else if (!(voxel_m >= 0)) e << "voxel size: expected >= 0 m (0 = no filter), got " << voxel_m;
  return e.str().empty() ? Status::Ok() : Status::Error("survey options: " + e.str());
}

Pose VehicleFromLidar(const LidarOptions& o) {
  return Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, o.mount_height_m));
}

void SimulateScan(const World& world, const RayScene& scene, const LidarOptions& o, const Pose& start,
                  const Pose& end, uint64_t seed, std::vector<ScanPoint>* out) {
  out->clear();
  const int nf = o.firings(), nb = o.beams;
  std::vector<float> sin_el(nb), cos_el(nb);
  for (int b = 0; b < nb; ++b) {
    const double el = nb == 1 ? o.min_elevation_deg
                              : o.min_elevation_deg + (o.max_elevation_deg - o.min_elevation_deg) * b / (nb - 1);
    sin_el[b] = static_cast<float>(std::sin(DegToRad(el)));
    cos_el[b] = static_cast<float>(std::cos(DegToRad(el)));
  }
  std::vector<Eigen::Vector3f> org(nb), dir(nb);
  std::vector<RayHit> hits(nb);
  for (int a = 0; a < nf; ++a) {
    const double s = static_cast<double>(a) / nf;
    const Pose pose = Interpolate(start, end, s);
    const Eigen::Matrix3f R = pose.RotationMatrix().cast<float>();
    const Eigen::Vector3f t = pose.translation().cast<float>();
    const double az = DegToRad(o.azimuth_step_deg * a);
    const float ca = static_cast<float>(std::cos(az)), sa = static_cast<float>(std::sin(az));
    for (int b = 0; b < nb; ++b) {
      org[b] = t;
      dir[b] = R * Eigen::Vector3f(cos_el[b] * ca, cos_el[b] * sa, sin_el[b]);
    }
    scene.Intersect(org.data(), dir.data(), nb, static_cast<float>(o.min_range_m), static_cast<float>(o.max_range_m),
                    hits.data());
    for (int b = 0; b < nb; ++b) {
      const RayHit& h = hits[b];
      if (!h.hit()) continue;
      const uint64_t key = HashOf(seed, static_cast<uint64_t>(a), static_cast<uint64_t>(b));
      const Eigen::Vector3f p = org[b] + h.t * dir[b];
      const float refl = SurfaceReflectivity(world, h.triangle, p);
      const float cosi = std::abs(h.normal.dot(dir[b]));
      // Weak returns (dark, grazing) drop more often.
      const double weak = std::clamp(1.0 - 4.0 * refl * cosi, 0.0, 1.0);
      if (ToUnit(Mix64(key)) < o.dropout + 0.3 * weak * weak) continue;
      const float r = h.t + static_cast<float>(o.range_noise_m * NormalFromHash(key + 1));
      if (r < o.min_range_m || r > o.max_range_m) continue;
      ScanPoint sp;
      sp.world = org[b] + r * dir[b];
      sp.range_m = r;
      const float in = 255.0f * refl * cosi + 2.0f * static_cast<float>(NormalFromHash(key + 2));
      sp.intensity = std::clamp(in, 1.0f, 255.0f);
      out->push_back(sp);
    }
  }
}

namespace {
struct VoxelKey {
  static int64_t Of(const Eigen::Vector3f& p, double inv) {
    const int64_t x = static_cast<int64_t>(std::floor(p.x() * inv)) + (1 << 20);
    const int64_t y = static_cast<int64_t>(std::floor(p.y() * inv)) + (1 << 20);
    const int64_t z = static_cast<int64_t>(std::floor(p.z() * inv)) + (1 << 20);
    return (x << 42) | (y << 21) | z;
  }
};
struct Acc {
  double x = 0, y = 0, z = 0, i = 0;
  int n = 0;
};
}  // namespace

PointCloud VoxelCentroids(const PointCloud& cloud, double voxel_m) {
  if (voxel_m <= 0) return cloud;
  const double inv = 1.0 / voxel_m;
  std::unordered_map<int64_t, Acc> grid;
  grid.reserve(cloud.size() / 2 + 1);
  for (size_t k = 0; k < cloud.size(); ++k) {
    Acc& a = grid[VoxelKey::Of(cloud.xyz[k], inv)];
    a.x += cloud.xyz[k].x();
    a.y += cloud.xyz[k].y();
    a.z += cloud.xyz[k].z();
    if (cloud.has_intensity()) a.i += cloud.intensity[k];
    ++a.n;
  }
  std::vector<std::pair<int64_t, Acc>> cells(grid.begin(), grid.end());
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  PointCloud out;
  out.reserve(cells.size(), cloud.has_intensity());
  for (const auto& [key, a] : cells) {
    out.xyz.emplace_back(static_cast<float>(a.x / a.n), static_cast<float>(a.y / a.n), static_cast<float>(a.z / a.n));
    if (cloud.has_intensity()) out.intensity.push_back(static_cast<float>(a.i / a.n));
  }
  return out;
}

Result<SurveyResult> RunSurvey(const World& world, const RayScene& scene, const SurveyOptions& o, Progress* progress) {
  CAMLOC_RETURN_IF_ERROR(o.Check());
  const DensePath path = DensePath::FromWaypoints(SurveyWaypoints(*world.garage), 3.5);
  if (path.empty()) return Result<SurveyResult>::Error("survey: the garage has no aisles to drive");
  const int n_scans = std::max(1, static_cast<int>(std::floor(path.length() / o.scan_spacing_m)));
  const double sweep_m = o.speed_mps / o.lidar.rate_hz;  // distance driven during one revolution
  const Pose lidar_in_vehicle = VehicleFromLidar(o.lidar);

  SurveyResult result;
  auto pose_at = [&](double s) {
    Eigen::Vector2d xy;
    double yaw;
    path.Eval(s, &xy, &yaw);
    return VehiclePose(xy, yaw) * lidar_in_vehicle;
  };
  // Voxel accumulation in scan order (deterministic for any thread count).
  const double inv = o.voxel_m > 0 ? 1.0 / o.voxel_m : 0.0;
  std::unordered_map<int64_t, Acc> grid;
  PointCloud raw;  // only without a voxel filter
  const int batch = 32;
  std::vector<std::vector<ScanPoint>> scan_points(batch);
  for (int b0 = 0; b0 < n_scans; b0 += batch) {
    if (progress && progress->Cancelled()) return Result<SurveyResult>::Error("survey: cancelled");
    const int b1 = std::min(n_scans, b0 + batch);
    ParallelFor(b1 - b0, o.threads, [&](int64_t lo, int64_t hi, int) {
      for (int64_t k = lo; k < hi; ++k) {
        const int scan = b0 + static_cast<int>(k);
        const double s = (scan + 0.5) * o.scan_spacing_m;
        SimulateScan(world, scene, o.lidar, pose_at(s), pose_at(s + sweep_m),
                     HashOf(o.seed, 0x5CA7ull, static_cast<uint64_t>(scan)), &scan_points[k]);
      }
    });
    for (int k = 0; k < b1 - b0; ++k) {
      const int scan = b0 + k;
      const double s = (scan + 0.5) * o.scan_spacing_m;
      const Pose truth = pose_at(s);
      result.world_from_lidar.Add(s / o.speed_mps, truth);
      // The map's pose error: world_from_lidar estimated = truth * delta.
      Rng nr(HashOf(o.seed, 0x905Eull, static_cast<uint64_t>(scan)));
      const Eigen::Vector3d dt(nr.Normal(), nr.Normal(), nr.Normal());
      const Eigen::Vector3d dr(nr.Normal(), nr.Normal(), nr.Normal());
      const Pose delta = Pose::FromRotationVector(DegToRad(o.pose_noise_deg) * dr, o.pose_noise_m * dt);
      const Pose correction = truth * delta * truth.Inverse();  // world_est_from_world
      const Eigen::Matrix3f Rc = correction.RotationMatrix().cast<float>();
      const Eigen::Vector3f tc = correction.translation().cast<float>();
      for (const ScanPoint& sp : scan_points[k]) {
        const Eigen::Vector3f p = Rc * sp.world + tc;
        ++result.returns;
        if (inv > 0) {
          Acc& a = grid[VoxelKey::Of(p, inv)];
          a.x += p.x();
          a.y += p.y();
          a.z += p.z();
          a.i += sp.intensity;
          ++a.n;
        } else {
          raw.xyz.push_back(p);
          raw.intensity.push_back(sp.intensity);
        }
      }
    }
    result.rays += static_cast<int64_t>(b1 - b0) * o.lidar.firings() * o.lidar.beams;
    if (progress) progress->Report(b1, n_scans, "lidar survey");
  }
  if (inv > 0) {
    std::vector<std::pair<int64_t, Acc>> cells(grid.begin(), grid.end());
    std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    result.map.reserve(cells.size(), true);
    for (const auto& [key, a] : cells) {
      result.map.xyz.emplace_back(static_cast<float>(a.x / a.n), static_cast<float>(a.y / a.n),
                                  static_cast<float>(a.z / a.n));
      result.map.intensity.push_back(static_cast<float>(a.i / a.n));
    }
  } else {
    result.map = std::move(raw);
  }
  return result;
}

}  // namespace camloc::sim
