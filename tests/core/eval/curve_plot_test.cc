#include "core/eval/curve_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/io/image_io.h"
#include "tests/testing/testing.h"

namespace camloc::eval {
namespace {

namespace fs = std::filesystem;

class CurvePlotTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir("camloc-curve-plot"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  std::string dir_;
};

// Mean row of the pixels close to `color` in columns [c0, c1).
double MeanRowOfColor(const cv::Mat& img, const cv::Scalar& color, int c0, int c1, int* count) {
  double sum = 0;
  *count = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = c0; c < c1; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      const double d = std::abs(p[0] - color[0]) + std::abs(p[1] - color[1]) + std::abs(p[2] - color[2]);
      if (d < 40) {
        sum += r;
        ++*count;
      }
    }
  return *count ? sum / *count : -1;
}

TEST(NiceRangeTest, CoversTheDataWithRoundSteps) {
  AxisRange r = NiceRange(0.0, 9.3, 6);
  EXPECT_DOUBLE_EQ(r.lo, 0.0);
  EXPECT_DOUBLE_EQ(r.hi, 10.0);
  EXPECT_DOUBLE_EQ(r.step, 2.0);
  r = NiceRange(250, 6000, 8);  // steps of a training run
  EXPECT_LE(r.lo, 250);
  EXPECT_GE(r.hi, 6000);
  EXPECT_DOUBLE_EQ(r.step, 1000.0);
  r = NiceRange(0.0123, 0.0187, 6);
  EXPECT_LE(r.lo, 0.0123);
  EXPECT_GE(r.hi, 0.0187);
  const double k = r.step / std::pow(10.0, std::floor(std::log10(r.step)));
  EXPECT_TRUE(std::abs(k - 1) < 1e-9 || std::abs(k - 2) < 1e-9 || std::abs(k - 5) < 1e-9) << r.step;
  r = NiceRange(3.0, 3.0);  // a flat curve still gets a range
  EXPECT_LT(r.lo, 3.0);
  EXPECT_GT(r.hi, 3.0);
}

TEST_F(CurvePlotTest, ReadsNamedColumns) {
  const std::string p = Write("v.csv", "epoch,step,mean_pose_loss\n0,250,9.5\n1,500,7.25\r\n\n2,750,6\n");
  auto c = ReadCurveCsv(p, "step", "mean_pose_loss", "run");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->label, "run");
  ASSERT_EQ(c->x.size(), 3u);
  EXPECT_DOUBLE_EQ(c->x[1], 500);
  EXPECT_DOUBLE_EQ(c->y[1], 7.25);
  EXPECT_DOUBLE_EQ(c->y[2], 6);
}

TEST_F(CurvePlotTest, ErrorsNameFileLineAndField) {
  const std::string p = Write("bad.csv", "step,loss\n1,2\n2,x3\n");
  auto c = ReadCurveCsv(p, "step", "loss", "");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find(p + ":3"), std::string::npos) << c.message();
  EXPECT_NE(c.message().find("'loss'"), std::string::npos) << c.message();

  auto missing = ReadCurveCsv(p, "step", "mean_pose_loss", "");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("columns: step, loss"), std::string::npos) << missing.message();

  auto short_row = ReadCurveCsv(Write("short.csv", "a,b,c\n1,2,3\n4,5\n"), "a", "c", "");
  ASSERT_FALSE(short_row.ok());
  EXPECT_NE(short_row.message().find(":3: 2 fields"), std::string::npos) << short_row.message();

  EXPECT_FALSE(ReadCurveCsv(Write("empty.csv", ""), "a", "b", "").ok());
  EXPECT_FALSE(ReadCurveCsv(Write("header.csv", "a,b\n"), "a", "b", "").ok());
  EXPECT_FALSE(ReadCurveCsv(dir_ + "/none.csv", "a", "b", "").ok());
}

TEST_F(CurvePlotTest, CurvesAreDrawnWhereTheirValuesAre) {
  // Curve 0 falls from left to right, curve 1 rises; no labels, so no legend pixels.
  Curve falling{"", {0, 1, 2, 3, 4}, {10, 8, 6, 4, 2}};
  Curve rising{"", {0, 1, 2, 3, 4}, {2, 4, 6, 8, 10}};
  PlotOptions o;
  auto img = RenderCurvePlot({falling, rising}, o);
  ASSERT_TRUE(img.ok()) << img.message();
  ASSERT_EQ(img->cols, o.width);
  ASSERT_EQ(img->rows, o.height);
  ASSERT_EQ(img->type(), CV_8UC3);
  int n_left = 0, n_right = 0;
  const int third = img->cols / 3;
  const double fall_left = MeanRowOfColor(*img, CurveColor(0), 0, third, &n_left);
  const double fall_right = MeanRowOfColor(*img, CurveColor(0), 2 * third, img->cols, &n_right);
  ASSERT_GT(n_left, 50);
  ASSERT_GT(n_right, 50);
  EXPECT_LT(fall_left, fall_right - 100);  // rows grow downwards: high on the left
  const double rise_left = MeanRowOfColor(*img, CurveColor(1), 0, third, &n_left);
  const double rise_right = MeanRowOfColor(*img, CurveColor(1), 2 * third, img->cols, &n_right);
  EXPECT_GT(rise_left, rise_right + 100);
  EXPECT_NE(CurveColor(0), CurveColor(1));
}

TEST_F(CurvePlotTest, RejectsWhatCannotBeDrawn) {
  PlotOptions o;
  EXPECT_FALSE(RenderCurvePlot({}, o).ok());
  EXPECT_FALSE(RenderCurvePlot({Curve{"nan", {0, 1}, {NAN, NAN}}}, o).ok());
  EXPECT_FALSE(RenderCurvePlot({Curve{"mismatch", {0, 1, 2}, {1, 2}}}, o).ok());
  o.log_y = true;
  auto neg = RenderCurvePlot({Curve{"neg", {0, 1}, {1, -1}}}, o);
  ASSERT_FALSE(neg.ok());
  EXPECT_NE(neg.message().find("neg"), std::string::npos);
  EXPECT_TRUE(RenderCurvePlot({Curve{"pos", {0, 1, 2}, {100, 10, 1}}}, o).ok());
  o.width = 50;
  EXPECT_FALSE(RenderCurvePlot({Curve{"pos", {0, 1}, {1, 2}}}, o).ok());
}

TEST_F(CurvePlotTest, WritesAPngOfTheRequestedSize) {
  PlotOptions o;
  o.width = 640;
  o.height = 400;
  o.title = "test pose loss";
  o.x_label = "step";
  o.y_label = "loss";
  const std::string path = dir_ + "/plot.png";
  ASSERT_TRUE(WriteCurvePlot({Curve{"EnforceNet", {250, 500}, {9, 7}}, Curve{"PoseRegression", {250, 500}, {9.5, 8}}},
                             o, path)
                  .ok());
  auto img = io::ReadColorImage(path);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_EQ(img->cols, 640);
  EXPECT_EQ(img->rows, 400);
}

}  // namespace
}  // namespace camloc::eval
