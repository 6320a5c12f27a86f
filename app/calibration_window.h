// The calibration debugger's window: the live overlay of the scan on the image in the
// centre, the CalibrationPanel as a dock, a log dock and a status line. It only arranges;
// the CalibrationController does the work. Opened by `camloc --calibrate ...` or from the
// main window's Tools menu.
#pragma once

#include <QMainWindow>
#include <QString>

#include "app/calib_session.h"

class QPlainTextEdit;

namespace camloc::widgets {
class CalibrationPanel;
class ImagePane;
}  // namespace camloc::widgets

namespace camloc::app {

class JobRunner;
class CalibrationController;

class CalibrationWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit CalibrationWindow(JobRunner* jobs, QWidget* parent = nullptr);

  CalibrationController* controller() const { return controller_; }
  widgets::CalibrationPanel* panel() const { return panel_; }
  widgets::ImagePane* overlay_pane() const { return pane_; }
  bool SaveScreenshot(const QString& path);

  // Asks for the image, the scan and the calibration with file dialogs and opens them in a
  // new window (deleted on close). Null when the user cancelled.
  static CalibrationWindow* OpenWithDialogs(JobRunner* jobs, QWidget* parent);

 protected:
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;
  void closeEvent(QCloseEvent* e) override;

 private:
  void AppendLog(int level, const QString& message);

  JobRunner* jobs_;
  widgets::ImagePane* pane_;
  widgets::CalibrationPanel* panel_;
  QPlainTextEdit* log_;
  CalibrationController* controller_;
};

}  // namespace camloc::app
