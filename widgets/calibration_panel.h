// The calibration debugger's dock: the camera-frame correction of the camera_from_lidar
// extrinsic (x, y, z in metres; roll, pitch, yaw in degrees, each a spin box and a slider),
// fine / coarse steps, Undo / Redo / Reset / Blink, Auto-refine with Cancel, a sweep of one
// or two axes, Save as, the score readout, a chart of the score as the user edits and a
// chart of the last sweep's cost landscape. A view: values in through setters, intents out
// as signals.
//
// Keys (HandleKeyPress, forwarded by the window; Shift = coarse step):
//   A / D  x -/+ (points move left / right)     J / L  pitch -/+ (swing left / right)
//   Q / E  y -/+ (points move up / down)        I / K  roll +/- (tilt up / down)
//   W / S  z +/- (forward / back)               U / O  yaw -/+ (turn in the image plane)
//   B (hold) show the original calibration      Space  blink on / off
//   Ctrl+Z undo, Ctrl+Shift+Z or Ctrl+Y redo
#pragma once

#include <QPointF>
#include <QString>
#include <QWidget>
#include <array>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QKeyEvent;
class QLabel;
class QProgressBar;
class QPushButton;
class QSlider;
class QSpinBox;

namespace QtCharts {
class QChart;
class QChartView;
class QValueAxis;
}  // namespace QtCharts

namespace camloc::widgets {

struct CalibSweepSettings {
  int axis_a = 5;       // 0..5: x y z roll pitch yaw
  int axis_b = -1;      // -1: one axis only
  double half_range_a = 2.0;  // metres or degrees, by axis
  double half_range_b = 2.0;
  int steps = 41;       // per axis
};

struct CalibOverlaySettings {
  int color = 0;        // 0 depth, 1 intensity
  bool occlusion_filter = false;
  int point_radius_px = 1;
};

// One curve of the sweep chart.
struct SweepCurve {
  QString name;
  std::vector<QPointF> points;  // (offset, score)
};

class CalibrationPanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kAxes = 6;
  explicit CalibrationPanel(QWidget* parent = nullptr);

  // The correction (x y z m, roll pitch yaw deg) shown in the spin boxes and sliders, and
  // the edited extrinsic's own values as a line of text.
  void SetCorrection(const std::array<double, kAxes>& correction);
  void SetAbsolute(const QString& text);
  void SetHistory(bool can_undo, const QString& undo_label, bool can_redo, const QString& redo_label, bool modified);
  void SetBlink(bool showing_original);
  // Scores of what is shown and of the original calibration (NMI <= 0: not available).
  void SetScores(double nmi, double edge, double nmi_original, double edge_original, bool showing_original);
  // The score history: x = edit number.
  void SetScoreHistory(const std::vector<QPointF>& nmi, const std::vector<QPointF>& edge);
  void SetSweep(const QString& x_title, const std::vector<SweepCurve>& curves, const QString& verdict);
  void SetSaveFormat(const QString& format);  // yaml | kitti | opencalib
  void SetBusy(bool busy);
  void SetProgress(qint64 done, qint64 total, const QString& what);
  void SetStatus(const QString& text);
  void SetCoarse(bool coarse);
  void SetSweepSettings(const CalibSweepSettings& settings);

  bool coarse() const;
  QString save_format() const;
  QString score_method() const;  // nmi | edge | combined: for Auto-refine and sweeps
  CalibSweepSettings sweep_settings() const;
  CalibOverlaySettings overlay_settings() const;
  int score_history_points() const;
  int sweep_curves() const;
  QString scores_text() const;

  // The keys above. True when the key was one of them.
  bool HandleKeyPress(QKeyEvent* e);
  bool HandleKeyRelease(QKeyEvent* e);
  static QString KeyHelp();

 Q_SIGNALS:
  // A spin box or slider value: the correction along `axis`. `dragging`: part of a slider
  // drag (one undo step for the whole drag).
  void AxisEdited(int axis, double value, bool dragging);
  void NudgeRequested(int axis, int steps, bool coarse);
  void CoarseChanged(bool coarse);
  void UndoRequested();
  void RedoRequested();
  void ResetRequested();
  void BlinkChanged(bool showing_original);
  void RefineRequested();
  void SweepRequested();
  void CancelRequested();
  void SaveRequested(const QString& format);
  void OverlaySettingsChanged();

 private:
  void UpdateStepSizes();
  void UpdateSweepRangeUnits();

  std::array<QDoubleSpinBox*, kAxes> spins_{};
  std::array<QSlider*, kAxes> sliders_{};
  QLabel* absolute_;
  QComboBox* steps_;
  QPushButton *undo_, *redo_, *reset_, *blink_;
  QComboBox* color_;
  QCheckBox* occlusion_;
  QSpinBox* radius_;
  QComboBox* method_;
  QPushButton *refine_, *sweep_, *cancel_, *save_;
  QComboBox *sweep_a_, *sweep_b_, *format_;
  QDoubleSpinBox *range_a_, *range_b_;
  QSpinBox* sweep_steps_;
  QProgressBar* progress_;
  QLabel* scores_;
  QLabel* status_;
  QLabel* verdict_;
  QtCharts::QChart* history_chart_;
  QtCharts::QValueAxis *history_x_, *history_nmi_, *history_edge_;
  QtCharts::QChart* sweep_chart_;
  QtCharts::QValueAxis *sweep_x_, *sweep_y_;
  int history_points_ = 0;
  int sweep_curves_ = 0;
  bool blink_held_ = false;  // B is down
  bool blink_toggled_ = false;  // the Blink button / Space state, restored when B is released
};

}  // namespace camloc::widgets
