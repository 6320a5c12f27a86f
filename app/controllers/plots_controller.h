// Per-frame error plots of every estimate against the ground truth, and its value head; and
// the current frame's error after each of the localizer's iterations (its "initial guess"
// and "iteration <k>" frame poses).
#pragma once

#include <QObject>

namespace camloc::widgets {
class ErrorPlots;
}

namespace camloc::app {

class Session;

class PlotsController : public QObject {
  Q_OBJECT

 public:
  PlotsController(Session* session, widgets::ErrorPlots* plots, QObject* parent = nullptr);

 private:
  void Update();
  void UpdateIterations();
  Session* session_;
  widgets::ErrorPlots* plots_;
};

}  // namespace camloc::app
