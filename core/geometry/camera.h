// Pinhole camera with optional Brown–Conrady distortion (OpenCV's k1 k2 p1 p2 k3).
//
// Frames: the camera frame is OpenCV's (x right, y down, z forward, metres). Pixel
// coordinates (u, v) have (0, 0) at the centre of the top-left pixel.
#pragma once

#include <Eigen/Core>
#include <string>

#include "core/base/status.h"

namespace camloc {

struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

struct PinholeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
  int width = 0, height = 0;              // pixels
  Distortion distortion;

  PinholeCamera() = default;
  PinholeCamera(double fx_, double fy_, double cx_, double cy_, int w, int h, Distortion d = {})
      : fx(fx_), fy(fy_), cx(cx_), cy(cy_), width(w), height(h), distortion(d) {}

  // Positive focal lengths, positive image size, finite values.
  Status Check() const;

  Eigen::Matrix3d K() const;

  // Pixel of a point in the camera frame (z > 0 is the caller's precondition; with z <= 0
  // the result is meaningless). Applies distortion when present.
  Eigen::Vector2d Project(const Eigen::Vector3d& p_cam) const;
  // False when the point is behind the camera (z <= 0) or outside the image.
  bool ProjectToImage(const Eigen::Vector3d& p_cam, Eigen::Vector2d* uv) const;
  // Point at depth z (metres along the optical axis) seen at pixel uv; undoes distortion.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv, double depth) const;

  bool InImage(const Eigen::Vector2d& uv) const {
    return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < width - 0.5 && uv.y() < height - 0.5;
  }

  // The same camera for an image resized to width x height (keeps the field of view;
  // pixel centres are mapped, so cx' = (cx + 0.5) * sx - 0.5).
  PinholeCamera Rescaled(int new_width, int new_height) const;

  std::string ToString() const;
};

}  // namespace camloc
