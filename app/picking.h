// Picking and measuring, on core types only (no Qt), unit-tested: where a 3-D map point
// falls in the image of a pose, which map point an image pixel shows (the nearest drawn
// pixel of a depth rendering, back-projected), and the distance between two picks.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <opencv2/core.hpp>
#include <string>

#include "core/geometry/camera.h"
#include "core/geometry/pose.h"

namespace camloc::app {

// A map point as the pick readouts show it.
struct PickedPoint {
  Eigen::Vector3d world = Eigen::Vector3d::Zero();  // metres, world frame
  int64_t map_index = -1;                           // -1: not known (picked from an image)
  std::optional<float> intensity;                   // the map's intensity, when it has one
  double range_m = 0;                               // distance to the camera centre
  double depth_m = 0;                               // z in the camera frame (< 0: behind)
  std::optional<Eigen::Vector2d> pixel;             // where it falls inside the image
};

// Fills range, depth and pixel of `p` for a camera at `world_from_camera`; the pixel is
// set only when the point is in front of the camera and inside the image.
void ProjectPick(const PinholeCamera& camera, const Pose& world_from_camera, PickedPoint* p);

// The map point shown at image pixel (x, y): the drawn pixel of `depth_m` (CV_32FC1 metres,
// 0 = none) nearest to (x, y) within `radius_px`, back-projected through its pixel centre.
// `intensity` (CV_32FC1, may be empty) gives the point's intensity. nullopt when no pixel
// within the radius has depth, or (x, y) is outside the image.
std::optional<PickedPoint> PickPixel(const cv::Mat& depth_m, const cv::Mat& intensity, const PinholeCamera& camera,
                                     const Pose& world_from_camera, int x, int y, int radius_px = 6);

// Two picks and the distance between them: Add() fills A, then B, then starts again at A.
class Measurement {
 public:
  void Add(const PickedPoint& p);
  void Clear();
  const std::optional<PickedPoint>& a() const { return a_; }
  const std::optional<PickedPoint>& b() const { return b_; }
  std::optional<double> distance_m() const;
  // "A (12.30, 4.10, 1.20) m, range 5.42 m, intensity 0.31 | B ... | A-B 3.210 m"
  std::string Describe() const;

 private:
  std::optional<PickedPoint> a_, b_;
};

std::string DescribePick(const PickedPoint& p);

}  // namespace camloc::app
