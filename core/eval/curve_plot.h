// Line plots of learning curves (e.g. test pose loss against training step for EnforceNet
// and PoseRegression, the paper's ablation figure), drawn with OpenCV into an image that
// can be written as PNG. No GUI toolkit; used by `camloc-cli plot`.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/base/status.h"

namespace camloc::eval {

struct Curve {
  std::string label;
  std::vector<double> x, y;  // same length; non-finite points are skipped when drawing
};

// Reads columns `x_column` and `y_column` of a CSV file with a header row (comma
// separated, as the trainer's validation.csv). Errors name the file, and the line and
// field of a value that is not a number; a missing column lists the columns there are.
Result<Curve> ReadCurveCsv(const std::string& path, const std::string& x_column, const std::string& y_column,
                           const std::string& label);

struct PlotOptions {
  int width = 900, height = 560;  // pixels, at least 200 x 150
  std::string title, x_label, y_label;
  bool log_y = false;  // logarithmic y axis (every drawn y must then be > 0)
  Status Check() const;
};

// The data range the axes cover: min/max of the finite points, widened a little, with
// "nice" tick steps (1, 2 or 5 x 10^k). Exposed for tests.
struct AxisRange {
  double lo = 0, hi = 1, step = 0.2;
};
AxisRange NiceRange(double lo, double hi, int target_ticks = 6);

// The colour (BGR) of curve i in a plot; the same i always gives the same colour.
cv::Scalar CurveColor(size_t i);

// Draws the curves with axes, ticks, labels and a legend on white. Fails when there is no
// finite point at all, when curves have x/y of different lengths, or (log_y) on y <= 0.
Result<cv::Mat> RenderCurvePlot(const std::vector<Curve>& curves, const PlotOptions& options);

// RenderCurvePlot, then writes the image (PNG by the file name's extension).
Status WriteCurvePlot(const std::vector<Curve>& curves, const PlotOptions& options, const std::string& path);

}  // namespace camloc::eval
