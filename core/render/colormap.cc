#include "core/render/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/base/status.h"

namespace camloc::render {

namespace {
// OpenCV's turbo table, as a 256-entry BGR lookup (index 0 = dark blue, 255 = dark red).
const cv::Mat& TurboLut() {
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(i) = static_cast<uint8_t>(i);
    cv::Mat bgr;
    cv::applyColorMap(ramp, bgr, cv::COLORMAP_TURBO);
    return bgr;
  }();
  return lut;
}

// Near is red: index 255 at min_m, 0 at max_m.
inline int LutIndex(double d, double min_m, double max_m) {
  const double t = (d - min_m) / std::max(1e-9, max_m - min_m);
  return 255 - static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0));
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `n` ticks over span.
double NiceStep(double span, int n) {
  const double raw = span / std::max(1, n);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}
}  // namespace

void PreviewRange(const cv::Mat& depth_m, const PreviewOptions& options, double* min_m,
                  double* max_m) {
  if (options.max_m > options.min_m) {
    *min_m = options.min_m;
    *max_m = options.max_m;
    return;
  }
  std::vector<float> v;
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* d = depth_m.ptr<float>(y);
    for (int x = 0; x < depth_m.cols; ++x)
      if (d[x] > 0 && std::isfinite(d[x])) v.push_back(d[x]);
  }
  if (v.empty()) {
    *min_m = 0;
    *max_m = 1;
    return;
  }
  const size_t lo = v.size() * 2 / 100, hi = std::min(v.size() - 1, v.size() * 98 / 100);
  std::nth_element(v.begin(), v.begin() + lo, v.end());
  *min_m = v[lo];
  std::nth_element(v.begin(), v.begin() + hi, v.end());
  *max_m = v[hi];
  if (!(*max_m > *min_m)) *max_m = *min_m + 1.0;
}

cv::Vec3b DepthColor(double d, double min_m, double max_m) {
  return TurboLut().at<cv::Vec3b>(0, LutIndex(d, min_m, max_m));
}

cv::Mat DepthPreview(const cv::Mat& depth_m, const PreviewOptions& options) {
  CAMLOC_CHECK(!depth_m.empty() && depth_m.type() == CV_32FC1, "depth must be CV_32FC1");
  double lo, hi;
  PreviewRange(depth_m, options, &lo, &hi);
  const cv::Mat& lut = TurboLut();
  const int strip = options.scale_bar ? std::max(24, depth_m.rows / 8) : 0;
  cv::Mat out(depth_m.rows + strip, depth_m.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* d = depth_m.ptr<float>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < depth_m.cols; ++x)
      if (d[x] > 0 && std::isfinite(d[x])) o[x] = lut.at<cv::Vec3b>(0, LutIndex(d[x], lo, hi));
  }
  if (!strip) return out;
  // Bar across the width with a margin, ticks and labels under it.
  const int margin = std::max(4, depth_m.cols / 40);
  const int x0 = margin, x1 = depth_m.cols - 1 - margin;
  const int bar_top = depth_m.rows + 2, bar_h = std::max(6, strip / 3);
  if (x1 <= x0) return out;
  for (int x = x0; x <= x1; ++x) {
    const double dd = lo + (hi - lo) * (x - x0) / std::max(1, x1 - x0);
    const cv::Vec3b c = lut.at<cv::Vec3b>(0, LutIndex(dd, lo, hi));
    for (int y = bar_top; y < bar_top + bar_h; ++y) out.at<cv::Vec3b>(y, x) = c;
  }
  const double font = std::clamp(strip / 60.0, 0.3, 0.8);
  const int ticks = std::max(2, depth_m.cols / 80);
  const double step = NiceStep(hi - lo, ticks);
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9; t += step) {
    const int x = x0 + static_cast<int>(std::lround((t - lo) / (hi - lo) * (x1 - x0)));
    cv::line(out, {x, bar_top + bar_h}, {x, bar_top + bar_h + 3}, cv::Scalar(255, 255, 255), 1);
    char label[32];
    std::snprintf(label, sizeof(label), step < 1 ? "%.1f" : "%.0f", t);
    int base = 0;
    const cv::Size ts = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base);
    const int tx = std::clamp(x - ts.width / 2, 0, std::max(0, depth_m.cols - ts.width));
    cv::putText(out, label, {tx, std::min(out.rows - 2, bar_top + bar_h + 4 + ts.height)},
                cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  int base = 0;
  const cv::Size ms = cv::getTextSize("m", cv::FONT_HERSHEY_SIMPLEX, font, 1, &base);
  cv::putText(out, "m", {depth_m.cols - ms.width - 1, out.rows - 2}, cv::FONT_HERSHEY_SIMPLEX,
              font, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return out;
}

}  // namespace camloc::render
