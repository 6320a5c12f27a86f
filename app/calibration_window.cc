#include "app/calibration_window.h"

#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeyEvent>
#include <QPlainTextEdit>
#include <QScrollArea>
#include <QStatusBar>
#include <algorithm>

#include "app/controllers/calibration_controller.h"
#include "app/job_runner.h"
#include "widgets/calibration_panel.h"
#include "widgets/image_pane.h"

namespace camloc::app {

CalibrationWindow::CalibrationWindow(JobRunner* jobs, QWidget* parent) : QMainWindow(parent), jobs_(jobs) {
  setWindowTitle(tr("camloc — calibration debugger"));
  pane_ = new widgets::ImagePane(tr("Overlay"), this);
  pane_->setFocusPolicy(Qt::StrongFocus);  // the nudge keys work once the image has focus
  setCentralWidget(pane_);

  panel_ = new widgets::CalibrationPanel(this);
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(panel_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* dock = new QDockWidget(tr("Extrinsic"), this);
  dock->setObjectName("calibration");
  dock->setWidget(scroll);
  dock->setMinimumWidth(500);
  addDockWidget(Qt::RightDockWidgetArea, dock);

  log_ = new QPlainTextEdit(this);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(2000);
  auto* log_dock = new QDockWidget(tr("Log"), this);
  log_dock->setObjectName("calibration-log");
  log_dock->setWidget(log_);
  addDockWidget(Qt::BottomDockWidgetArea, log_dock);
  // The panel takes the full height on the right; the log sits under the image only.
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  setCorner(Qt::TopRightCorner, Qt::RightDockWidgetArea);
  resizeDocks({log_dock}, {360}, Qt::Vertical);
  resizeDocks({dock}, {540}, Qt::Horizontal);

  controller_ = new CalibrationController(jobs_, panel_, pane_, this);
  connect(controller_, &CalibrationController::Log, this, &CalibrationWindow::AppendLog);
  connect(controller_, &CalibrationController::Opened, this, [this] {
    setWindowTitle(tr("camloc — calibration debugger — %1")
                       .arg(QFileInfo(QString::fromStdString(controller_->session().data().paths.image)).fileName()));
    pane_->setFocus();
  });
  statusBar()->showMessage(widgets::CalibrationPanel::KeyHelp());
  resize(1600, 1000);
}

void CalibrationWindow::AppendLog(int level, const QString& message) {
  static const char* names[] = {"info", "warning", "error"};
  log_->appendPlainText(QStringLiteral("%1 [%2] %3")
                            .arg(QDateTime::currentDateTime().toString("HH:mm:ss"), names[std::clamp(level, 0, 2)], message));
  if (level >= 1) statusBar()->showMessage(message, 10000);
}

bool CalibrationWindow::SaveScreenshot(const QString& path) {
  const QImage img = grab().toImage();
  if (img.isNull() || !img.save(path)) {
    AppendLog(2, tr("could not write screenshot %1 (is the folder writable?)").arg(path));
    return false;
  }
  AppendLog(0, tr("screenshot written to %1").arg(path));
  return true;
}

void CalibrationWindow::keyPressEvent(QKeyEvent* e) {
  if (!panel_->HandleKeyPress(e)) QMainWindow::keyPressEvent(e);
}

void CalibrationWindow::keyReleaseEvent(QKeyEvent* e) {
  if (!panel_->HandleKeyRelease(e)) QMainWindow::keyReleaseEvent(e);
}

void CalibrationWindow::closeEvent(QCloseEvent* e) {
  controller_->Cancel();
  e->accept();
}

CalibrationWindow* CalibrationWindow::OpenWithDialogs(JobRunner* jobs, QWidget* parent) {
  CalibRigPaths p;
  p.image = QFileDialog::getOpenFileName(parent, tr("Calibration debugger: camera image"), {},
                                         tr("Images (*.png *.jpg *.jpeg *.bmp *.tif *.tiff)"))
                .toStdString();
  if (p.image.empty()) return nullptr;
  const QString dir = QFileInfo(QString::fromStdString(p.image)).dir().path();
  p.scan = QFileDialog::getOpenFileName(parent, tr("Calibration debugger: LiDAR scan (LiDAR frame)"), dir,
                                        tr("Point clouds (*.bin *.pcd *.ply)"))
               .toStdString();
  if (p.scan.empty()) return nullptr;
  p.calib = QFileDialog::getOpenFileName(parent, tr("Calibration debugger: calibration"), dir,
                                         tr("Calibrations (*.yaml *.yml *.txt *.json)"))
                .toStdString();
  if (p.calib.empty()) return nullptr;
  // An OpenCalib intrinsic file finds its extrinsic beside it (by the sensor names).
  auto* w = new CalibrationWindow(jobs, nullptr);
  w->setAttribute(Qt::WA_DeleteOnClose);
  w->show();
  w->controller()->Open(p);
  return w;
}

}  // namespace camloc::app
