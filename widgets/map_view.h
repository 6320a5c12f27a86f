// 3-D view of the sparse map, camera frusta and trajectories (VTK inside, never outside).
// Everything is addressed by string ids ("map", "gt", "estimate", "candidate/3") and set
// with core types. The view keeps no algorithm state.
#pragma once

#include <QColor>
#include <QImage>
#include <QWidget>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/camera.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/pose.h"

namespace camloc::widgets {

class MapView : public QWidget {
  Q_OBJECT

 public:
  enum class ColorMode { kHeight = 0, kIntensity = 1, kDistance = 2 };

  explicit MapView(QWidget* parent = nullptr);
  ~MapView() override;

  // The map (world frame). Keeps a decimated copy of at most `lod_points` points that is
  // shown while the camera moves, so large maps stay interactive.
  void SetMap(std::shared_ptr<const PointCloud> map_world);
  void ClearMap();
  void SetColorMode(ColorMode mode);
  ColorMode color_mode() const { return color_mode_; }
  void SetPointSize(double pixels);
  // Hides map points above lo + fraction * (hi - lo) of the map's height range, so the
  // ceiling of an indoor map does not hide the floor plan (1 = show everything).
  void SetHeightClip(double fraction);
  // Centre of the "distance to the camera" colouring (world frame).
  void SetFocusPosition(const Eigen::Vector3d& position_world);

  // A camera frustum drawn `depth_m` deep.
  void SetFrustum(const std::string& id, const PinholeCamera& camera, const Pose& world_from_camera,
                  const QColor& color, double depth_m = 1.0, double line_width = 2.0);
  // A polyline through positions; with `errors` (same size) it is coloured by error
  // (green 0 -> red at error_scale), else drawn in `color`.
  void SetTrajectory(const std::string& id, const std::vector<Eigen::Vector3d>& positions_world,
                     const QColor& color, const std::vector<double>& errors = {},
                     double error_scale = 0.5);
  void SetMarker(const std::string& id, const Eigen::Vector3d& position_world, const QColor& color,
                 double radius_m = 0.15);
  void Remove(const std::string& id);
  // Removes every id starting with `prefix`.
  void RemovePrefix(const std::string& prefix);
  bool Has(const std::string& id) const;
  std::vector<std::string> Ids() const;

  void SetGridVisible(bool on);
  void SetAxesVisible(bool on);
  void ResetView();
  // Turns the 3-D camera about the vertical through its focal point (scripted views,
  // benchmarks); the next Render shows it.
  void Orbit(double degrees);
  // What the interactor does while the mouse moves the camera (true: the decimated cloud
  // is drawn) and when it stops (false: the full one). For scripted views and benchmarks.
  void SetInteracting(bool interacting);
  // Places the 3-D camera behind and above a world_from_camera pose.
  void LookFrom(const Pose& world_from_camera);
  void SetFollowCamera(bool on) { follow_ = on; }
  bool follow_camera() const { return follow_; }

  // Number of map points in the full-resolution and the moving (decimated) actor.
  int64_t map_points_shown() const;
  int64_t lod_points_shown() const;
  void Render();
  QImage Grab();
  // The map point drawn nearest to widget pixel (x, y) (Qt coordinates, origin top left),
  // within a few pixels; its index in the map given to SetMap. A left double-click does
  // this and emits PointPicked.
  std::optional<int64_t> PickPoint(int x, int y);

 Q_SIGNALS:
  // A map point picked with a left double-click (world frame).
  void PointPicked(const Eigen::Vector3d& position_world, int64_t point_index);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ColorMode color_mode_ = ColorMode::kHeight;
  bool follow_ = false;
};

}  // namespace camloc::widgets
