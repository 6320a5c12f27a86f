#include "core/model/preprocess.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace camloc::model {

cv::Mat ResizeDepthKeepNearest(const cv::Mat& depth_m, const cv::Mat& intensity, int width, int height,
                               cv::Mat* intensity_out) {
  CAMLOC_CHECK(depth_m.type() == CV_32FC1 && !depth_m.empty(), "depth must be CV_32FC1");
  CAMLOC_CHECK(width > 0 && height > 0);
  const bool with_intensity = intensity_out != nullptr;
  if (with_intensity)
    CAMLOC_CHECK(intensity.type() == CV_32FC1 && intensity.size() == depth_m.size(),
                 "intensity must be CV_32FC1 of the depth's size");
  const int src_w = depth_m.cols, src_h = depth_m.rows;
  cv::Mat out(height, width, CV_32FC1, cv::Scalar(0));
  if (with_intensity) *intensity_out = cv::Mat(height, width, CV_32FC1, cv::Scalar(0));
  for (int y = 0; y < height; ++y) {
    // Source rows [y0, y1) covered by output row y; at least one row.
    const int y0 = std::min(src_h - 1, static_cast<int>(static_cast<int64_t>(y) * src_h / height));
    const int y1 = std::max(y0 + 1, static_cast<int>(static_cast<int64_t>(y + 1) * src_h / height));
    float* row_out = out.ptr<float>(y);
    float* irow_out = with_intensity ? intensity_out->ptr<float>(y) : nullptr;
    for (int x = 0; x < width; ++x) {
      const int x0 = std::min(src_w - 1, static_cast<int>(static_cast<int64_t>(x) * src_w / width));
      const int x1 = std::max(x0 + 1, static_cast<int>(static_cast<int64_t>(x + 1) * src_w / width));
      float nearest = std::numeric_limits<float>::infinity();
      float nearest_i = 0.0f;
      for (int sy = y0; sy < y1; ++sy) {
        const float* row = depth_m.ptr<float>(sy);
        for (int sx = x0; sx < x1; ++sx) {
          const float d = row[sx];
          if (d > 0 && d < nearest) {  // NaN and +inf fail both tests
            nearest = d;
            if (with_intensity) nearest_i = intensity.ptr<float>(sy)[sx];
          }
        }
      }
      const bool hit = std::isfinite(nearest);
      row_out[x] = hit ? nearest : 0.0f;
      if (with_intensity) irow_out[x] = hit ? nearest_i : 0.0f;
    }
  }
  return out;
}

cv::Mat ResizeDepthKeepNearest(const cv::Mat& depth_m, int width, int height) {
  return ResizeDepthKeepNearest(depth_m, cv::Mat(), width, height, nullptr);
}

namespace {
void DepthToInverse(const ModelConfig& config, cv::Mat* d) {
  const float near_m = static_cast<float>(config.normalization.depth_near_m);
  const float far_m = static_cast<float>(config.normalization.depth_far_m);
  for (int y = 0; y < d->rows; ++y) {
    float* row = d->ptr<float>(y);
    for (int x = 0; x < d->cols; ++x) {
      const float v = row[x];
      row[x] = v > 0 ? near_m / std::clamp(v, near_m, far_m) : 0.0f;
    }
  }
}
}  // namespace

cv::Mat EncodeDepth(const cv::Mat& depth_m, const ModelConfig& config) {
  cv::Mat d = ResizeDepthKeepNearest(depth_m, config.input_width, config.input_height);
  DepthToInverse(config, &d);
  return d;
}

void EncodeDepthIntensity(const cv::Mat& depth_m, const cv::Mat& intensity, const ModelConfig& config,
                          cv::Mat* depth_plane, cv::Mat* intensity_plane) {
  cv::Mat i;
  cv::Mat d = ResizeDepthKeepNearest(depth_m, intensity, config.input_width, config.input_height, &i);
  const float inv_scale = static_cast<float>(1.0 / config.normalization.intensity_scale);
  for (int y = 0; y < i.rows; ++y) {
    const float* drow = d.ptr<float>(y);
    float* irow = i.ptr<float>(y);
    for (int x = 0; x < i.cols; ++x) {
      const float v = irow[x] * inv_scale;
      // NaN intensity fails v > 0 and becomes 0, like no return.
      irow[x] = drow[x] > 0 && v > 0 ? std::min(v, 1.0f) : 0.0f;
    }
  }
  DepthToInverse(config, &d);
  *depth_plane = std::move(d);
  *intensity_plane = std::move(i);
}

cv::Mat EncodeColor(const cv::Mat& bgr, const ModelConfig& config) {
  CAMLOC_CHECK(bgr.type() == CV_8UC3 && !bgr.empty(), "colour image must be CV_8UC3");
  cv::Mat resized;
  const cv::Size size(config.input_width, config.input_height);
  if (bgr.size() == size) {
    resized = bgr;
  } else {
    const bool shrink = bgr.cols >= size.width && bgr.rows >= size.height;
    cv::resize(bgr, resized, size, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  cv::Mat out;
  const auto& n = config.normalization;
  resized.convertTo(out, CV_32FC3, 1.0 / 255.0);
  out -= cv::Scalar(n.bgr_mean[0], n.bgr_mean[1], n.bgr_mean[2]);
  cv::divide(out, cv::Scalar(n.bgr_std[0], n.bgr_std[1], n.bgr_std[2]), out);
  return out;
}

void WritePlanes(const cv::Mat& color, const cv::Mat& depth, float* out, const cv::Mat& intensity) {
  CAMLOC_CHECK(color.type() == CV_32FC3 && depth.type() == CV_32FC1);
  CAMLOC_CHECK(color.size() == depth.size());
  const bool with_intensity = !intensity.empty();
  if (with_intensity) CAMLOC_CHECK(intensity.type() == CV_32FC1 && intensity.size() == depth.size());
  const int h = color.rows, w = color.cols;
  const size_t plane = static_cast<size_t>(h) * w;
  for (int y = 0; y < h; ++y) {
    const float* c = color.ptr<float>(y);
    const float* d = depth.ptr<float>(y);
    const size_t o = static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      out[o + x] = c[3 * x];
      out[plane + o + x] = c[3 * x + 1];
      out[2 * plane + o + x] = c[3 * x + 2];
      out[3 * plane + o + x] = d[x];
    }
    if (with_intensity) {
      const float* in = intensity.ptr<float>(y);
      for (int x = 0; x < w; ++x) out[4 * plane + o + x] = in[x];
    }
  }
}

}  // namespace camloc::model
