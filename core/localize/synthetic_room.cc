#include "core/localize/synthetic_room.h"

#include <algorithm>
#include <cmath>

namespace camloc::localize {

namespace {
uint64_t Hash(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Intensity at face coordinates (u, v) in metres on face `face`.
float Texture(const SyntheticRoomOptions& o, int face, double u, double v) {
  const int64_t iu = static_cast<int64_t>(std::floor(u / o.patch_m));
  const int64_t iv = static_cast<int64_t>(std::floor(v / o.patch_m));
  const double fu = u - iu * o.patch_m, fv = v - iv * o.patch_m;
  if (((iu % 4 == 0) && fu < 0.05) || ((iv % 4 == 0) && fv < 0.05)) return 0.05f;  // border lines
  const uint64_t h = Hash(o.seed * 1000003ULL + static_cast<uint64_t>(face) * 7919ULL +
                          static_cast<uint64_t>(iu + 1000) * 104729ULL + static_cast<uint64_t>(iv + 1000));
  return 0.15f + 0.8f * static_cast<float>(h % 1000) / 1000.0f;
}
}  // namespace

PointCloud MakeSyntheticRoom(const SyntheticRoomOptions& o) {
  PointCloud cloud;
  const double s = o.spacing_m;
  auto face = [&](int id, const Eigen::Vector3d& origin, const Eigen::Vector3d& du, double lu,
                  const Eigen::Vector3d& dv, double lv) {
    const int nu = static_cast<int>(std::floor(lu / s)) + 1, nv = static_cast<int>(std::floor(lv / s)) + 1;
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const double u = i * s, v = j * s;
        cloud.xyz.push_back((origin + u * du + v * dv).cast<float>());
        cloud.intensity.push_back(Texture(o, id, u, v));
      }
  };
  const double w = o.width_m, d = o.depth_m, h = o.height_m;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  face(0, {0, 0, 0}, X, w, Y, d);  // floor
  face(1, {0, 0, h}, X, w, Y, d);  // ceiling
  face(2, {0, 0, 0}, X, w, Z, h);  // wall y = 0
  face(3, {0, d, 0}, X, w, Z, h);  // wall y = d
  face(4, {0, 0, 0}, Y, d, Z, h);  // wall x = 0
  face(5, {w, 0, 0}, Y, d, Z, h);  // wall x = w
  return cloud;
}

Pose RoomCamera(const Eigen::Vector3d& position, double yaw_rad) {
  // Camera axes in the world: z forward (horizontal, heading yaw), x right, y down.
  const Eigen::Vector3d fwd(std::cos(yaw_rad), std::sin(yaw_rad), 0);
  const Eigen::Vector3d down(0, 0, -1);
  const Eigen::Vector3d right = down.cross(fwd);
  Eigen::Matrix3d R;
  R.col(0) = right;
  R.col(1) = down;
  R.col(2) = fwd;
  return Pose(R, position);
}

PinholeCamera RoomCameraIntrinsics() { return PinholeCamera(200, 200, 159.5, 119.5, 320, 240); }

Result<cv::Mat> RenderRoomImage(const render::DepthRenderer& renderer, const PinholeCamera& camera,
                                const Pose& world_from_camera) {
  render::RenderOptions ro;
  ro.splat_radius_px = 2;
  ro.intensity = true;
  ro.inpaint = render::Inpaint::kNearest;
  ro.inpaint_radius_px = 3;
  auto r = renderer.Render(camera, world_from_camera.Inverse(), ro);
  if (!r.ok()) return r.status();
  if (r->intensity.empty()) return Result<cv::Mat>::Error("the map has no intensity to render");
  cv::Mat gray;
  r->intensity.convertTo(gray, CV_8U, 255.0);
  cv::Mat bgr;
  cv::Mat planes[3] = {gray, gray, gray};
  cv::merge(planes, 3, bgr);
  return bgr;
}

}  // namespace camloc::localize
