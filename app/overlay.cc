#include "app/overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace camloc::app {

cv::Mat ColorizeDepth(const cv::Mat& depth, double dmin, double dmax) {
  CV_Assert(depth.type() == CV_32FC1);
  cv::Mat scaled(depth.size(), CV_8UC1);
  const double span = std::max(1e-6, dmax - dmin);
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    uint8_t* s = scaled.ptr<uint8_t>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const double t = std::clamp((d[x] - dmin) / span, 0.0, 1.0);
      s[x] = static_cast<uint8_t>(std::lround(255.0 * (1.0 - t)));  // near = red end
    }
  }
  cv::Mat color;
  cv::applyColorMap(scaled, color, cv::COLORMAP_TURBO);
  color.setTo(cv::Scalar(40, 40, 40), depth <= 0);
  return color;
}

cv::Mat AddDepthScale(const cv::Mat& color, double dmin, double dmax) {
  const int bar_w = 18, margin = 54;
  cv::Mat out(color.rows, color.cols + margin, CV_8UC3, cv::Scalar(28, 28, 28));
  color.copyTo(out(cv::Rect(0, 0, color.cols, color.rows)));
  const int top = 10, bottom = color.rows - 10;
  cv::Mat ramp(bottom - top, 1, CV_32FC1);
  for (int i = 0; i < ramp.rows; ++i)
    ramp.at<float>(i) = static_cast<float>(dmin + (dmax - dmin) * i / std::max(1, ramp.rows - 1));
  cv::Mat ramp_color = ColorizeDepth(ramp, dmin, dmax);
  cv::resize(ramp_color, ramp_color, cv::Size(bar_w, ramp.rows), 0, 0, cv::INTER_NEAREST);
  ramp_color.copyTo(out(cv::Rect(color.cols + 4, top, bar_w, ramp.rows)));
  for (int k = 0; k <= 4; ++k) {
    const double v = dmin + (dmax - dmin) * k / 4.0;
    const int y = top + (ramp.rows - 1) * k / 4;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0fm", v);
    cv::putText(out, buf, cv::Point(color.cols + bar_w + 6, std::min(out.rows - 2, y + 4)),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
  }
  return out;
}

cv::Mat ComposeOverlay(const cv::Mat& rgb, const cv::Mat& depth, const cv::Mat& intensity,
                       const OverlayOptions& o) {
  CV_Assert(rgb.type() == CV_8UC3 && depth.type() == CV_32FC1 && rgb.size() == depth.size());
  const cv::Mat color = ColorizeDepth(depth, o.min_depth_m, o.max_depth_m);
  const cv::Mat has = depth > 0;
  cv::Mat out = rgb.clone();
  switch (o.mode) {
    case OverlayMode::kPoints: {
      cv::Mat blended;
      cv::addWeighted(color, o.alpha, rgb, 1.0 - o.alpha, 0.0, blended);
      blended.copyTo(out, has);
      break;
    }
    case OverlayMode::kBlend:
      cv::addWeighted(color, o.alpha * 0.6, rgb, 1.0 - o.alpha * 0.6, 0.0, out);
      break;
    case OverlayMode::kCheckerboard:
      for (int y = 0; y < rgb.rows; ++y)
        for (int x = 0; x < rgb.cols; ++x)
          if (((x / o.checker_px) + (y / o.checker_px)) % 2 == 1) out.at<cv::Vec3b>(y, x) = color.at<cv::Vec3b>(y, x);
      break;
    case OverlayMode::kDifference: {
      cv::Mat gray;
      cv::cvtColor(rgb, gray, cv::COLOR_BGR2GRAY);
      gray.convertTo(gray, CV_32F, 1.0 / 255.0);
      cv::Mat ref;
      if (!intensity.empty() && intensity.size() == depth.size()) {
        ref = intensity.clone();
      } else {
        ref = cv::Mat::zeros(depth.size(), CV_32F);
        cv::divide(1.0, depth, ref, CV_32F);
        ref.setTo(0, ~has);
      }
      // Both normalised to [0, 1] over the pixels with map points, so exposure and the
      // intensity scale of the map do not show as differences.
      for (cv::Mat* m : {&ref, &gray}) {
        double lo, hi;
        cv::minMaxLoc(*m, &lo, &hi, nullptr, nullptr, has);
        if (hi > lo) *m = (*m - lo) / (hi - lo);
      }
      cv::Mat diff;
      cv::absdiff(gray, ref, diff);
      diff.setTo(0, ~has);
      diff.convertTo(diff, CV_8U, 255.0);
      cv::cvtColor(diff, out, cv::COLOR_GRAY2BGR);
      break;
    }
  }
  return out;
}

}  // namespace camloc::app
