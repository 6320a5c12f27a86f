// Per-frame error plots (Qt Charts): translation, rotation, per-axis parts, the value
// head's confidence and the start spread; clicking a point asks for that frame. And the
// current frame's errors per iteration of the localizer (from the guess on).
#pragma once

#include <QWidget>
#include <map>
#include <string>
#include <vector>

class QTabWidget;

namespace QtCharts {
class QChartView;
class QChart;
class QValueAxis;
}  // namespace QtCharts

namespace camloc::widgets {

class ErrorPlots : public QWidget {
  Q_OBJECT

 public:
  // One chart per quantity.
  // kSpread: the start spread of multi-start runs (how far the other starts ended, m).
  // kIterations: the current frame's E_trans (drawn in cm, left axis) and E_rot (deg, right axis)
  // after each iteration, 0 being the guess (SetIterations).
  enum Chart {
    kTranslation = 0,
    kRotation = 1,
    kAxesTrans = 2,
    kAxesRot = 3,
    kValue = 4,
    kSpread = 5,
    kIterations = 6,
    kNumCharts
  };
  explicit ErrorPlots(QWidget* parent = nullptr);

  // Replaces the series `name` of chart `chart`; frames and values have equal sizes.
  void SetSeries(Chart chart, const QString& name, const std::vector<int>& frames,
                 const std::vector<double>& values);
  // Replaces the kIterations chart's two series: element k is the error after iteration k
  // (0 = the guess) of frame `frame`; empty vectors clear it. ClearAll leaves it alone.
  void SetIterations(int frame, const std::vector<double>& trans_m, const std::vector<double>& rot_deg);
  // The kIterations chart's points of E_trans (which 0, metres) or E_rot (which 1, degrees).
  std::vector<double> iteration_values(int which) const;
  void ClearAll();
  void SetCursor(int frame);
  int series_count(Chart chart) const;
  // Brings chart `chart`'s tab to the front.
  void ShowChart(Chart chart);
  // The chart whose tab is in front.
  int current_chart() const;
  QtCharts::QChartView* chart_view(Chart chart) const { return charts_[chart].view; }

 Q_SIGNALS:
  void FrameClicked(int frame);
  // A point of the iterations tab clicked: iteration k (0 = the guess).
  void IterationClicked(int k);

 private:
  struct ChartParts {
    QtCharts::QChartView* view = nullptr;
    QtCharts::QChart* chart = nullptr;
    QtCharts::QValueAxis* x = nullptr;
    QtCharts::QValueAxis* y = nullptr;
    QtCharts::QValueAxis* y2 = nullptr;  // kIterations: E_rot's axis, on the right
  };
  ChartParts charts_[kNumCharts];
  int cursor_ = -1;
  QTabWidget* tabs_ = nullptr;
};

}  // namespace camloc::widgets
