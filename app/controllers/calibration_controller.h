// The calibration debugger's controller: wires the CalibrationPanel and the overlay pane
// to a CalibSession. Loading, Auto-refine and sweeps run in the JobRunner (progress in the
// panel, Cancel stops them); overlay updates run on the GUI thread, merged so that a burst
// of edits (a slider drag, a held key) draws once per event-loop turn.
#pragma once

#include <QObject>
#include <QString>
#include <memory>

#include "app/calib_session.h"

namespace camloc::widgets {
class CalibrationPanel;
class ImagePane;
}  // namespace camloc::widgets

namespace camloc::app {

class JobRunner;

class CalibrationController : public QObject {
  Q_OBJECT

 public:
  CalibrationController(JobRunner* jobs, widgets::CalibrationPanel* panel, widgets::ImagePane* pane,
                        QObject* parent = nullptr);
  ~CalibrationController() override;

  // Reads the rig in the background; Opened() or a logged error follows.
  void Open(const CalibRigPaths& paths);
  void Nudge(calib::Axis axis, int steps, bool coarse);
  // Sets the whole correction of the calibration as read (one undo step).
  void SetCorrection(const calib::Correction& correction, const std::string& label = "set correction");
  void Undo();
  void Redo();
  void Reset();
  void SetBlink(bool showing_original);
  void AutoRefine();
  void Sweep();
  void Cancel();
  // Asks for a file name (a dialog), then SaveTo.
  void SaveAs(const QString& format);
  bool SaveTo(const QString& path, const QString& format);
  // Draws the overlay and the readouts now (normally merged through a zero timer).
  void UpdateViews();

  const CalibSession& session() const { return session_; }
  CalibSession& session() { return session_; }
  bool busy() const { return job_ >= 0; }
  double last_update_ms() const { return last_update_ms_; }
  int updates_done() const { return updates_done_; }

 Q_SIGNALS:
  void Opened();
  void Updated();
  // level: 0 info, 1 warning, 2 error.
  void Log(int level, const QString& message);

 private:
  void ScheduleUpdate();
  void ApplyOverlaySettings();
  void StartJob(const QString& name, std::function<std::function<void()>(Progress&)> work);

  JobRunner* jobs_;
  widgets::CalibrationPanel* panel_;
  widgets::ImagePane* pane_;
  CalibSession session_;
  int job_ = -1;
  bool update_pending_ = false;
  double last_update_ms_ = 0;
  int updates_done_ = 0;
};

}  // namespace camloc::app
