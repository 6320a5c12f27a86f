// Colour previews of depth images (for the CLI and the GUI panes): turbo colormap, near
// red and far blue, pixels without a return black, and an optional scale bar strip under
// the image with tick labels in metres.
#pragma once

#include <opencv2/core.hpp>

namespace camloc::render {

struct PreviewOptions {
  // Depth range mapped onto the colormap (metres). Both 0: automatic, the 2nd and 98th
  // percentiles of the drawn depths.
  double min_m = 0;
  double max_m = 0;
  bool scale_bar = true;  // append the strip with the colour scale and metre labels
};

// The colormap range chosen for `depth_m` (CV_32FC1 metres, 0 = no return): the options'
// range when given, else the percentiles; {0, 1} when nothing is drawn.
void PreviewRange(const cv::Mat& depth_m, const PreviewOptions& options, double* min_m,
                  double* max_m);

// CV_8UC3 BGR, the size of depth_m, plus a strip of max(24, rows / 8) rows when
// options.scale_bar. Precondition (CheckError): depth_m is CV_32FC1 and not empty.
cv::Mat DepthPreview(const cv::Mat& depth_m, const PreviewOptions& options = {});

// BGR colour of depth d in [min_m, max_m] (clamped): the same mapping as DepthPreview.
cv::Vec3b DepthColor(double d, double min_m, double max_m);

}  // namespace camloc::render
