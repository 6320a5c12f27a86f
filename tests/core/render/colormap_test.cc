#include "core/render/colormap.h"

#include <gtest/gtest.h>

#include "core/base/status.h"

namespace camloc::render {
namespace {

TEST(DepthPreview, ColoursDrawnPixelsNearRedFarBlueAndLeavesEmptyBlack) {
  cv::Mat d(120, 160, CV_32FC1, cv::Scalar(0));
  d.at<float>(10, 10) = 2.0f;
  d.at<float>(20, 20) = 10.0f;
  d.at<float>(30, 30) = 6.0f;
  PreviewOptions opt;
  opt.min_m = 2;
  opt.max_m = 10;
  opt.scale_bar = false;
  const cv::Mat p = DepthPreview(d, opt);
  ASSERT_EQ(p.type(), CV_8UC3);
  ASSERT_EQ(p.size(), d.size());
  EXPECT_EQ(p.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  const cv::Vec3b near = p.at<cv::Vec3b>(10, 10), far = p.at<cv::Vec3b>(20, 20);
  EXPECT_EQ(near, DepthColor(2.0, 2, 10));
  EXPECT_EQ(far, DepthColor(10.0, 2, 10));
  EXPECT_GT(near[2], near[0]);  // red over blue
  EXPECT_GT(far[0], far[2]);    // blue over red
  EXPECT_EQ(p.at<cv::Vec3b>(30, 30), DepthColor(6.0, 2, 10));
  EXPECT_EQ(cv::countNonZero(p.reshape(1) > 0) > 0, true);
}

TEST(DepthPreview, ScaleBarAddsAStripAndAutomaticRangeUsesPercentiles) {
  cv::Mat d(200, 320, CV_32FC1, cv::Scalar(0));
  for (int x = 0; x < 320; ++x) d.at<float>(100, x) = 1.0f + x * 0.1f;  // 1 .. 32.9 m
  double lo, hi;
  PreviewRange(d, {}, &lo, &hi);
  EXPECT_NEAR(lo, 1.0 + 6 * 0.1, 1e-4);    // 2nd percentile of 320 values: index 6
  EXPECT_NEAR(hi, 1.0 + 313 * 0.1, 1e-4);  // 98th: index 313
  const cv::Mat p = DepthPreview(d);
  ASSERT_EQ(p.cols, 320);
  ASSERT_EQ(p.rows, 200 + 25);
  // The bar runs from the near colour on the left to the far colour on the right.
  const int y = 202 + 2;
  EXPECT_EQ(p.at<cv::Vec3b>(y, 8), DepthColor(lo, lo, hi));
  EXPECT_EQ(p.at<cv::Vec3b>(y, 311), DepthColor(hi, lo, hi));
  EXPECT_THROW(DepthPreview(cv::Mat(4, 4, CV_8UC1)), CheckError);
  // Nothing drawn: a valid range all the same.
  PreviewRange(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0)), {}, &lo, &hi);
  EXPECT_LT(lo, hi);
}

}  // namespace
}  // namespace camloc::render
