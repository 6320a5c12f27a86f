#include "widgets/error_plots.h"

#include <QTabWidget>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

using namespace QtCharts;

namespace camloc::widgets {

ErrorPlots::ErrorPlots(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* tabs = tabs_ = new QTabWidget(this);
  layout->addWidget(tabs);
  const char* titles[kNumCharts] = {"translation error (m)", "rotation error (deg)",
                                    "|x|, |y|, |z| error (m)", "|roll|, |pitch|, |yaw| error (deg)",
                                    "value head V", "start spread (m): how far the other starts ended",
                                    "localize a frame to see its iterations"};
  const char* tab_names[kNumCharts] = {"E_trans", "E_rot", "x y z", "roll pitch yaw", "value", "starts", "iterations"};
  for (int i = 0; i < kNumCharts; ++i) {
    auto& c = charts_[i];
    c.chart = new QChart();
    c.chart->setTitle(titles[i]);
    c.chart->legend()->setAlignment(Qt::AlignBottom);
    c.x = new QValueAxis();
    c.x->setTitleText("frame");
    c.x->setLabelFormat("%d");
    c.y = new QValueAxis();
    c.chart->addAxis(c.x, Qt::AlignBottom);
    c.chart->addAxis(c.y, Qt::AlignLeft);
    if (i == kIterations) {
      c.x->setTitleText("iteration");
      c.y->setTitleText("E_trans (cm)");  // short labels for a narrow dock
      c.y->setLabelFormat("%.0f");
      c.y2 = new QValueAxis();
      c.y2->setTitleText("E_rot (deg)");
      c.y2->setLabelFormat("%.2g");
      c.chart->addAxis(c.y2, Qt::AlignRight);
    }
    c.view = new QChartView(c.chart);
    c.view->setRenderHint(QPainter::Antialiasing);
    tabs->addTab(c.view, tab_names[i]);
  }
}

void ErrorPlots::ShowChart(Chart chart) {
  if (tabs_) tabs_->setCurrentIndex(static_cast<int>(chart));
}

int ErrorPlots::current_chart() const { return tabs_ ? tabs_->currentIndex() : 0; }

void ErrorPlots::SetSeries(Chart chart, const QString& name, const std::vector<int>& frames,
                           const std::vector<double>& values) {
  auto& c = charts_[chart];
  for (QAbstractSeries* s : c.chart->series())
    if (s->name() == name) {
      c.chart->removeSeries(s);
      delete s;
    }
  auto* series = new QLineSeries();
  series->setName(name);
  const size_t n = std::min(frames.size(), values.size());
  QVector<QPointF> pts;
  pts.reserve(static_cast<int>(n));
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(values[i])) pts.append(QPointF(frames[i], values[i]));
  series->replace(pts);
  c.chart->addSeries(series);
  series->attachAxis(c.x);
  series->attachAxis(c.y);
  connect(series, &QLineSeries::clicked, this,
          [this](const QPointF& p) { Q_EMIT FrameClicked(static_cast<int>(std::lround(p.x()))); });
  // Rescale over every series of the chart.
  double xmax = 1, ymin = 0, ymax = 1e-9;
  bool first = true;
  for (QAbstractSeries* s : c.chart->series())
    for (const QPointF& p : static_cast<QLineSeries*>(s)->pointsVector()) {
      xmax = std::max(xmax, p.x());
      if (first) ymin = ymax = p.y(), first = false;
      ymin = std::min(ymin, p.y());
      ymax = std::max(ymax, p.y());
    }
  c.x->setRange(0, xmax);
  if (chart != kValue) ymin = 0;
  c.y->setRange(ymin, ymax + 0.05 * (ymax - ymin + 1e-9));
}

void ErrorPlots::SetIterations(int frame, const std::vector<double>& trans_m, const std::vector<double>& rot_deg) {
  auto& c = charts_[kIterations];
  c.chart->removeAllSeries();
  if (trans_m.empty() && rot_deg.empty()) {
    c.chart->setTitle(tr("localize a frame to see its iterations"));
    return;
  }
  c.chart->setTitle(tr("frame %1 by iteration").arg(frame));
  const auto add = [&](const std::vector<double>& values, double scale, const QString& name, QValueAxis* axis) {
    auto* series = new QLineSeries();
    series->setName(name);
    QVector<QPointF> pts;
    double top = 1e-9;
    for (size_t k = 0; k < values.size(); ++k)
      if (std::isfinite(values[k])) {
        pts.append(QPointF(static_cast<double>(k), scale * values[k]));
        top = std::max(top, scale * values[k]);
      }
    series->setPointsVisible(true);
    series->replace(pts);
    c.chart->addSeries(series);
    series->attachAxis(c.x);
    series->attachAxis(axis);
    axis->setRange(0, 1.05 * top);
    connect(series, &QLineSeries::clicked, this,
            [this](const QPointF& p) { Q_EMIT IterationClicked(static_cast<int>(std::lround(p.x()))); });
  };
  add(trans_m, 100, tr("E_trans"), c.y);
  add(rot_deg, 1, tr("E_rot"), c.y2);
  c.x->setRange(0, std::max<double>(1, static_cast<double>(std::max(trans_m.size(), rot_deg.size())) - 1));
}

std::vector<double> ErrorPlots::iteration_values(int which) const {
  std::vector<double> out;
  const auto series = charts_[kIterations].chart->series();
  if (which < 0 || which >= series.size()) return out;
  const double scale = which == 0 ? 0.01 : 1.0;  // E_trans is drawn in centimetres
  for (const QPointF& p : static_cast<QLineSeries*>(series[which])->pointsVector()) out.push_back(scale * p.y());
  return out;
}

void ErrorPlots::ClearAll() {
  for (int i = 0; i < kNumCharts; ++i)
    if (i != kIterations) charts_[i].chart->removeAllSeries();
}

void ErrorPlots::SetCursor(int frame) { cursor_ = frame; }

int ErrorPlots::series_count(Chart chart) const {
  return static_cast<int>(charts_[chart].chart->series().size());
}

}  // namespace camloc::widgets
