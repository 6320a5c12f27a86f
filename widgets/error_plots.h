// Per-frame error plots (Qt Charts): translation, rotation, per-axis parts, the value
// head's confidence and the start spread. Clicking a point asks for that frame.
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
  enum Chart { kTranslation = 0, kRotation = 1, kAxesTrans = 2, kAxesRot = 3, kValue = 4, kSpread = 5, kNumCharts };
  explicit ErrorPlots(QWidget* parent = nullptr);

  // Replaces the series `name` of chart `chart`; frames and values have equal sizes.
  void SetSeries(Chart chart, const QString& name, const std::vector<int>& frames,
                 const std::vector<double>& values);
  void ClearAll();
  void SetCursor(int frame);
  int series_count(Chart chart) const;
  // Brings chart `chart`'s tab to the front.
  void ShowChart(Chart chart);
  QtCharts::QChartView* chart_view(Chart chart) const { return charts_[chart].view; }

 Q_SIGNALS:
  void FrameClicked(int frame);

 private:
  struct ChartParts {
    QtCharts::QChartView* view = nullptr;
    QtCharts::QChart* chart = nullptr;
    QtCharts::QValueAxis* x = nullptr;
    QtCharts::QValueAxis* y = nullptr;
  };
  ChartParts charts_[kNumCharts];
  int cursor_ = -1;
  QTabWidget* tabs_ = nullptr;
};

}  // namespace camloc::widgets
