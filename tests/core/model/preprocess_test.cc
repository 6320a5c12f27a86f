#include "core/model/preprocess.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace camloc::model {
namespace {

TEST(PreprocessTest, ShrinkingKeepsTheNearestSparseReturn) {
  cv::Mat d(8, 8, CV_32FC1, cv::Scalar(0));
  d.at<float>(1, 1) = 7.0f;  // lone return in the top-left 4x4 block
  d.at<float>(5, 6) = 3.0f;  // two returns in the bottom-right block: keep the nearer
  d.at<float>(6, 5) = 9.0f;
  d.at<float>(2, 6) = std::numeric_limits<float>::quiet_NaN();  // not a return
  d.at<float>(6, 1) = -1.0f;                                    // not a return
  const cv::Mat r = ResizeDepthKeepNearest(d, 2, 2);
  ASSERT_EQ(r.size(), cv::Size(2, 2));
  EXPECT_EQ(r.at<float>(0, 0), 7.0f);
  EXPECT_EQ(r.at<float>(1, 1), 3.0f);
  EXPECT_EQ(r.at<float>(0, 1), 0.0f);
  EXPECT_EQ(r.at<float>(1, 0), 0.0f);
}

TEST(PreprocessTest, EnlargingRepeatsPixels) {
  cv::Mat d = (cv::Mat_<float>(1, 2) << 2.0f, 0.0f);
  const cv::Mat r = ResizeDepthKeepNearest(d, 4, 2);
  for (int y = 0; y < 2; ++y) {
    EXPECT_EQ(r.at<float>(y, 0), 2.0f);
    EXPECT_EQ(r.at<float>(y, 1), 2.0f);
    EXPECT_EQ(r.at<float>(y, 2), 0.0f);
    EXPECT_EQ(r.at<float>(y, 3), 0.0f);
  }
}

TEST(PreprocessTest, DepthIsInverseDepthAndNoReturnStaysZero) {
  ModelConfig c;
  c.input_width = 4;
  c.input_height = 1;
  c.normalization.depth_near_m = 0.5;
  c.normalization.depth_far_m = 50.0;
  const cv::Mat d = (cv::Mat_<float>(1, 4) << 0.0f, 0.1f, 5.0f, 500.0f);
  const cv::Mat e = EncodeDepth(d, c);
  EXPECT_EQ(e.at<float>(0, 0), 0.0f);             // no return
  EXPECT_FLOAT_EQ(e.at<float>(0, 1), 1.0f);       // clamped to near
  EXPECT_FLOAT_EQ(e.at<float>(0, 2), 0.1f);       // 0.5 / 5
  EXPECT_FLOAT_EQ(e.at<float>(0, 3), 0.01f);      // clamped to far: 0.5 / 50
}

TEST(PreprocessTest, ColourPlanesAreNormalisedPerChannel) {
  ModelConfig c;
  c.input_width = 20;
  c.input_height = 10;
  const cv::Mat bgr(30, 60, CV_8UC3, cv::Scalar(0, 128, 255));
  const cv::Mat e = EncodeColor(bgr, c);
  ASSERT_EQ(e.size(), cv::Size(20, 10));
  const auto& n = c.normalization;
  const cv::Vec3f v = e.at<cv::Vec3f>(4, 7);
  EXPECT_NEAR(v[0], (0.0 - n.bgr_mean[0]) / n.bgr_std[0], 1e-5);
  EXPECT_NEAR(v[1], (128.0 / 255 - n.bgr_mean[1]) / n.bgr_std[1], 1e-5);
  EXPECT_NEAR(v[2], (1.0 - n.bgr_mean[2]) / n.bgr_std[2], 1e-5);

  std::vector<float> planes(4 * 20 * 10);
  WritePlanes(e, EncodeDepth(cv::Mat(10, 20, CV_32FC1, cv::Scalar(1.0f)), c), planes.data());
  EXPECT_FLOAT_EQ(planes[0 * 200 + 4 * 20 + 7], v[0]);
  EXPECT_FLOAT_EQ(planes[2 * 200 + 4 * 20 + 7], v[2]);
  EXPECT_FLOAT_EQ(planes[3 * 200 + 4 * 20 + 7], static_cast<float>(n.depth_near_m / 1.0));
}

TEST(PreprocessTest, IntensityFollowsTheReturnTheDepthKeeps) {
  ModelConfig c;
  c.input_width = 2;
  c.input_height = 2;
  c.normalization.intensity_scale = 100.0;
  cv::Mat d(8, 8, CV_32FC1, cv::Scalar(0));
  cv::Mat i(8, 8, CV_32FC1, cv::Scalar(90.0f));  // intensity where there is no return: ignored
  d.at<float>(5, 6) = 3.0f;  // bottom-right block: the nearer return's intensity is kept
  i.at<float>(5, 6) = 40.0f;
  d.at<float>(6, 5) = 9.0f;
  i.at<float>(6, 5) = 80.0f;
  d.at<float>(1, 1) = 7.0f;  // top-left: a bright return is clamped to 1
  i.at<float>(1, 1) = 250.0f;
  d.at<float>(2, 6) = 4.0f;  // top-right: NaN intensity becomes 0
  i.at<float>(2, 6) = std::numeric_limits<float>::quiet_NaN();
  cv::Mat dp, ip;
  EncodeDepthIntensity(d, i, c, &dp, &ip);
  ASSERT_EQ(ip.size(), cv::Size(2, 2));
  ASSERT_EQ(ip.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(ip.at<float>(1, 1), 0.4f);
  EXPECT_FLOAT_EQ(ip.at<float>(0, 0), 1.0f);
  EXPECT_EQ(ip.at<float>(0, 1), 0.0f);
  EXPECT_EQ(ip.at<float>(1, 0), 0.0f);  // no return
  EXPECT_GT(dp.at<float>(0, 1), 0.0f);  // the depth plane is EncodeDepth's
  const cv::Mat plain = EncodeDepth(d, c);
  EXPECT_EQ(cv::norm(dp, plain, cv::NORM_INF), 0.0);

  std::vector<float> planes(5 * 4);
  WritePlanes(EncodeColor(cv::Mat(2, 2, CV_8UC3, cv::Scalar(0, 0, 0)), c), dp, planes.data(), ip);
  EXPECT_FLOAT_EQ(planes[4 * 4 + 3], 0.4f);  // fifth plane, pixel (1, 1)
  EXPECT_FLOAT_EQ(planes[3 * 4 + 3], dp.at<float>(1, 1));
  EXPECT_THROW(EncodeDepthIntensity(d, cv::Mat(4, 4, CV_32FC1), c, &dp, &ip), CheckError);
}

TEST(PreprocessTest, WrongImageTypesBreakThePrecondition) {
  ModelConfig c;
  EXPECT_THROW(EncodeColor(cv::Mat(4, 4, CV_32FC3), c), CheckError);
  EXPECT_THROW(EncodeDepth(cv::Mat(4, 4, CV_16UC1), c), CheckError);
}

}  // namespace
}  // namespace camloc::model
