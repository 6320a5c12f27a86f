// Per-frame error plots of every estimate against the ground truth, and its value head.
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
  Session* session_;
  widgets::ErrorPlots* plots_;
};

}  // namespace camloc::app
