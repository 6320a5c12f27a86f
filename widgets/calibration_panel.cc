#include "widgets/calibration_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

using namespace QtCharts;

namespace camloc::widgets {

namespace {
const char* kAxisNames[CalibrationPanel::kAxes] = {"x", "y", "z", "roll", "pitch", "yaw"};
bool IsRotation(int axis) { return axis >= 3; }
// Sliders: +-1 m at 1 mm, +-10 deg at 0.01 deg.
constexpr int kSliderTicks = 1000;
double SliderUnit(int axis) { return IsRotation(axis) ? 0.01 : 0.001; }

// Small fonts and few ticks: the charts sit in a narrow dock.
void Compact(QChart* chart) {
  QFont f = chart->titleFont();
  f.setPointSizeF(8.5);
  chart->setTitleFont(f);
  QFont l = chart->legend()->font();
  l.setPointSizeF(7.5);
  chart->legend()->setFont(l);
  for (QAbstractAxis* a : chart->axes()) {
    QFont af = a->labelsFont();
    af.setPointSizeF(7);
    a->setLabelsFont(af);
    QFont tf = a->titleFont();
    tf.setPointSizeF(7.5);
    tf.setBold(false);
    a->setTitleFont(tf);
    if (auto* v = qobject_cast<QValueAxis*>(a)) v->setTickCount(5);
  }
}

void Rescale(QValueAxis* axis, double lo, double hi, double pad = 0.05) {
  if (!(hi > lo)) {
    lo -= 0.5 * std::max(1e-3, std::abs(lo) * 0.01);
    hi = lo + std::max(1e-3, std::abs(lo) * 0.02);
  }
  const double m = pad * (hi - lo);
  axis->setRange(lo - m, hi + m);
}
}  // namespace

CalibrationPanel::CalibrationPanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);

  // Correction of the extrinsic, camera frame.
  auto* edit_box = new QGroupBox(tr("Correction (camera frame)"), this);
  auto* grid = new QGridLayout(edit_box);
  grid->setVerticalSpacing(2);
  const char* tips[kAxes] = {"+x moves the points right (A / D)", "+y moves the points down (Q / E)",
                             "+z moves the scan forward (W / S)", "+roll tilts the points up (I / K)",
                             "+pitch swings the points right (J / L)", "+yaw turns the points about the optical axis (U / O)"};
  for (int i = 0; i < kAxes; ++i) {
    auto* label = new QLabel(kAxisNames[i], edit_box);
    spins_[i] = new QDoubleSpinBox(edit_box);
    spins_[i]->setRange(IsRotation(i) ? -180 : -10, IsRotation(i) ? 180 : 10);
    spins_[i]->setDecimals(IsRotation(i) ? 2 : 3);
    spins_[i]->setSuffix(IsRotation(i) ? QString::fromUtf8(" °") : QStringLiteral(" m"));
    spins_[i]->setKeyboardTracking(false);
    spins_[i]->setToolTip(tr(tips[i]));
    sliders_[i] = new QSlider(Qt::Horizontal, edit_box);
    sliders_[i]->setRange(-kSliderTicks, kSliderTicks);
    sliders_[i]->setToolTip(tr(tips[i]) + (IsRotation(i) ? tr("; slider range ±10°") : tr("; slider range ±1 m")));
    grid->addWidget(label, i, 0);
    grid->addWidget(spins_[i], i, 1);
    grid->addWidget(sliders_[i], i, 2);
    connect(spins_[i], QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this, i](double value) { Q_EMIT AxisEdited(i, value, false); });
    connect(sliders_[i], &QSlider::valueChanged, this, [this, i](int ticks) {
      const double value = ticks * SliderUnit(i);
      {
        QSignalBlocker b(spins_[i]);
        spins_[i]->setValue(value);
      }
      Q_EMIT AxisEdited(i, value, sliders_[i]->isSliderDown());
    });
  }
  grid->setColumnStretch(2, 1);
  absolute_ = new QLabel(edit_box);
  absolute_->setWordWrap(true);
  absolute_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  grid->addWidget(absolute_, kAxes, 0, 1, 3);
  v->addWidget(edit_box);

  auto* row = new QHBoxLayout();
  steps_ = new QComboBox(this);
  steps_->addItems({tr("fine: 1 cm / 0.1°"), tr("coarse: 10 cm / 1°")});
  steps_->setToolTip(tr("Step of the keys and spin-box arrows; Shift with a key takes the coarse step"));
  undo_ = new QPushButton(tr("Undo"), this);
  redo_ = new QPushButton(tr("Redo"), this);
  reset_ = new QPushButton(tr("Reset"), this);
  reset_->setToolTip(tr("Back to the calibration as read (undoable)"));
  blink_ = new QPushButton(tr("Blink"), this);
  blink_->setCheckable(true);
  blink_->setToolTip(tr("Show the original calibration instead of the edit (Space toggles, hold B)"));
  row->addWidget(steps_);
  row->addWidget(undo_);
  row->addWidget(redo_);
  row->addWidget(reset_);
  row->addWidget(blink_);
  v->addLayout(row);

  auto* view_row = new QHBoxLayout();
  color_ = new QComboBox(this);
  color_->addItems({tr("colour by depth"), tr("colour by intensity")});
  occlusion_ = new QCheckBox(tr("occlusion filter"), this);
  occlusion_->setToolTip(tr("Hide far points seen through the gaps of near ones"));
  radius_ = new QSpinBox(this);
  radius_->setRange(0, 4);
  radius_->setValue(1);
  radius_->setPrefix(tr("point radius "));
  radius_->setSuffix(tr(" px"));
  view_row->addWidget(color_);
  view_row->addWidget(occlusion_);
  view_row->addWidget(radius_);
  v->addLayout(view_row);

  // Scores.
  scores_ = new QLabel(this);
  scores_->setTextFormat(Qt::RichText);
  scores_->setToolTip(tr("NMI: normalised mutual information of grey level and LiDAR intensity, 1..2, higher is "
                         "better.\nedge: image gradient at the scan's depth edges, in multiples of chance (1 = random)."));
  v->addWidget(scores_);
  history_chart_ = new QChart();
  history_chart_->setTitle(tr("score as you edit"));
  history_chart_->legend()->setAlignment(Qt::AlignBottom);
  history_chart_->setMargins(QMargins(2, 2, 2, 2));
  history_x_ = new QValueAxis();
  history_x_->setTitleText(tr("edit"));
  history_x_->setLabelFormat("%d");
  history_nmi_ = new QValueAxis();
  history_nmi_->setTitleText("NMI");
  history_edge_ = new QValueAxis();
  history_edge_->setTitleText("edge");
  history_chart_->addAxis(history_x_, Qt::AlignBottom);
  history_chart_->addAxis(history_nmi_, Qt::AlignLeft);
  history_chart_->addAxis(history_edge_, Qt::AlignRight);
  history_nmi_->setLabelFormat("%.4f");
  history_edge_->setLabelFormat("%.2f");
  Compact(history_chart_);
  auto* history_view = new QChartView(history_chart_, this);
  history_view->setRenderHint(QPainter::Antialiasing);
  history_view->setMinimumHeight(175);
  v->addWidget(history_view, 1);

  // Auto-refine and sweeps.
  auto* job_box = new QGroupBox(tr("Auto-refine and sweeps"), this);
  auto* jf = new QGridLayout(job_box);
  method_ = new QComboBox(job_box);
  method_->addItems({"nmi", "edge", "combined"});
  method_->setToolTip(tr("Score maximised by Auto-refine and drawn by Sweep"));
  refine_ = new QPushButton(tr("Auto-refine"), job_box);
  refine_->setToolTip(tr("Nelder-Mead from the current edit (within 25 cm / 4°); one undo step"));
  cancel_ = new QPushButton(tr("Cancel"), job_box);
  cancel_->setEnabled(false);
  jf->addWidget(new QLabel(tr("score"), job_box), 0, 0);
  jf->addWidget(method_, 0, 1);
  jf->addWidget(refine_, 0, 2);
  jf->addWidget(cancel_, 0, 3);
  sweep_a_ = new QComboBox(job_box);
  sweep_b_ = new QComboBox(job_box);
  sweep_b_->addItem(tr("(one axis)"));
  for (const char* n : kAxisNames) {
    sweep_a_->addItem(n);
    sweep_b_->addItem(n);
  }
  sweep_a_->setCurrentIndex(5);
  range_a_ = new QDoubleSpinBox(job_box);
  range_b_ = new QDoubleSpinBox(job_box);
  for (QDoubleSpinBox* r : {range_a_, range_b_}) {
    r->setDecimals(2);
    r->setRange(0.01, 90);
    r->setValue(2.0);
    r->setPrefix(QString::fromUtf8("± "));
  }
  sweep_steps_ = new QSpinBox(job_box);
  sweep_steps_->setRange(3, 201);
  sweep_steps_->setValue(41);
  sweep_steps_->setSuffix(tr(" steps"));
  sweep_ = new QPushButton(tr("Sweep"), job_box);
  sweep_->setToolTip(tr("Score the extrinsic along one axis (or a grid of two) around the current edit"));
  jf->addWidget(new QLabel(tr("sweep"), job_box), 1, 0);
  jf->addWidget(sweep_a_, 1, 1);
  jf->addWidget(range_a_, 1, 2);
  jf->addWidget(sweep_steps_, 1, 3);
  jf->addWidget(new QLabel(tr("and"), job_box), 2, 0);
  jf->addWidget(sweep_b_, 2, 1);
  jf->addWidget(range_b_, 2, 2);
  jf->addWidget(sweep_, 2, 3);
  progress_ = new QProgressBar(job_box);
  progress_->setVisible(false);
  jf->addWidget(progress_, 3, 0, 1, 4);
  v->addWidget(job_box);

  sweep_chart_ = new QChart();
  sweep_chart_->setTitle(tr("cost landscape (last sweep)"));
  sweep_chart_->legend()->setAlignment(Qt::AlignBottom);
  sweep_chart_->setMargins(QMargins(2, 2, 2, 2));
  sweep_x_ = new QValueAxis();
  sweep_x_->setTitleText(tr("offset"));
  sweep_y_ = new QValueAxis();
  sweep_y_->setTitleText(tr("score"));
  sweep_chart_->addAxis(sweep_x_, Qt::AlignBottom);
  sweep_chart_->addAxis(sweep_y_, Qt::AlignLeft);
  sweep_x_->setLabelFormat("%.2f");
  sweep_y_->setLabelFormat("%.4f");
  Compact(sweep_chart_);
  auto* sweep_view = new QChartView(sweep_chart_, this);
  sweep_view->setRenderHint(QPainter::Antialiasing);
  sweep_view->setMinimumHeight(175);
  v->addWidget(sweep_view, 1);
  verdict_ = new QLabel(this);
  verdict_->setWordWrap(true);
  v->addWidget(verdict_);

  auto* save_row = new QHBoxLayout();
  format_ = new QComboBox(this);
  format_->addItems({"yaml", "kitti", "opencalib"});
  format_->setToolTip(tr("yaml: camloc calib.yaml; kitti: calib.txt; opencalib: <camera>-intrinsic.json + extrinsic"));
  save_ = new QPushButton(tr("Save as..."), this);
  save_row->addWidget(new QLabel(tr("format"), this));
  save_row->addWidget(format_, 1);
  save_row->addWidget(save_);
  v->addLayout(save_row);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  v->addWidget(status_);

  connect(steps_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int) {
    UpdateStepSizes();
    Q_EMIT CoarseChanged(coarse());
  });
  connect(undo_, &QPushButton::clicked, this, &CalibrationPanel::UndoRequested);
  connect(redo_, &QPushButton::clicked, this, &CalibrationPanel::RedoRequested);
  connect(reset_, &QPushButton::clicked, this, &CalibrationPanel::ResetRequested);
  connect(blink_, &QPushButton::toggled, this, [this](bool on) {
    blink_toggled_ = on;
    Q_EMIT BlinkChanged(on);
  });
  connect(refine_, &QPushButton::clicked, this, &CalibrationPanel::RefineRequested);
  connect(sweep_, &QPushButton::clicked, this, &CalibrationPanel::SweepRequested);
  connect(cancel_, &QPushButton::clicked, this, &CalibrationPanel::CancelRequested);
  connect(save_, &QPushButton::clicked, this, [this] { Q_EMIT SaveRequested(save_format()); });
  connect(color_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, &CalibrationPanel::OverlaySettingsChanged);
  connect(occlusion_, &QCheckBox::toggled, this, &CalibrationPanel::OverlaySettingsChanged);
  connect(radius_, QOverload<int>::of(&QSpinBox::valueChanged), this, &CalibrationPanel::OverlaySettingsChanged);
  connect(sweep_a_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int) { UpdateSweepRangeUnits(); });
  connect(sweep_b_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int) { UpdateSweepRangeUnits(); });
  UpdateStepSizes();
  UpdateSweepRangeUnits();
  SetHistory(false, {}, false, {}, false);
}

QString CalibrationPanel::KeyHelp() {
  return tr("Keys (click the image first; Shift = coarse): A/D x, Q/E y, W/S z, I/K roll, J/L pitch, U/O yaw; "
            "hold B: original, Space: blink on/off; Ctrl+Z undo, Ctrl+Y redo");
}

void CalibrationPanel::UpdateStepSizes() {
  const bool c = coarse();
  for (int i = 0; i < kAxes; ++i) spins_[i]->setSingleStep(IsRotation(i) ? (c ? 1.0 : 0.1) : (c ? 0.10 : 0.01));
}

void CalibrationPanel::UpdateSweepRangeUnits() {
  auto unit = [](int axis) { return IsRotation(axis) ? QString::fromUtf8(" °") : QStringLiteral(" m"); };
  const int a = sweep_a_->currentIndex(), b = sweep_b_->currentIndex() - 1;
  range_a_->setSuffix(unit(a));
  if (!IsRotation(a) && range_a_->value() > 1.0) range_a_->setValue(0.2);
  range_b_->setEnabled(b >= 0);
  if (b >= 0) {
    range_b_->setSuffix(unit(b));
    if (!IsRotation(b) && range_b_->value() > 1.0) range_b_->setValue(0.2);
  }
}

void CalibrationPanel::SetCorrection(const std::array<double, kAxes>& c) {
  for (int i = 0; i < kAxes; ++i) {
    QSignalBlocker bs(spins_[i]);
    spins_[i]->setValue(c[i]);
    if (!sliders_[i]->isSliderDown()) {
      QSignalBlocker bl(sliders_[i]);
      sliders_[i]->setValue(static_cast<int>(std::lround(std::clamp(c[i] / SliderUnit(i), -1.0 * kSliderTicks,
                                                                    1.0 * kSliderTicks))));
    }
  }
}

void CalibrationPanel::SetAbsolute(const QString& text) { absolute_->setText(text); }

void CalibrationPanel::SetHistory(bool can_undo, const QString& undo_label, bool can_redo, const QString& redo_label,
                                  bool modified) {
  undo_->setEnabled(can_undo);
  undo_->setToolTip(can_undo ? tr("Undo %1 (Ctrl+Z)").arg(undo_label) : tr("Nothing to undo"));
  redo_->setEnabled(can_redo);
  redo_->setToolTip(can_redo ? tr("Redo %1 (Ctrl+Y)").arg(redo_label) : tr("Nothing to redo"));
  reset_->setEnabled(modified);
}

void CalibrationPanel::SetBlink(bool on) {
  if (!blink_held_) blink_toggled_ = on;
  QSignalBlocker b(blink_);
  blink_->setChecked(on);
  blink_->setText(on ? tr("Blink: original") : tr("Blink"));
}

void CalibrationPanel::SetScores(double nmi, double edge, double nmi0, double edge0, bool showing_original) {
  auto delta = [](double now, double was) {
    const double d = now - was;
    const char* colour = d > 1e-9 ? "#1a8f2e" : d < -1e-9 ? "#c0392b" : "gray";
    return QStringLiteral("<span style='color:%1'>(%2%3)</span>").arg(colour, d >= 0 ? "+" : "").arg(d, 0, 'f', 4);
  };
  QString text = QStringLiteral("<b>%1</b> &nbsp; ").arg(showing_original ? tr("original") : tr("edited"));
  text += nmi > 0 ? QStringLiteral("NMI <b>%1</b> %2").arg(nmi, 0, 'f', 4).arg(delta(nmi, nmi0))
                  : tr("NMI n/a (no intensity)");
  text += QStringLiteral(" &nbsp; edge <b>%1</b> %2").arg(edge, 0, 'f', 3).arg(delta(edge, edge0));
  text += QStringLiteral("<br><span style='color:gray'>%1: NMI %2, edge %3</span>")
              .arg(tr("original"))
              .arg(nmi0, 0, 'f', 4)
              .arg(edge0, 0, 'f', 3);
  scores_->setText(text);
}

void CalibrationPanel::SetScoreHistory(const std::vector<QPointF>& nmi, const std::vector<QPointF>& edge) {
  history_chart_->removeAllSeries();
  auto add = [&](const QString& name, const std::vector<QPointF>& pts, QValueAxis* y, QColor colour) {
    auto* s = new QLineSeries();
    s->setName(name);
    s->setPen(QPen(colour, 2));
    s->setPointsVisible(pts.size() < 60);
    s->replace(QVector<QPointF>(pts.begin(), pts.end()));
    history_chart_->addSeries(s);
    s->attachAxis(history_x_);
    s->attachAxis(y);
    double lo = 1e300, hi = -1e300;
    for (const QPointF& p : pts) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    if (!pts.empty()) Rescale(y, lo, hi);
  };
  add("NMI", nmi, history_nmi_, QColor(31, 119, 180));
  add("edge", edge, history_edge_, QColor(255, 127, 14));
  double x0 = 0, x1 = 1;
  for (const auto* v : {&nmi, &edge})
    if (!v->empty()) x0 = v->front().x(), x1 = std::max(x1, v->back().x());
  x1 = std::max(x0 + 1, x1);
  history_x_->setRange(x0, x1);
  history_x_->setTickCount(static_cast<int>(std::clamp(x1 - x0 + 1, 2.0, 6.0)));
  history_points_ = static_cast<int>(std::max(nmi.size(), edge.size()));
}

void CalibrationPanel::SetSweep(const QString& x_title, const std::vector<SweepCurve>& curves, const QString& verdict) {
  sweep_chart_->removeAllSeries();
  sweep_x_->setTitleText(x_title);
  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  QPointF best(0, -1e300);
  for (size_t k = 0; k < curves.size(); ++k) {
    auto* s = new QLineSeries();
    s->setName(curves[k].name);
    s->replace(QVector<QPointF>(curves[k].points.begin(), curves[k].points.end()));
    sweep_chart_->addSeries(s);
    s->attachAxis(sweep_x_);
    s->attachAxis(sweep_y_);
    for (const QPointF& p : curves[k].points) {
      xlo = std::min(xlo, p.x()), xhi = std::max(xhi, p.x());
      ylo = std::min(ylo, p.y()), yhi = std::max(yhi, p.y());
      if (p.y() > best.y()) best = p;
    }
  }
  if (!curves.empty()) {
    // The current edit (offset 0) and the best score.
    auto* centre = new QLineSeries();
    centre->setName(tr("current"));
    centre->setPen(QPen(Qt::gray, 1, Qt::DashLine));
    centre->append(0, ylo);
    centre->append(0, yhi);
    auto* top = new QScatterSeries();
    top->setName(tr("best"));
    top->setMarkerSize(9);
    top->setColor(QColor(214, 39, 40));
    top->append(best);
    for (QAbstractSeries* s : std::initializer_list<QAbstractSeries*>{centre, top}) {
      sweep_chart_->addSeries(s);
      s->attachAxis(sweep_x_);
      s->attachAxis(sweep_y_);
    }
    Rescale(sweep_x_, xlo, xhi, 0.0);
    Rescale(sweep_y_, ylo, yhi);
  }
  sweep_curves_ = static_cast<int>(curves.size());
  verdict_->setText(verdict);
}

void CalibrationPanel::SetSaveFormat(const QString& format) {
  const int i = format_->findText(format);
  if (i >= 0) format_->setCurrentIndex(i);
}

void CalibrationPanel::SetBusy(bool busy) {
  refine_->setEnabled(!busy);
  sweep_->setEnabled(!busy);
  cancel_->setEnabled(busy);
  progress_->setVisible(busy);
  if (busy) {
    progress_->setRange(0, 0);
    progress_->setFormat(tr("working %p%"));
  }
}

void CalibrationPanel::SetProgress(qint64 done, qint64 total, const QString& what) {
  if (total > 0) {
    progress_->setRange(0, 1000);
    progress_->setValue(static_cast<int>(1000 * std::min(done, total) / total));
  }
  if (!what.isEmpty()) progress_->setFormat(what + " %p%");
}

void CalibrationPanel::SetStatus(const QString& text) { status_->setText(text); }

void CalibrationPanel::SetCoarse(bool c) {
  QSignalBlocker b(steps_);
  steps_->setCurrentIndex(c ? 1 : 0);
  UpdateStepSizes();
}

bool CalibrationPanel::coarse() const { return steps_->currentIndex() == 1; }
QString CalibrationPanel::save_format() const { return format_->currentText(); }
QString CalibrationPanel::score_method() const { return method_->currentText(); }
int CalibrationPanel::score_history_points() const { return history_points_; }
int CalibrationPanel::sweep_curves() const { return sweep_curves_; }
QString CalibrationPanel::scores_text() const { return scores_->text(); }

CalibSweepSettings CalibrationPanel::sweep_settings() const {
  CalibSweepSettings s;
  s.axis_a = sweep_a_->currentIndex();
  s.axis_b = sweep_b_->currentIndex() - 1;
  s.half_range_a = range_a_->value();
  s.half_range_b = range_b_->value();
  s.steps = sweep_steps_->value();
  return s;
}

void CalibrationPanel::SetSweepSettings(const CalibSweepSettings& s) {
  sweep_a_->setCurrentIndex(std::clamp(s.axis_a, 0, kAxes - 1));
  sweep_b_->setCurrentIndex(std::clamp(s.axis_b + 1, 0, kAxes));
  range_a_->setValue(s.half_range_a);
  range_b_->setValue(s.half_range_b);
  sweep_steps_->setValue(s.steps);
}

CalibOverlaySettings CalibrationPanel::overlay_settings() const {
  CalibOverlaySettings s;
  s.color = color_->currentIndex();
  s.occlusion_filter = occlusion_->isChecked();
  s.point_radius_px = radius_->value();
  return s;
}

bool CalibrationPanel::HandleKeyPress(QKeyEvent* e) {
  const bool ctrl = e->modifiers() & Qt::ControlModifier;
  const bool shift = e->modifiers() & Qt::ShiftModifier;
  if (ctrl) {
    if (e->key() == Qt::Key_Z && !shift) Q_EMIT UndoRequested();
    else if (e->key() == Qt::Key_Y || (e->key() == Qt::Key_Z && shift)) Q_EMIT RedoRequested();
    else return false;
    return true;
  }
  struct Binding {
    int key, axis, steps;
  };
  static const Binding kBindings[] = {
      {Qt::Key_A, 0, -1}, {Qt::Key_D, 0, +1}, {Qt::Key_Q, 1, -1}, {Qt::Key_E, 1, +1},
      {Qt::Key_W, 2, +1}, {Qt::Key_S, 2, -1}, {Qt::Key_I, 3, +1}, {Qt::Key_K, 3, -1},
      {Qt::Key_J, 4, -1}, {Qt::Key_L, 4, +1}, {Qt::Key_U, 5, -1}, {Qt::Key_O, 5, +1}};
  for (const Binding& b : kBindings)
    if (e->key() == b.key) {
      Q_EMIT NudgeRequested(b.axis, b.steps, shift || coarse());
      return true;
    }
  if (e->key() == Qt::Key_B) {
    if (!e->isAutoRepeat() && !blink_held_) {
      blink_held_ = true;
      Q_EMIT BlinkChanged(true);
    }
    return true;
  }
  if (e->key() == Qt::Key_Space) {
    if (!e->isAutoRepeat()) blink_->toggle();
    return true;
  }
  return false;
}

bool CalibrationPanel::HandleKeyRelease(QKeyEvent* e) {
  if (e->key() != Qt::Key_B) return false;
  if (!e->isAutoRepeat() && blink_held_) {
    blink_held_ = false;
    Q_EMIT BlinkChanged(blink_toggled_);
  }
  return true;
}

}  // namespace camloc::widgets
