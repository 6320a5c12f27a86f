#include "core/model/synthetic_pairs.h"

#include <cmath>
#include <random>

namespace camloc::model {

namespace {
struct Rect {
  double x0, y0, x1, y1;  // pixels
  float depth_m;
  cv::Vec3b bgr;
};

// Index of the nearest rectangle covering (x, y), or -1.
int Hit(const std::vector<Rect>& rects, double x, double y) {
  int best = -1;
  for (size_t i = 0; i < rects.size(); ++i) {
    const Rect& r = rects[i];
    if (x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1 &&
        (best < 0 || r.depth_m < rects[best].depth_m))
      best = static_cast<int>(i);
  }
  return best;
}
}  // namespace

std::vector<TrainingPair> MakeSyntheticPairs(int count, uint64_t seed, const SyntheticPairOptions& o) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<TrainingPair> pairs;
  pairs.reserve(count);
  const float background_m = 12.0f;
  const cv::Vec3b background_bgr(90, 90, 90);
  for (int n = 0; n < count; ++n) {
    std::vector<Rect> rects(6);
    for (auto& r : rects) {
      const double w = (0.15 + 0.3 * u01(rng)) * o.width, h = (0.15 + 0.3 * u01(rng)) * o.height;
      r.x0 = u01(rng) * (o.width - w);
      r.y0 = u01(rng) * (o.height - h);
      r.x1 = r.x0 + w;
      r.y1 = r.y0 + h;
      r.depth_m = static_cast<float>(1.0 + 9.0 * u01(rng));
      r.bgr = cv::Vec3b(static_cast<uchar>(255 * u01(rng)), static_cast<uchar>(255 * u01(rng)),
                        static_cast<uchar>(255 * u01(rng)));
    }
    const double sx = (2 * u01(rng) - 1) * o.max_shift_px;
    const double sy = (2 * u01(rng) - 1) * o.max_shift_px;
    TrainingPair p;
    p.depth = cv::Mat(o.height, o.width, CV_32FC1);
    p.rgb = cv::Mat(o.height, o.width, CV_8UC3);
    for (int y = 0; y < o.height; ++y) {
      for (int x = 0; x < o.width; ++x) {
        const int d = Hit(rects, x + 0.5, y + 0.5);
        const bool missing = u01(rng) < o.missing_fraction;
        p.depth.at<float>(y, x) = missing ? 0.0f : (d < 0 ? background_m : rects[d].depth_m);
        const int c = Hit(rects, x + 0.5 - sx, y + 0.5 - sy);
        p.rgb.at<cv::Vec3b>(y, x) = c < 0 ? background_bgr : rects[c].bgr;
      }
    }
    p.delta_t_m = Eigen::Vector3d(o.trans_per_pixel_m * sx, o.trans_per_pixel_m * sy, 0);
    p.delta_r_rad = Eigen::Vector3d(o.rot_per_pixel_rad * sy, -o.rot_per_pixel_rad * sx, 0);
    pairs.push_back(std::move(p));
  }
  return pairs;
}

}  // namespace camloc::model
