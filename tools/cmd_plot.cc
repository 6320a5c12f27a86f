// `camloc-cli plot`: line plots of CSV columns as PNG, e.g. the test pose loss per step of
// an EnforceNet and a PoseRegression run (the ablation figure; see README).
#include <cstdio>

#include "core/eval/curve_plot.h"
#include "tools/command.h"

namespace camloc::cli {
namespace {

struct PlotArgs {
  std::vector<std::string> csv, labels;
  std::string x = "step", y = "mean_pose_loss", out, title, x_label, y_label;
  bool log_y = false;
  int width = 900, height = 560;
};

int RunPlot(const PlotArgs& a) {
  if (!a.labels.empty() && a.labels.size() != a.csv.size())
    return Fail(std::to_string(a.csv.size()) + " --csv files but " + std::to_string(a.labels.size()) +
                " --label values; give one label per file or none");
  std::vector<eval::Curve> curves;
  for (size_t i = 0; i < a.csv.size(); ++i) {
    auto c = eval::ReadCurveCsv(a.csv[i], a.x, a.y, a.labels.empty() ? a.csv[i] : a.labels[i]);
    if (!c.ok()) return Fail(c.message());
    curves.push_back(std::move(*c));
  }
  eval::PlotOptions o;
  o.width = a.width;
  o.height = a.height;
  o.title = a.title;
  o.x_label = a.x_label.empty() ? a.x : a.x_label;
  o.y_label = a.y_label.empty() ? a.y : a.y_label;
  o.log_y = a.log_y;
  if (Status s = eval::WriteCurvePlot(curves, o, a.out); !s.ok()) return Fail(s.message());
  for (const auto& c : curves) {
    std::printf("%s: %zu points, last %s = %g at %s = %g\n", c.label.c_str(), c.x.size(), a.y.c_str(), c.y.back(),
                a.x.c_str(), c.x.back());
  }
  std::printf("wrote %s\n", a.out.c_str());
  return kExitOk;
}

CommandRegistrar registrar("plot", 75, [](CLI::App& app) {
  app.description("Plot CSV columns (e.g. validation.csv of training runs) as a PNG line chart");
  auto a = std::make_shared<PlotArgs>();
  app.add_option("--csv", a->csv, "CSV file with a header row; repeat for several curves")->required();
  app.add_option("--label", a->labels, "Legend label of each --csv, in the same order");
  app.add_option("--x", a->x, "Column on the x axis")->capture_default_str();
  app.add_option("--y", a->y, "Column on the y axis")->capture_default_str();
  app.add_option("--out", a->out, "PNG file to write")->required();
  app.add_option("--title", a->title, "Title above the plot");
  app.add_option("--x-label", a->x_label, "x axis label (default: the column name)");
  app.add_option("--y-label", a->y_label, "y axis label (default: the column name)");
  app.add_flag("--log-y", a->log_y, "Logarithmic y axis");
  app.add_option("--width", a->width, "Image width, pixels")->capture_default_str();
  app.add_option("--height", a->height, "Image height, pixels")->capture_default_str();
  return [a] { return RunPlot(*a); };
});

}  // namespace
}  // namespace camloc::cli
