// camloc-bench-render: cost of a depth render against map size, against PCL's
// RangeImagePlanar and against a naive cv::projectPoints + z-buffer loop.
//
// Maps: a garage of 10 m x 10 m cells (floor, one pillar 0.6 x 0.6 x 3 m, one wall 6 m x
// 3 m), the same point density in every map; a map of 4x the points covers 4x the
// ground. Each cell is generated from its own seed, so the cells seen by the fixed view
// (camera 1.5 m above the floor at (30, 30), looking along +x, far plane 25 m, inside the
// smallest map) are identical in every map and the visible points stay the same.
//
// Usage: camloc-bench-render [--quick] [--sizes 1,4,16] [--repeats N]
// Last line: summary pcl_speedup_4M=<x> cost_16M_over_1M=<y> ms_160x120_4M=<z>
//            memcpy_fraction_4M=<w>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/range_image/range_image_planar.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <opencv2/calib3d.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/base/parallel.h"
#include "core/base/timer.h"
#include "core/render/depth_renderer.h"

namespace {

using camloc::PinholeCamera;
using camloc::PointCloud;
using camloc::Pose;
using camloc::Timer;
using namespace camloc::render;

constexpr double kCell = 10.0;  // metres
constexpr int64_t kPointsPerCell = 1000000 / 36;  // 1 M points on 6 x 6 cells

// One garage cell with its lower corner at (x0, y0), from its own seed.
void AddCell(int ci, int cj, int64_t n, PointCloud* out) {
  std::mt19937_64 rng(1000003ull * ci + 7919ull * cj + 17);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  const float x0 = static_cast<float>(ci * kCell), y0 = static_cast<float>(cj * kCell);
  const double a_floor = kCell * kCell, a_pillar = 4 * 0.6 * 3.0, a_wall = 6.0 * 3.0;
  const double total = a_floor + a_pillar + a_wall;
  for (int64_t k = 0; k < n; ++k) {
    const double s = u01(rng) * total;
    Eigen::Vector3f p;
    if (s < a_floor) {
      p = {x0 + 10 * u01(rng), y0 + 10 * u01(rng), noise(rng)};
    } else if (s < a_floor + a_pillar) {
      const int face = std::min(3, static_cast<int>(u01(rng) * 4));
      const float t = -0.3f + 0.6f * u01(rng), z = 3 * u01(rng);
      const float cx = x0 + 5, cy = y0 + 5;
      switch (face) {
        case 0: p = {cx - 0.3f, cy + t, z}; break;
        case 1: p = {cx + 0.3f, cy + t, z}; break;
        case 2: p = {cx + t, cy - 0.3f, z}; break;
        default: p = {cx + t, cy + 0.3f, z}; break;
      }
    } else {
      p = {x0 + 1 + 6 * u01(rng), y0 + 8 + noise(rng), 3 * u01(rng)};
    }
    out->xyz.push_back(p);
    out->intensity.push_back(u01(rng));
  }
}

PointCloud MakeGarage(int64_t points) {
  const int cells = static_cast<int>(std::lround(std::sqrt(static_cast<double>(points) / kPointsPerCell)));
  PointCloud c;
  c.reserve(static_cast<size_t>(cells) * cells * kPointsPerCell, true);
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) AddCell(i, j, kPointsPerCell, &c);
  return c;
}

double ThreadCpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double Median(std::vector<double> t) {
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

// Median wall-clock milliseconds; *cpu_ms (optional) receives the median CPU time of the
// calling thread, which a loaded machine inflates far less (meaningful for 1-thread work).
template <typename F>
double MedianMs(int repeats, F&& f, double* cpu_ms = nullptr) {
  std::vector<double> t, c;
  for (int r = 0; r < repeats; ++r) {
    Timer timer;
    const double c0 = ThreadCpuMs();
    f();
    c.push_back(ThreadCpuMs() - c0);
    t.push_back(timer.Millis());
  }
  if (cpu_ms) *cpu_ms = Median(c);
  return Median(t);
}

volatile float g_sink = 0;

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes_m = {1, 4, 16};
  int repeats = 31;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      sizes_m = {1, 4};
      repeats = 7;
    } else if (a == "--sizes" && i + 1 < argc) {
      sizes_m.clear();
      std::string s = argv[++i];
      size_t pos = 0;
      while (pos < s.size()) {
        const size_t e = s.find(',', pos);
        sizes_m.push_back(std::stoi(s.substr(pos, e - pos)));
        pos = e == std::string::npos ? s.size() : e + 1;
      }
    } else if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::stoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: camloc-bench-render [--quick] [--sizes 1,4,16] [--repeats N]\n");
      return 2;
    }
  }
  const int hw = camloc::HardwareThreads();
  const PinholeCamera cam(500, 500, 319.5, 239.5, 640, 480);
  const PinholeCamera cam_small = cam.Rescaled(160, 120);
  // world: x forward, y left, z up; camera z = world x, x = -world y, y = -world z.
  Eigen::Matrix3d R_wc;
  R_wc << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Pose world_from_camera(R_wc, Eigen::Vector3d(30, 30, 1.5));
  const Pose camera_from_world = world_from_camera.Inverse();
  RenderOptions base;
  base.near_m = 0.1;
  base.far_m = 25.0;

  std::printf("camloc-bench-render: 640x480 view, far %.0f m, %d hardware threads, medians of %d runs "
              "(PCL %d, naive %d)\n",
              base.far_m, hw, repeats, std::max(3, repeats / 6), 3);
  std::printf("%6s %9s %9s %9s %9s %9s %9s %9s %9s %8s %9s %9s %9s\n", "map", "ours_1t", "ours_all",
              "ours_pt", "ours", "pcl", "naive", "pcl/ours", "visible", "tested", "memcpy", "160x120",
              "build_s");
  std::map<int, double> ours_all /* automatic threads */, pcl_ms, small_ms, memcpy_ms, cpu_1t, cpu_pcl, cpu_small;
  std::vector<std::string> cpu_lines;
  for (int m : sizes_m) {
    Timer gen;
    auto cloud = std::make_shared<PointCloud>(MakeGarage(int64_t{m} * 1000000));
    const double gen_s = gen.Seconds();
    Timer build;
    const DepthRenderer renderer(cloud);
    const double build_s = build.Seconds();
    if (!renderer.index_status().ok()) {
      std::fprintf(stderr, "index: %s\n", renderer.index_status().message().c_str());
      return 1;
    }
    RenderOptions one = base, all = base, pt = base;
    one.threads = 1;
    all.threads = hw;
    pt.threads = hw;
    pt.zbuffer_merge = ZBufferMerge::kPerThread;
    auto probe = renderer.Render(cam, camera_from_world, all);
    if (!probe.ok()) {
      std::fprintf(stderr, "render: %s\n", probe.message().c_str());
      return 1;
    }
    const int64_t visible = probe->points_in_frustum, tested = probe->points_tested;
    double c1 = 0, cs1 = 0, cpcl = 0;
    const double t1 = MedianMs(repeats, [&] { g_sink = renderer.Render(cam, camera_from_world, one)->depth.at<float>(0, 0); }, &c1);
    MedianMs(repeats, [&] { g_sink = renderer.Render(cam_small, camera_from_world, one)->depth.at<float>(0, 0); }, &cs1);
    const double ta = MedianMs(repeats, [&] { g_sink = renderer.Render(cam, camera_from_world, all)->depth.at<float>(0, 0); });
    const double tp = MedianMs(repeats, [&] { g_sink = renderer.Render(cam, camera_from_world, pt)->depth.at<float>(0, 0); });
    RenderOptions autoopt = base;
    const double tauto = MedianMs(repeats, [&] { g_sink = renderer.Render(cam, camera_from_world, autoopt)->depth.at<float>(0, 0); });
    const double ts = MedianMs(repeats, [&] { g_sink = renderer.Render(cam_small, camera_from_world, autoopt)->depth.at<float>(0, 0); });

    // memcpy of the visible points' bytes (xyz, 12 bytes a point) from the index.
    const size_t bytes = static_cast<size_t>(visible) * sizeof(Eigen::Vector3f);
    std::vector<char> dst(bytes + 64);
    const char* src = reinterpret_cast<const char*>(renderer.index().points().xyz.data());
    const double tm = MedianMs(repeats, [&] {
      std::memcpy(dst.data(), src, bytes);
      g_sink = dst[bytes / 2];
    });

    // PCL RangeImagePlanar on the same points and view (sensor pose = world_from_camera).
    double tpcl = 0;
    {
      pcl::PointCloud<pcl::PointXYZ> pc;
      pc.resize(cloud->size());
      for (size_t i = 0; i < cloud->size(); ++i)
        pc[i] = pcl::PointXYZ(cloud->xyz[i].x(), cloud->xyz[i].y(), cloud->xyz[i].z());
      const Eigen::Affine3f sensor_pose(world_from_camera.Matrix().cast<float>());
      pcl::RangeImagePlanar ri;
      tpcl = MedianMs(std::max(3, repeats / 6), [&] {
        ri.createFromPointCloudWithFixedSize(pc, cam.width, cam.height, static_cast<float>(cam.cx),
                                             static_cast<float>(cam.cy), static_cast<float>(cam.fx),
                                             static_cast<float>(cam.fy), sensor_pose,
                                             pcl::RangeImage::CAMERA_FRAME, 0.0f, 0.0f);
        g_sink = ri.points.empty() ? 0.0f : ri.points[0].range;
      }, &cpcl);
    }

    // Naive: cv::projectPoints on every point, then a z-buffer loop.
    double tnaive = 0;
    {
      std::vector<cv::Point3f> obj(cloud->size());
      for (size_t i = 0; i < cloud->size(); ++i) obj[i] = {cloud->xyz[i].x(), cloud->xyz[i].y(), cloud->xyz[i].z()};
      const Eigen::Matrix3d R = camera_from_world.RotationMatrix();
      const Eigen::Vector3d t = camera_from_world.translation();
      const Eigen::Vector3d rv = camera_from_world.RotationVector();
      const cv::Mat rvec = (cv::Mat_<double>(3, 1) << rv.x(), rv.y(), rv.z());
      const cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
      const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
      std::vector<cv::Point2f> img;
      tnaive = MedianMs(3, [&] {
        cv::projectPoints(obj, rvec, tvec, K, cv::noArray(), img);
        cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(0));
        for (size_t i = 0; i < obj.size(); ++i) {
          const double z = R(2, 0) * obj[i].x + R(2, 1) * obj[i].y + R(2, 2) * obj[i].z + t.z();
          if (z < base.near_m || z > base.far_m) continue;
          const int u = static_cast<int>(std::lround(img[i].x)), v = static_cast<int>(std::lround(img[i].y));
          if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
          float& d = depth.at<float>(v, u);
          if (d == 0 || z < d) d = static_cast<float>(z);
        }
        g_sink = depth.at<float>(0, 0);
      });
    }
    cpu_1t[m] = c1;
    cpu_pcl[m] = cpcl;
    cpu_small[m] = cs1;
    ours_all[m] = tauto;
    pcl_ms[m] = tpcl;
    small_ms[m] = ts;
    memcpy_ms[m] = tm;
    std::printf("%5dM %9.3f %9.3f %9.3f %9.3f %9.2f %9.2f %9.1f %9lld %8lld %9.3f %9.3f %9.2f\n", m, t1, ta, tp,
                tauto, tpcl, tnaive, tpcl / tauto, static_cast<long long>(visible), static_cast<long long>(tested), tm, ts,
                build_s);
    char line[256];
    std::snprintf(line, sizeof(line), "%5dM ours_1t %.3f  pcl %.2f  pcl/ours %.1f  160x120_1t %.3f  (generation %.1f s)",
                  m, c1, cpcl, cpcl / c1, cs1, gen_s);
    cpu_lines.push_back(line);
    std::fflush(stdout);
  }
  std::printf("times in ms: ours_1t/ours_all = 1 / %d threads (atomic-min z-buffer), ours_pt = %d threads "
              "with per-thread z-buffers, ours = automatic threads (the default; used by the summary), pcl = pcl::RangeImagePlanar::createFromPointCloudWithFixedSize "
              "(all points), naive = cv::projectPoints + z-buffer loop (all points), visible = points "
              "drawn-eligible in the view, tested = points of the tiles kept by culling, memcpy = copy of "
              "the visible points' xyz bytes, 160x120 = ours (automatic threads) at network resolution, "
              "build_s = index build in seconds\n",
              hw, hw);
  std::printf("CPU time of the calling thread, medians in ms (single-threaded work only):\n");
  for (const auto& l : cpu_lines) std::printf("%s\n", l.c_str());
  auto get = [](const std::map<int, double>& mm, int k) { auto it = mm.find(k); return it == mm.end() ? NAN : it->second; };
  std::printf("summary_cpu pcl_speedup_4M=%.2f cost_16M_over_1M=%.3f ms_160x120_4M=%.3f\n",
              get(cpu_pcl, 4) / get(cpu_1t, 4), get(cpu_1t, 16) / get(cpu_1t, 1), get(cpu_small, 4));
  std::printf("summary pcl_speedup_4M=%.2f cost_16M_over_1M=%.3f ms_160x120_4M=%.3f memcpy_fraction_4M=%.3f\n",
              get(pcl_ms, 4) / get(ours_all, 4), get(ours_all, 16) / get(ours_all, 1), get(small_ms, 4),
              get(memcpy_ms, 4) / get(ours_all, 4));
  return 0;
}
