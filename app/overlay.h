// Image compositing for the inspection panes, on cv::Mat only (no Qt), unit-tested.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace camloc::app {

enum class OverlayMode { kPoints = 0, kBlend = 1, kCheckerboard = 2, kDifference = 3 };

struct OverlayOptions {
  OverlayMode mode = OverlayMode::kPoints;
  double alpha = 0.8;        // weight of the map colour where a point is drawn (kPoints, kBlend)
  double min_depth_m = 0.5;  // colour scale of depth
  double max_depth_m = 30.0;
  int checker_px = 40;       // tile size of kCheckerboard
};

// Depth (CV_32F metres, 0 = none) -> BGR with the turbo colour map; pixels without
// depth are dark grey. Near is red, far is blue.
cv::Mat ColorizeDepth(const cv::Mat& depth_m, double min_depth_m, double max_depth_m);
// Adds a vertical colour scale with metre labels on the right of a colourised depth image.
cv::Mat AddDepthScale(const cv::Mat& color_bgr, double min_depth_m, double max_depth_m);

// Composes the RGB image (CV_8UC3) with a depth rendering at the same size.
//  kPoints:       map points (depth > 0) drawn over the image in depth colours, alpha-blended;
//  kBlend:        the whole depth colour image blended over the image;
//  kCheckerboard: tiles alternate between the image and the depth colours;
//  kDifference:   |grey image - rendered intensity|, both normalised to [0, 1] over the
//                 pixels with map points (inverse depth stands in when there is no
//                 intensity); black elsewhere.
cv::Mat ComposeOverlay(const cv::Mat& rgb, const cv::Mat& depth_m, const cv::Mat& intensity,
                       const OverlayOptions& options);

}  // namespace camloc::app
