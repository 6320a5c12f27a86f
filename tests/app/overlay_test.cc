#include "app/overlay.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace camloc::app {
namespace {

cv::Mat TestDepth() {
  cv::Mat d = cv::Mat::zeros(40, 60, CV_32F);
  d(cv::Rect(10, 10, 20, 20)).setTo(2.0f);   // near square
  d(cv::Rect(35, 5, 20, 30)).setTo(25.0f);   // far square
  return d;
}

TEST(OverlayTest, ColorizeDepthNearIsRedFarIsBlueNoneIsGrey) {
  const cv::Mat c = ColorizeDepth(TestDepth(), 1.0, 30.0);
  ASSERT_EQ(c.type(), CV_8UC3);
  const cv::Vec3b near = c.at<cv::Vec3b>(20, 20), far = c.at<cv::Vec3b>(20, 45), none = c.at<cv::Vec3b>(0, 0);
  EXPECT_GT(near[2], near[0]);  // red > blue
  EXPECT_GT(far[0], far[2]);    // blue > red
  EXPECT_EQ(none, cv::Vec3b(40, 40, 40));
}

TEST(OverlayTest, PointsModeChangesOnlyPixelsWithDepth) {
  cv::Mat rgb(40, 60, CV_8UC3, cv::Scalar(10, 200, 30));
  OverlayOptions o;
  o.mode = OverlayMode::kPoints;
  o.alpha = 1.0;
  const cv::Mat out = ComposeOverlay(rgb, TestDepth(), cv::Mat(), o);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 200, 30));
  EXPECT_NE(out.at<cv::Vec3b>(20, 20), cv::Vec3b(10, 200, 30));
  const cv::Mat c = ColorizeDepth(TestDepth(), o.min_depth_m, o.max_depth_m);
  EXPECT_EQ(out.at<cv::Vec3b>(20, 20), c.at<cv::Vec3b>(20, 20));
}

TEST(OverlayTest, CheckerboardAlternatesTiles) {
  cv::Mat rgb(40, 60, CV_8UC3, cv::Scalar(1, 2, 3));
  OverlayOptions o;
  o.mode = OverlayMode::kCheckerboard;
  o.checker_px = 10;
  const cv::Mat depth = cv::Mat(40, 60, CV_32F, cv::Scalar(5.0f));
  const cv::Mat out = ComposeOverlay(rgb, depth, cv::Mat(), o);
  const cv::Mat c = ColorizeDepth(depth, o.min_depth_m, o.max_depth_m);
  EXPECT_EQ(out.at<cv::Vec3b>(5, 5), cv::Vec3b(1, 2, 3));           // tile (0, 0): image
  EXPECT_EQ(out.at<cv::Vec3b>(5, 15), c.at<cv::Vec3b>(5, 15));      // tile (1, 0): depth
  EXPECT_EQ(out.at<cv::Vec3b>(15, 15), cv::Vec3b(1, 2, 3));         // tile (1, 1): image
}

TEST(OverlayTest, DifferenceIsZeroWhenIntensityMatchesTheImage) {
  cv::Mat gray(40, 60, CV_8U);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x) gray.at<uint8_t>(y, x) = static_cast<uint8_t>(x * 4);
  cv::Mat rgb;
  cv::cvtColor(gray, rgb, cv::COLOR_GRAY2BGR);
  cv::Mat intensity;
  gray.convertTo(intensity, CV_32F, 1.0 / 255.0);
  const cv::Mat depth(40, 60, CV_32F, cv::Scalar(3.0f));
  OverlayOptions o;
  o.mode = OverlayMode::kDifference;
  cv::Mat out = ComposeOverlay(rgb, depth, intensity, o);
  cv::Mat out_gray;
  cv::cvtColor(out, out_gray, cv::COLOR_BGR2GRAY);
  double mx;
  cv::minMaxLoc(out_gray, nullptr, &mx);
  EXPECT_LE(mx, 2.0);
  // A mismatching intensity shows up.
  cv::Mat flipped;
  cv::flip(intensity, flipped, 1);
  out = ComposeOverlay(rgb, depth, flipped, o);
  cv::cvtColor(out, out_gray, cv::COLOR_BGR2GRAY);
  cv::minMaxLoc(out_gray, nullptr, &mx);
  EXPECT_GT(mx, 200.0);
}

TEST(OverlayTest, DepthScaleWidensTheImage) {
  const cv::Mat c = ColorizeDepth(TestDepth(), 1.0, 30.0);
  const cv::Mat s = AddDepthScale(c, 1.0, 30.0);
  EXPECT_EQ(s.rows, c.rows);
  EXPECT_GT(s.cols, c.cols);
}

}  // namespace
}  // namespace camloc::app
