// camloc-bench-sim: rays per second of the simulator's camera and LiDAR passes, one thread
// and all threads; with Open3D (CAMLOC_HAVE_OPEN3D) the same rays through Open3D's
// RaycastingScene on the same mesh, and the ratio.
//
//   camloc-bench-sim [--frames N] [--scans N] [--seed S] [--save DIR]
// Last line: summary camera_mrays_s=<x> lidar_mrays_s=<y> open3d_ratio=<z or na>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "core/base/parallel.h"
#include "core/base/timer.h"
#include "core/sim/camera_render.h"
#include "core/sim/lidar.h"
#include "core/sim/paths.h"
#include "core/sim/ray_scene.h"
#include "core/sim/world.h"

#ifdef CAMLOC_HAVE_OPEN3D
#include <open3d/core/Tensor.h>
#include <open3d/t/geometry/RaycastingScene.h>
#endif

using namespace camloc;
using namespace camloc::sim;

namespace {

Pose CameraPose(const Trajectory& vehicle, size_t i) {
  // Forward-facing camera 1.4 m above the floor: camera z = vehicle x, x = -y, y = -z.
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return vehicle.poses[i] * Pose(R, Eigen::Vector3d(1.5, 0, 1.4));
}

#ifdef CAMLOC_HAVE_OPEN3D
double Open3dRaysPerSecond(const TriangleMesh& mesh, const std::vector<float>& rays6, int threads, int repeat) {
  namespace o3c = open3d::core;
  std::vector<float> v(mesh.vertices.size() * 3);
  std::vector<uint32_t> t(mesh.triangles.size() * 3);
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.vertices[i][k];
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) t[3 * i + k] = static_cast<uint32_t>(mesh.triangles[i][k]);
  o3c::Tensor vt(v, {static_cast<int64_t>(mesh.vertices.size()), 3}, o3c::Float32);
  o3c::Tensor tt(t, {static_cast<int64_t>(mesh.triangles.size()), 3}, o3c::UInt32);
  open3d::t::geometry::RaycastingScene scene;
  scene.AddTriangles(vt, tt);
  o3c::Tensor rt(rays6, {static_cast<int64_t>(rays6.size() / 6), 6}, o3c::Float32);
  scene.CastRays(rt, threads);  // warm-up (builds the BVH)
  Timer timer;
  for (int r = 0; r < repeat; ++r) scene.CastRays(rt, threads);
  return repeat * (rays6.size() / 6) / timer.Seconds();
}
#endif

}  // namespace

int main(int argc, char** argv) {
  int frames = 6, scans = 40;
  uint64_t seed = 7;
  std::string save;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) { std::fprintf(stderr, "missing value after %s\n", a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (a == "--frames") frames = std::atoi(next());
    else if (a == "--scans") scans = std::atoi(next());
    else if (a == "--seed") seed = std::strtoull(next(), nullptr, 10);
    else if (a == "--save") save = next();
    else { std::fprintf(stderr, "usage: camloc-bench-sim [--frames N] [--scans N] [--seed S] [--save DIR]\n"); return 2; }
  }
  auto garage = BuildGarage(GarageOptions::Demo(), seed, 0);
  if (!garage.ok()) { std::fprintf(stderr, "%s\n", garage.message().c_str()); return 1; }
  const World world = BuildWorld(*garage, MakeCollectionTime(**garage, 0));
  Timer build_timer;
  auto scene = RayScene::Build(world.mesh);
  if (!scene.ok()) { std::fprintf(stderr, "%s\n", scene.message().c_str()); return 1; }
  std::printf("garage %.1f x %.1f x %.2f m, %zu triangles, %zu lights, BVH %.3f s, %d hardware threads\n",
              (*garage)->width_m, (*garage)->depth_m, (*garage)->height_m, world.mesh.num_triangles(),
              (*garage)->lights.size(), build_timer.Seconds(), HardwareThreads());

  auto traj = MakeVehicleTrajectory(**garage, 0, 0, std::max(1, frames), TrajectoryOptions());
  if (!traj.ok()) { std::fprintf(stderr, "%s\n", traj.message().c_str()); return 1; }
  PinholeCamera cam(500, 500, 319.5, 239.5, 640, 480);

  double camera_mt = 0, lidar_mt = 0;
  for (int threads : {1, 0}) {
    CameraRenderOptions ro;
    ro.threads = threads;
    CameraRenderer renderer(world, *scene, ro);
    RenderStats stats;
    Timer t;
    for (int f = 0; f < frames; ++f) {
      cv::Mat img = renderer.Render(cam, CameraPose(*traj, f), f, nullptr, &stats);
      if (!save.empty() && threads == 0) cv::imwrite(save + "/bench_" + std::to_string(f) + ".png", img);
    }
    const double s = t.Seconds();
    const double mr = (stats.primary_rays + stats.shadow_rays) / s / 1e6;
    std::printf("camera  threads=%-2d %d frames 640x480 in %.2f s (%.2f s/frame): %.2f Mrays/s (%.2f shadow rays/pixel, shading included)\n",
                threads == 0 ? HardwareThreads() : threads, frames, s, s / frames, mr,
                double(stats.shadow_rays) / stats.primary_rays);
    if (threads == 0) camera_mt = mr;
  }

  const DensePath path = DensePath::FromWaypoints(SurveyWaypoints(**garage), 3.5);
  LidarOptions lo;
  for (int threads : {1, 0}) {
    std::vector<std::vector<ScanPoint>> pts(scans);
    Timer t;
    ParallelFor(scans, threads, [&](int64_t b, int64_t e, int) {
      for (int64_t k = b; k < e; ++k) {
        Eigen::Vector2d xy; double yaw;
        path.Eval(k * path.length() / scans, &xy, &yaw);
        const Pose p = VehiclePose(xy, yaw) * VehicleFromLidar(lo);
        SimulateScan(world, **scene, lo, p, p, k, &pts[k]);
      }
    });
    const double s = t.Seconds();
    const double rays = double(scans) * lo.firings() * lo.beams;
    std::printf("lidar   threads=%-2d %d scans of %d rays in %.2f s: %.2f Mrays/s\n",
                threads == 0 ? HardwareThreads() : threads, scans, lo.firings() * lo.beams, s, rays / s / 1e6);
    if (threads == 0) lidar_mt = rays / s / 1e6;
  }

  // Pure ray casting (no shading) of the primary camera rays: Embree here vs Open3D.
  std::vector<float> rays6;
  {
    const Pose wc = CameraPose(*traj, 0);
    const Eigen::Matrix3f R = wc.RotationMatrix().cast<float>();
    const Eigen::Vector3f o = wc.translation().cast<float>();
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const Eigen::Vector3f d = (R * Eigen::Vector3f((x - 319.5f) / 500.f, (y - 239.5f) / 500.f, 1.f)).normalized();
        rays6.insert(rays6.end(), {o.x(), o.y(), o.z(), d.x(), d.y(), d.z()});
      }
  }
  const int n = static_cast<int>(rays6.size() / 6), repeat = 5;
  std::vector<Eigen::Vector3f> org(n), dir(n);
  for (int i = 0; i < n; ++i) {
    org[i] = Eigen::Vector3f(rays6[6 * i], rays6[6 * i + 1], rays6[6 * i + 2]);
    dir[i] = Eigen::Vector3f(rays6[6 * i + 3], rays6[6 * i + 4], rays6[6 * i + 5]);
  }
  std::vector<RayHit> hits(n);
  Timer t;
  for (int r = 0; r < repeat; ++r)
    ParallelFor(n / 16, 0, [&](int64_t b, int64_t e, int) {
      for (int64_t k = b; k < e; ++k) (*scene)->Intersect(&org[16 * k], &dir[16 * k], 16, 0, 1e30f, &hits[16 * k]);
    });
  const double embree_rs = repeat * double(n) / t.Seconds();
  std::printf("raycast (no shading) embree packets: %.2f Mrays/s, all threads\n", embree_rs / 1e6);
  std::string ratio = "na";
#ifdef CAMLOC_HAVE_OPEN3D
  const double o3d = Open3dRaysPerSecond(world.mesh, rays6, HardwareThreads(), repeat);
  std::printf("raycast (no shading) open3d RaycastingScene::CastRays: %.2f Mrays/s, all threads\n", o3d / 1e6);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", embree_rs / o3d);
  ratio = buf;
#else
  std::printf("open3d: not built (libopen3d-dev not found at configure time)\n");
#endif
  std::printf("summary camera_mrays_s=%.2f lidar_mrays_s=%.2f open3d_ratio=%s\n", camera_mt, lidar_mt, ratio.c_str());
  return 0;
}
