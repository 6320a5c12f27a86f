// Fills the RGB | depth | overlay panes for the current frame and the chosen pose.
// Rendering runs as a job; bursts of requests (dragging the timeline) are merged so at
// most one render is in flight and the last request always wins.
#pragma once

#include <QObject>
#include <opencv2/core.hpp>

#include "widgets/view_options.h"

namespace camloc::widgets {
class ImagePane;
class ViewOptions;
}  // namespace camloc::widgets

namespace camloc::app {

class Session;
class JobRunner;

class FrameViewController : public QObject {
  Q_OBJECT

 public:
  FrameViewController(Session* session, JobRunner* jobs, widgets::ViewOptions* options,
                      widgets::ImagePane* rgb, widgets::ImagePane* depth, widgets::ImagePane* overlay,
                      QObject* parent = nullptr);
  // Number of renders finished (tests wait on it).
  int renders_done() const { return renders_done_; }
  bool idle() const { return !in_flight_ && !pending_; }

 public Q_SLOTS:
  void Refresh();

 Q_SIGNALS:
  void Rendered();
  // The depth and intensity behind the panes, after each successful render: for frame
  // `frame` seen from pose `pose_name` of the map drawn by `renderer` (identity only).
  void DepthRendered(int frame, const QString& pose_name, const void* renderer, const cv::Mat& depth,
                     const cv::Mat& intensity);

 private:
  void UpdatePoseNames();
  void StartRender();
  Session* session_;
  JobRunner* jobs_;
  widgets::ViewOptions* options_;
  widgets::ImagePane *rgb_, *depth_, *overlay_;
  bool in_flight_ = false, pending_ = false;
  int renders_done_ = 0;
  int render_job_ = -1;
};

}  // namespace camloc::app
