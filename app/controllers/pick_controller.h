// Picking and measuring: a double-click in the 3-D view picks a map point (shown in the
// image panes where it falls for the pose being viewed); hovering over an image pixel
// highlights the map point drawn there in 3-D; two picks give a distance. Readouts
// (coordinates, range, intensity, pixel) go to InfoChanged.
#pragma once

#include <QObject>
#include <QString>
#include <opencv2/core.hpp>
#include <optional>

#include "app/picking.h"

namespace camloc::widgets {
class MapView;
class ImagePane;
class ViewOptions;
}  // namespace camloc::widgets

namespace camloc::app {

class Session;

class PickController : public QObject {
  Q_OBJECT

 public:
  PickController(Session* session, widgets::ViewOptions* options, widgets::MapView* map_view,
                 std::vector<widgets::ImagePane*> panes, QObject* parent = nullptr);

  // What a double-click on map point `index` does.
  void PickMapPoint(int64_t index);
  // What hovering pixel (x, y) of an image pane does ((-1, -1): left the image).
  void HoverPixel(int x, int y);
  void ClearPicks();
  // The rendering hover looks pixels up in (the frame view's: FrameViewController::
  // DepthRendered). Until it matches the viewed frame and pose, hovering finds nothing; a
  // hover that came too early is answered when it arrives.
  void SetDepth(int frame, const QString& pose_name, const void* renderer, const cv::Mat& depth,
                const cv::Mat& intensity);
  const Measurement& measurement() const { return measurement_; }
  const std::optional<PickedPoint>& hovered() const { return hovered_; }
  QString info() const { return info_; }
  // The pose the panes show (the view options' choice; ground truth when it is missing).
  std::optional<Pose> ViewedPose() const;

 Q_SIGNALS:
  void InfoChanged(const QString& text);

 private:
  bool DepthReady() const;  // the cached rendering is of the viewed frame, pose and map
  void UpdateViews();

  Session* session_;
  widgets::ViewOptions* options_;
  widgets::MapView* map_view_;
  std::vector<widgets::ImagePane*> panes_;
  Measurement measurement_;
  std::optional<PickedPoint> hovered_;
  QString info_;
  // Cache of the rendering hover looks pixels up in: valid for (frame, pose).
  cv::Mat depth_, intensity_;
  int cached_frame_ = -1;
  std::string cached_pose_;
  const void* cached_map_ = nullptr;
  std::optional<std::pair<int, int>> pending_hover_;
};

}  // namespace camloc::app
