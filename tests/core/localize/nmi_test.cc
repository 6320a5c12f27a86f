#include "core/localize/nmi.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace camloc::localize {
namespace {

cv::Mat RandomImage(int w, int h, uint64_t seed) {
  cv::Mat m(h, w, CV_8UC1);
  std::mt19937_64 rng(seed);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) m.at<uint8_t>(r, c) = static_cast<uint8_t>(rng() % 256);
  return m;
}

TEST(Nmi, IsTwoForAnImageAgainstAnInvertibleFunctionOfIt) {
  const cv::Mat a = RandomImage(80, 60, 1);
  // b = 1 - a/255 (float) with the bins of b spanning [0, 1]: bin(b) is a permutation of bin(a).
  cv::Mat b;
  a.convertTo(b, CV_32F, -1.0 / 256, 255.0 / 256);
  NmiOptions o;
  o.a_max = 256;
  o.b_min = 0;
  o.b_max = 1;
  int64_t n = 0;
  EXPECT_NEAR(NormalizedMutualInformation(a, b, cv::Mat(), o, &n), 2.0, 1e-9);
  EXPECT_EQ(n, 80 * 60);
}

TEST(Nmi, IsNearOneForIndependentImages) {
  const cv::Mat a = RandomImage(200, 200, 1), b = RandomImage(200, 200, 2);
  NmiOptions o;
  o.a_max = o.b_max = 256;
  const double nmi = NormalizedMutualInformation(a, b, cv::Mat(), o);
  EXPECT_GE(nmi, 1.0);
  // 40 000 samples in 1024 joint bins: the plug-in estimate's bias is small.
  EXPECT_LT(nmi, 1.05);
}

TEST(Nmi, MatchesAHandComputedValue) {
  // a = [0 0 1 1], b = [0 1 1 1] in 2 bins: H(A) = ln 2, H(B) = H(1/4, 3/4),
  // joint (0,0) (0,1) (1,1) (1,1): H = H(1/4, 1/4, 1/2).
  cv::Mat a = (cv::Mat_<uint8_t>(1, 4) << 0, 0, 1, 1);
  cv::Mat b = (cv::Mat_<uint8_t>(1, 4) << 0, 1, 1, 1);
  NmiOptions o;
  o.bins = 2;
  o.a_min = o.b_min = 0;
  o.a_max = o.b_max = 2;
  o.min_pixels = 1;
  const double ha = std::log(2.0);
  const double hb = -(0.25 * std::log(0.25) + 0.75 * std::log(0.75));
  const double hab = -(0.25 * std::log(0.25) * 2 + 0.5 * std::log(0.5));
  EXPECT_NEAR(NormalizedMutualInformation(a, b, cv::Mat(), o), (ha + hb) / hab, 1e-12);
}

TEST(Nmi, UsesOnlyMaskedFiniteAndEnoughPixels) {
  const cv::Mat a = RandomImage(40, 40, 3);
  cv::Mat b;
  a.convertTo(b, CV_32F, 1.0 / 256);
  // Break the relation in the right half, then mask that half out.
  RandomImage(20, 40, 4).convertTo(b(cv::Rect(20, 0, 20, 40)), CV_32F, 1.0 / 256);
  b.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  cv::Mat mask(40, 40, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 0, 20, 40)).setTo(255);
  NmiOptions o;
  o.a_max = 256;
  int64_t n = 0;
  EXPECT_NEAR(NormalizedMutualInformation(a, b, mask, o, &n), 2.0, 1e-9);
  EXPECT_EQ(n, 20 * 40 - 1);
  EXPECT_LT(NormalizedMutualInformation(a, b, cv::Mat(), o), 1.9);
  o.min_pixels = 20 * 40;
  EXPECT_EQ(NormalizedMutualInformation(a, b, mask, o), kNmiNoOverlap);
}

TEST(Nmi, ImageMapNmiMasksPixelsWithoutReturns) {
  const cv::Mat gray = RandomImage(30, 30, 5);
  cv::Mat intensity;
  gray.convertTo(intensity, CV_32F, 1.0 / 256);
  cv::Mat depth(30, 30, CV_32FC1, cv::Scalar(2.0f));
  // Garbage intensity where there is no return must not matter.
  depth(cv::Rect(0, 0, 10, 30)).setTo(0);
  RandomImage(10, 30, 6).convertTo(intensity(cv::Rect(0, 0, 10, 30)), CV_32F, 1.0 / 256);
  NmiOptions o;
  o.a_max = 256;
  int64_t n = 0;
  cv::Mat bgr;
  cv::Mat planes[3] = {gray, gray, gray};
  cv::merge(planes, 3, bgr);
  EXPECT_NEAR(ImageMapNmi(bgr, intensity, depth, o, &n), 2.0, 1e-9);
  EXPECT_EQ(n, 20 * 30);
}

TEST(Nmi, RejectsMismatchedInputs) {
  NmiOptions o;
  EXPECT_THROW(NormalizedMutualInformation(cv::Mat(10, 10, CV_8UC1), cv::Mat(10, 11, CV_8UC1), cv::Mat(), o), CheckError);
  EXPECT_THROW(NormalizedMutualInformation(cv::Mat(10, 10, CV_8UC3), cv::Mat(10, 10, CV_8UC1), cv::Mat(), o), CheckError);
  o.bins = 1;
  EXPECT_FALSE(o.Check().ok());
}

TEST(Nmi, DepthEdgesMarkDiscontinuitiesAndValidPixels) {
  cv::Mat depth(20, 20, CV_32FC1, cv::Scalar(2.0f));
  depth(cv::Rect(10, 0, 10, 20)).setTo(4.0f);  // a step at column 10
  depth.at<float>(5, 3) = 0;                   // a hole
  cv::Mat valid;
  const cv::Mat e = InverseDepthEdges(depth, &valid);
  EXPECT_GT(e.at<float>(10, 10), 0.5f);  // |Sobel| of the 1/2 - 1/4 step: 4 * 0.25 = 1
  EXPECT_EQ(e.at<float>(10, 5), 0.0f);
  EXPECT_EQ(valid.at<uint8_t>(5, 4), 0);  // next to the hole
  EXPECT_EQ(valid.at<uint8_t>(0, 5), 0);  // border
  EXPECT_EQ(valid.at<uint8_t>(10, 5), 255);
}

TEST(Nmi, MapIntensityRangeIsRobust) {
  PointCloud cloud;
  for (int i = 0; i < 1000; ++i) {
    cloud.xyz.emplace_back(0, 0, 0);
    cloud.intensity.push_back(static_cast<float>(i) / 999.0f * 100.0f);
  }
  cloud.intensity[0] = -1e6f;  // outliers do not stretch the range
  cloud.intensity[1] = 1e6f;
  double lo = 0, hi = 0;
  MapIntensityRange(cloud, &lo, &hi);
  EXPECT_NEAR(lo, 1.0, 0.5);
  EXPECT_NEAR(hi, 99.0, 0.5);
  cloud.intensity.clear();
  MapIntensityRange(cloud, &lo, &hi);
  EXPECT_EQ(lo, 0);
  EXPECT_EQ(hi, 1);
}

}  // namespace
}  // namespace camloc::localize
