#include "core/io/image_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "tests/core/io/io_test_util.h"
#include "tests/testing/testing.h"

namespace camloc::io {
namespace {

using camloc::testing::RealDataPath;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using test::TempDir;
using test::WriteText;

cv::Mat RandomImage(int rows, int cols, int type, uint64_t seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 255);
  return m;
}

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(ImageIo, RealKittiColourImage) {
  auto img = ReadColorImage(RealDataPath("kitti_object/image_2/000001.png"));
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_EQ(img->type(), CV_8UC3);
  EXPECT_EQ(img->cols, 1242);
  EXPECT_EQ(img->rows, 375);
  auto gray = ReadGrayImage(RealDataPath("kitti_object/image_2/000000.png"));
  ASSERT_TRUE(gray.ok()) << gray.message();
  EXPECT_EQ(gray->type(), CV_8UC1);
  EXPECT_EQ(gray->cols, 1224);
  EXPECT_EQ(gray->rows, 370);
}

TEST(ImageIo, ColourAndGreyRoundTrip) {
  TempDir dir;
  const cv::Mat colour = RandomImage(48, 64, CV_8UC3, 1);
  const cv::Mat grey = RandomImage(48, 64, CV_8UC1, 2);
  ASSERT_TRUE(WriteImage(dir.File("c.png"), colour).ok());
  ASSERT_TRUE(WriteImage(dir.File("g.png"), grey).ok());
  auto c = ReadColorImage(dir.File("c.png"));
  auto g = ReadGrayImage(dir.File("g.png"));
  ASSERT_TRUE(c.ok() && g.ok());
  EXPECT_TRUE(SameImage(*c, colour));
  EXPECT_TRUE(SameImage(*g, grey));
  EXPECT_THAT(dir.Files(), ::testing::UnorderedElementsAre("c.png", "g.png"));
  // A grey file read as colour: three equal channels.
  auto g3 = ReadColorImage(dir.File("g.png"));
  ASSERT_TRUE(g3.ok());
  EXPECT_EQ(g3->type(), CV_8UC3);
  EXPECT_EQ(g3->at<cv::Vec3b>(5, 7)[1], grey.at<uint8_t>(5, 7));
}

cv::Mat SampleDepth() {
  cv::Mat d(30, 40, CV_32FC1);
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) d.at<float>(r, c) = 0.5f + 0.0123f * (r * d.cols + c);
  d.at<float>(0, 0) = 0.0f;                                        // no return
  d.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();     // no return
  d.at<float>(2, 2) = 70.0f;                                       // beyond 65.535 m
  return d;
}

TEST(ImageIo, DepthPngIsMillimetres) {
  TempDir dir;
  const cv::Mat d = SampleDepth();
  ASSERT_TRUE(WriteDepth(dir.File("d.png"), d).ok());
  // On disk: 16-bit millimetres.
  const cv::Mat raw = cv::imread(dir.File("d.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<uint16_t>(0, 1), static_cast<uint16_t>(std::lround(d.at<float>(0, 1) * 1000)));
  EXPECT_EQ(raw.at<uint16_t>(2, 2), 65535);
  auto back = ReadDepth(dir.File("d.png"));
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_EQ(back->type(), CV_32FC1);
  EXPECT_EQ(back->at<float>(0, 0), 0.0f);
  EXPECT_EQ(back->at<float>(1, 1), 0.0f);
  EXPECT_NEAR(back->at<float>(2, 2), 65.535f, 1e-4);
  for (int r = 3; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c)
      ASSERT_NEAR(back->at<float>(r, c), d.at<float>(r, c), 0.0005 + 1e-6) << r << "," << c;
}

TEST(ImageIo, DepthTiffIsExactFloat) {
  TempDir dir;
  cv::Mat d = SampleDepth();
  d.at<float>(1, 1) = 3.25f;
  ASSERT_TRUE(WriteDepth(dir.File("d.tiff"), d).ok());
  auto back = ReadDepth(dir.File("d.tiff"));
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_TRUE(SameImage(*back, d));
  EXPECT_THAT(dir.Files(), ElementsAre("d.tiff"));
}

TEST(ImageIo, Errors) {
  TempDir dir;
  auto missing = ReadColorImage(dir.File("none.png"));
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.message(), HasSubstr("none.png: no such file"));

  const std::string empty = WriteText(dir.File("empty.png"), "");
  EXPECT_THAT(ReadGrayImage(empty).message(), HasSubstr("empty.png: empty file"));

  const std::string junk = WriteText(dir.File("junk.png"), "this is not a png");
  EXPECT_THAT(ReadColorImage(junk).message(), HasSubstr("junk.png: not an image OpenCV can decode"));

  // An 8-bit PNG is not a depth image.
  auto depth = ReadDepth(RealDataPath("kitti_object/image_2/000001.png"));
  ASSERT_FALSE(depth.ok());
  EXPECT_THAT(depth.message(), HasSubstr("is 8UC3, expected a 16-bit single-channel PNG"));

  EXPECT_THAT(ReadDepth(dir.File("d.jpg")).message(), HasSubstr("must be .png"));
  EXPECT_THAT(WriteDepth(dir.File("d.png"), cv::Mat(4, 4, CV_16UC1)).message(),
              HasSubstr("depth is 16UC1, expected 32FC1"));
  EXPECT_THAT(WriteImage(dir.File("x.png"), cv::Mat(4, 4, CV_32FC1)).message(),
              HasSubstr("expected 8-bit"));
  EXPECT_THAT(WriteImage(dir.File("x.unknownext"), RandomImage(4, 4, CV_8UC1, 3)).message(),
              HasSubstr("x.unknownext"));
  EXPECT_THAT(WriteImage(dir.File("no/dir/x.png"), RandomImage(4, 4, CV_8UC1, 3)).message(),
              HasSubstr("does not exist"));
  EXPECT_TRUE(dir.Files().size() == 2u);  // empty.png, junk.png: no temporaries left

  // Negative depth in a TIFF is a broken file.
  cv::Mat neg = cv::Mat::ones(3, 3, CV_32FC1);
  neg.at<float>(1, 2) = -1.0f;
  ASSERT_TRUE(cv::imwrite(dir.File("neg.tiff"), neg));
  EXPECT_THAT(ReadDepth(dir.File("neg.tiff")).message(), HasSubstr("negative depth -1.0"));
}

}  // namespace
}  // namespace camloc::io
