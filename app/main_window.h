// Arranges the docks, panes and actions, and wires controllers to views. No logic of
// its own beyond that.
#pragma once

#include <string>
#include <QMainWindow>
#include <QString>

class QLabel;
class QListWidget;
class QPlainTextEdit;
class QProgressBar;
class QToolButton;
class QMenu;

namespace camloc::widgets {
class MapView;
class ImagePane;
class Timeline;
class ErrorPlots;
class ViewOptions;
class LocalizerPanel;
class AnnotationPanel;
}  // namespace camloc::widgets

namespace camloc::app {

class Session;
class JobRunner;
class OpenController;
class FrameViewController;
class MapViewController;
class TimelineController;
class PlotsController;
class LocalizerController;
class AnnotationController;
class PickController;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  MainWindow(Session* session, JobRunner* jobs, QWidget* parent = nullptr);

  OpenController* open_controller() const { return open_; }
  FrameViewController* frame_view() const { return frame_view_; }
  TimelineController* timeline_controller() const { return timeline_ctl_; }
  LocalizerController* localizer_controller() const { return localizer_ctl_; }
  widgets::MapView* map_view() const { return map_view_; }
  widgets::ImagePane* rgb_pane() const { return rgb_; }
  widgets::ImagePane* depth_pane() const { return depth_; }
  widgets::ImagePane* overlay_pane() const { return overlay_; }
  widgets::ErrorPlots* plots() const { return plots_; }
  widgets::LocalizerPanel* localizer_panel() const { return localizer_panel_; }
  widgets::ViewOptions* view_options() const { return view_options_; }
  widgets::AnnotationPanel* annotation_panel() const { return annotation_panel_; }
  AnnotationController* annotation_controller() const { return annotation_ctl_; }
  PickController* pick_controller() const { return pick_ctl_; }

  // "wide stage first" runs what this bundled far chain runs (its candidates and refine
  // iterations): "far" from the start, "side-far" beside the side chain. False for a name
  // that is not a bundled far chain (the settings stay).
  bool UseFarChain(const std::string& name);

  // pane: all | rgb | depth | overlay | map. False (with a log message) on failure.
  bool SaveScreenshot(const QString& path, const QString& pane = "all");

 protected:
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void closeEvent(QCloseEvent* e) override;

 private:
  void BuildMenus();
  void AppendLog(int level, const QString& message);
  void UpdateStatus();
  void UpdateRecentMenu();

  Session* session_;
  JobRunner* jobs_;
  OpenController* open_ = nullptr;
  FrameViewController* frame_view_ = nullptr;
  MapViewController* map_ctl_ = nullptr;
  TimelineController* timeline_ctl_ = nullptr;
  PlotsController* plots_ctl_ = nullptr;
  LocalizerController* localizer_ctl_ = nullptr;
  AnnotationController* annotation_ctl_ = nullptr;
  PickController* pick_ctl_ = nullptr;

  widgets::MapView* map_view_ = nullptr;
  widgets::ImagePane *rgb_ = nullptr, *depth_ = nullptr, *overlay_ = nullptr;
  widgets::Timeline* timeline_ = nullptr;
  widgets::ErrorPlots* plots_ = nullptr;
  widgets::LocalizerPanel* localizer_panel_ = nullptr;
  widgets::AnnotationPanel* annotation_panel_ = nullptr;
  widgets::ViewOptions* view_options_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QListWidget* sequences_ = nullptr;
  QLabel* status_files_ = nullptr;
  QLabel* status_frame_ = nullptr;
  QLabel* status_pick_ = nullptr;
  QProgressBar* job_progress_ = nullptr;
  QToolButton* job_cancel_ = nullptr;
  QMenu* recent_menu_ = nullptr;
};

}  // namespace camloc::app
