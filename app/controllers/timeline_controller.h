// Connects the timeline to the Session's cursor: seeking, stepping, playback at a rate,
// and jumping to the worst frames of the current estimate.
#pragma once

#include <QObject>
#include <QTimer>

namespace camloc::widgets {
class Timeline;
}

namespace camloc::app {

class Session;

class TimelineController : public QObject {
  Q_OBJECT

 public:
  TimelineController(Session* session, widgets::Timeline* timeline, QObject* parent = nullptr);
  void Step(int delta);
  void TogglePlay();
  bool playing() const { return timer_.isActive(); }
  // Frames of the first estimate sorted by translation error, worst first.
  std::vector<int> WorstFrames() const;

 private:
  void JumpToNextWorst();
  Session* session_;
  widgets::Timeline* timeline_;
  QTimer timer_;
  int worst_rank_ = 0;
};

}  // namespace camloc::app
