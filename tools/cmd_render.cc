// `camloc-cli render`: the depth image of a map (or a single LiDAR scan) seen by a camera.
//
//   camloc-cli render --map MAP --calib CALIB --pose "tx ty tz qx qy qz qw" --out depth.png
//   camloc-cli render --map 000001.bin --calib 000001.txt --width 1242 --height 375 --out d.png
//
// --pose is world_from_camera in TUM order (translation in metres, Hamilton quaternion
// x y z w): the camera's position and orientation in the map frame. Without --pose the map
// is taken to be in the LiDAR frame and the calibration's camera_from_lidar is used, so a
// KITTI scan lands where P2 * R0_rect * Tr_velo_to_cam puts it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "core/base/timer.h"
#include "core/io/calibration_io.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/localize/nmi.h"
#include "core/render/colormap.h"
#include "core/render/depth_renderer.h"
#include "tools/command.h"

namespace camloc::cli {
namespace {

struct RenderArgs {
  std::string map_path, calib_path, pose, out, preview, intensity_out, inpaint = "none", occlusion = "off";
  int width = 0, height = 0, splat = 0, threads = 0, inpaint_radius = 3, occlusion_window = 9;
  double near_m = 0.1, far_m = 200.0, preview_min = 0, preview_max = 0;
  bool quiet = false;
};

Result<Pose> ParseTumPose(const std::string& text) {
  std::istringstream in(text);
  double v[7];
  for (int i = 0; i < 7; ++i)
    if (!(in >> v[i]))
      return Result<Pose>::Error("--pose: expected 7 numbers \"tx ty tz qx qy qz qw\", got \"" + text + "\"");
  std::string extra;
  if (in >> extra) return Result<Pose>::Error("--pose: more than 7 values in \"" + text + "\"");
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(q.norm() > 1e-9) || !std::isfinite(q.norm()))
    return Result<Pose>::Error("--pose: the quaternion (qx qy qz qw) must be finite and non-zero");
  const Pose p(q, Eigen::Vector3d(v[0], v[1], v[2]));
  if (!p.IsFinite()) return Result<Pose>::Error("--pose: values must be finite");
  return p;
}

int Run(const RenderArgs& a) {
  Timer total;
  auto calib = io::ReadCalibration(a.calib_path, a.width, a.height);
  if (!calib.ok()) return Fail(calib.message());
  PinholeCamera camera = calib->camera;
  if (!calib->size_known && (a.width <= 0 || a.height <= 0))
    return Fail(a.calib_path + ": the calibration holds no image size; give --width and --height");
  if (calib->size_known && a.width > 0 && a.height > 0 &&
      (a.width != camera.width || a.height != camera.height))
    camera = camera.Rescaled(a.width, a.height);  // same field of view, resized image
  Pose camera_from_map = calib->camera_from_lidar;
  if (!a.pose.empty()) {
    auto world_from_camera = ParseTumPose(a.pose);
    if (!world_from_camera.ok()) return Fail(world_from_camera.message());
    camera_from_map = world_from_camera->Inverse();
  }
  io::PointCloudFileInfo info;
  auto cloud = io::ReadPointCloud(a.map_path, &info);
  if (!cloud.ok()) return Fail(cloud.message());

  render::RenderOptions opt;
  opt.near_m = a.near_m;
  opt.far_m = a.far_m;
  opt.splat_radius_px = a.splat;
  opt.occlusion_filter = a.occlusion == "on";
  opt.occlusion_window_px = a.occlusion_window;
  auto inpaint = render::ParseInpaint(a.inpaint);
  if (!inpaint.ok()) return Fail(inpaint.message());
  opt.inpaint = *inpaint;
  opt.inpaint_radius_px = a.inpaint_radius;
  opt.threads = a.threads;
  if (!a.intensity_out.empty()) {
    if (!cloud->has_intensity()) return Fail(a.map_path + ": the map has no intensity to render (--intensity-out)");
    opt.intensity = true;
  }
  Timer timer;
  auto res = render::RenderPoints(*cloud, camera, camera_from_map, opt);
  const double render_ms = timer.Millis();
  if (!res.ok()) return Fail(res.message());
  const Status written = io::WriteDepth(a.out, res->depth);
  if (!written.ok()) return Fail(written.message());
  if (!a.preview.empty()) {
    render::PreviewOptions popt;
    popt.min_m = a.preview_min;
    popt.max_m = a.preview_max;
    const Status p = io::WriteImage(a.preview, render::DepthPreview(res->depth, popt));
    if (!p.ok()) return Fail(p.message());
  }
  if (!a.intensity_out.empty()) {
    // 8-bit grey: the map's 1st..99th intensity percentiles to 1..255, 0 = no return.
    double lo = 0, hi = 1;
    localize::MapIntensityRange(*cloud, &lo, &hi);
    const double scale = 254.0 / std::max(hi - lo, 1e-9);
    cv::Mat grey(res->depth.size(), CV_8UC1, cv::Scalar(0));
    for (int y = 0; y < grey.rows; ++y)
      for (int x = 0; x < grey.cols; ++x)
        if (res->depth.at<float>(y, x) > 0)
          grey.at<uint8_t>(y, x) =
              static_cast<uint8_t>(1 + std::clamp((res->intensity.at<float>(y, x) - lo) * scale, 0.0, 254.0));
    const Status w = io::WriteImage(a.intensity_out, grey);
    if (!w.ok()) return Fail(w.message());
  }
  if (!a.quiet)
    std::printf("%s: %zu points, %lld in view, %lld drawn; %dx%d, %.2f ms render, %.2f s total -> %s\n",
                a.map_path.c_str(), cloud->size(), static_cast<long long>(res->points_in_frustum),
                static_cast<long long>(res->points_drawn), camera.width, camera.height, render_ms,
                total.Seconds(), a.out.c_str());
  return kExitOk;
}

CommandRegistrar registrar("render", 30, [](CLI::App& app) {
  app.description(
      "Render the depth image of a point-cloud map seen by a camera: 16-bit PNG in millimetres "
      "(0 = no return), or float32 TIFF in metres with a .tif name, plus an optional colour preview.");
  auto a = std::make_shared<RenderArgs>();
  app.add_option("--map", a->map_path, "map or scan: .pcd, .ply or KITTI .bin")->required();
  app.add_option("--calib", a->calib_path,
                 "calibration: camloc calib.yaml or KITTI calib.txt (camera 2)")->required();
  app.add_option("--pose", a->pose,
                 "world_from_camera \"tx ty tz qx qy qz qw\" (TUM order: metres, Hamilton "
                 "quaternion); without it the map is in the LiDAR frame and camera_from_lidar "
                 "of the calibration is used");
  app.add_option("--width", a->width, "image width in pixels (required for KITTI; resizes a YAML camera)");
  app.add_option("--height", a->height, "image height in pixels");
  app.add_option("--splat", a->splat, "splat radius in pixels (0 = one pixel a point)")->check(CLI::Range(0, 32));
  app.add_option("--occlusion", a->occlusion, "occlusion filter")->check(CLI::IsMember({"on", "off"}));
  app.add_option("--occlusion-window", a->occlusion_window, "occlusion filter window in pixels (odd)");
  app.add_option("--inpaint", a->inpaint, "fill holes near data: none, nearest or ns (Navier-Stokes)")
      ->check(CLI::IsMember({"none", "nearest", "ns"}));
  app.add_option("--inpaint-radius", a->inpaint_radius, "inpainting radius in pixels");
  app.add_option("--near", a->near_m, "near clipping distance in metres");
  app.add_option("--far", a->far_m, "far clipping distance in metres");
  app.add_option("--threads", a->threads, "worker threads (0 = automatic)");
  app.add_option("--out", a->out, "depth image: .png (16-bit mm) or .tif (float32 m)")->required();
  app.add_option("--preview", a->preview, "colour preview (turbo, near red, scale bar in metres)");
  app.add_option("--intensity-out", a->intensity_out,
                 "8-bit grey image of the map intensity at the depth's pixels (the map's 1st-99th "
                 "percentiles stretched to 1-255, 0 = no return); the map must have intensity");
  app.add_option("--preview-min", a->preview_min, "preview range start in metres (0 = automatic)");
  app.add_option("--preview-max", a->preview_max, "preview range end in metres (0 = automatic)");
  app.add_flag("--quiet", a->quiet, "print nothing on success");
  return [a]() { return Run(*a); };
});

}  // namespace
}  // namespace camloc::cli
