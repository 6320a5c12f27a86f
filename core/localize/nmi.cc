#include "core/localize/nmi.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace camloc::localize {

Status NmiOptions::Check() const {
  if (bins < 2 || bins > 256) return Status::Error("nmi: bins must be in 2..256, got " + std::to_string(bins));
  if (!std::isfinite(a_min) || !std::isfinite(a_max) || !(a_max > a_min))
    return Status::Error("nmi: need finite a_min < a_max");
  if (!std::isfinite(b_min) || !std::isfinite(b_max) || !(b_max > b_min))
    return Status::Error("nmi: need finite b_min < b_max");
  if (min_pixels < 1) return Status::Error("nmi: min_pixels must be >= 1");
  return Status::Ok();
}

namespace {

double ValueAt(const cv::Mat& m, int r, int c) {
  switch (m.depth()) {
    case CV_8U: return m.ptr<uint8_t>(r)[c];
    case CV_16U: return m.ptr<uint16_t>(r)[c];
    default: return m.ptr<float>(r)[c];
  }
}

void CheckChannel(const cv::Mat& m, const char* name) {
  CAMLOC_CHECK(m.channels() == 1 && (m.depth() == CV_8U || m.depth() == CV_16U || m.depth() == CV_32F),
               name, " must be single-channel CV_8U, CV_16U or CV_32F");
}

double Entropy(const std::vector<double>& counts, double total) {
  double h = 0;
  for (double c : counts)
    if (c > 0) {
      const double p = c / total;
      h -= p * std::log(p);
    }
  return h;
}

cv::Mat ToGray(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

}  // namespace

double NormalizedMutualInformation(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask,
                                   const NmiOptions& options, int64_t* pixels) {
  const Status st = options.Check();
  CAMLOC_CHECK(st.ok(), st.message());
  CheckChannel(a, "a");
  CheckChannel(b, "b");
  CAMLOC_CHECK(a.size() == b.size(), "a is ", a.cols, "x", a.rows, ", b is ", b.cols, "x", b.rows);
  CAMLOC_CHECK(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == a.size()),
               "mask must be empty or CV_8UC1 of the images' size");
  const int nb = options.bins;
  const double sa = nb / (options.a_max - options.a_min), sb = nb / (options.b_max - options.b_min);
  std::vector<double> joint(static_cast<size_t>(nb) * nb, 0.0), ha(nb, 0.0), hb(nb, 0.0);
  int64_t n = 0;
  for (int r = 0; r < a.rows; ++r) {
    const uint8_t* m = mask.empty() ? nullptr : mask.ptr<uint8_t>(r);
    for (int c = 0; c < a.cols; ++c) {
      if (m && !m[c]) continue;
      const double va = ValueAt(a, r, c), vb = ValueAt(b, r, c);
      if (!std::isfinite(va) || !std::isfinite(vb)) continue;
      const int ia = std::clamp(static_cast<int>(std::floor((va - options.a_min) * sa)), 0, nb - 1);
      const int ib = std::clamp(static_cast<int>(std::floor((vb - options.b_min) * sb)), 0, nb - 1);
      joint[static_cast<size_t>(ia) * nb + ib] += 1;
      ha[ia] += 1;
      hb[ib] += 1;
      ++n;
    }
  }
  if (pixels) *pixels = n;
  if (n < options.min_pixels) return kNmiNoOverlap;
  const double total = static_cast<double>(n);
  const double h_joint = Entropy(joint, total);
  // Both constant: nothing to tell apart; treat as independent.
  if (h_joint <= 0) return 1.0;
  return (Entropy(ha, total) + Entropy(hb, total)) / h_joint;
}

double ImageMapNmi(const cv::Mat& image, const cv::Mat& map_intensity, const cv::Mat& depth_m,
                   const NmiOptions& options, int64_t* pixels) {
  CAMLOC_CHECK(image.depth() == CV_8U, "image must be 8-bit");
  CAMLOC_CHECK(depth_m.type() == CV_32FC1 && depth_m.size() == map_intensity.size(),
               "depth must be CV_32FC1 of the intensity's size");
  const cv::Mat gray = ToGray(image);
  cv::Mat mask = depth_m > 0;
  return NormalizedMutualInformation(gray, map_intensity, mask, options, pixels);
}

cv::Mat ImageEdges(const cv::Mat& image) {
  CAMLOC_CHECK(image.depth() == CV_8U, "image must be 8-bit");
  const cv::Mat gray = ToGray(image);
  cv::Mat gx, gy, mag;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3);
  cv::magnitude(gx, gy, mag);
  return mag;
}

cv::Mat InverseDepthEdges(const cv::Mat& depth_m, cv::Mat* valid) {
  CAMLOC_CHECK(depth_m.type() == CV_32FC1, "depth must be CV_32FC1");
  cv::Mat inv(depth_m.size(), CV_32FC1, cv::Scalar(0));
  cv::Mat has(depth_m.size(), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* d = depth_m.ptr<float>(r);
    float* o = inv.ptr<float>(r);
    uint8_t* h = has.ptr<uint8_t>(r);
    for (int c = 0; c < depth_m.cols; ++c)
      if (d[c] > 0 && std::isfinite(d[c])) {
        o[c] = 1.0f / d[c];
        h[c] = 255;
      }
  }
  cv::Mat ok;  // all 3x3 neighbours have a return
  cv::erode(has, ok, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat gx, gy, mag;
  cv::Sobel(inv, gx, CV_32F, 1, 0, 3);
  cv::Sobel(inv, gy, CV_32F, 0, 1, 3);
  cv::magnitude(gx, gy, mag);
  mag.setTo(0, ok == 0);
  if (valid) *valid = ok;
  return mag;
}

void MapIntensityRange(const PointCloud& map, double* min, double* max) {
  *min = 0;
  *max = 1;
  if (!map.has_intensity() || map.intensity.empty()) return;
  const size_t n = map.intensity.size();
  const size_t stride = std::max<size_t>(1, n / 100000);
  std::vector<float> v;
  v.reserve(n / stride + 1);
  for (size_t i = 0; i < n; i += stride)
    if (std::isfinite(map.intensity[i])) v.push_back(map.intensity[i]);
  if (v.empty()) return;
  const size_t lo = static_cast<size_t>(0.01 * (v.size() - 1));
  const size_t hi = static_cast<size_t>(0.99 * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + lo, v.end());
  const double a = v[lo];
  std::nth_element(v.begin(), v.begin() + hi, v.end());
  const double b = v[hi];
  if (b > a) {
    *min = a;
    *max = b;
  } else {  // (nearly) constant intensity: any non-empty range
    *min = a - 0.5;
    *max = a + 0.5;
  }
}

}  // namespace camloc::localize
