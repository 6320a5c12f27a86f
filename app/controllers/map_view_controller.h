// Keeps the 3-D view in step with the Session: the map, the ground-truth and estimated
// trajectories (estimates coloured by their error), and the frusta of the current frame.
#pragma once

#include <QColor>
#include <QObject>
#include <string>

namespace camloc::widgets {
class MapView;
}

namespace camloc::app {

class Session;

class MapViewController : public QObject {
  Q_OBJECT

 public:
  MapViewController(Session* session, widgets::MapView* view, QObject* parent = nullptr);
  // Frustum colour of a named frame pose.
  static QColor ColorFor(const std::string& pose_name);

 private:
  void UpdateMap();
  void UpdateTrajectories();
  void UpdateFrusta();
  Session* session_;
  widgets::MapView* view_;
};

}  // namespace camloc::app
