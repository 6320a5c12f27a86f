// The application's state: the map, the open sequence, the trajectories, and one cursor
// (the current frame) that every view follows. Views never hold state of their own; they
// read it from here when the Session says something changed.
#pragma once

#include <QObject>
#include <QString>
#include <QStringList>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/point_cloud.h"
#include "core/geometry/trajectory.h"
#include "core/io/calibration_io.h"

namespace camloc::render {
class DepthRenderer;
}

namespace camloc::app {

// One camera sequence: images with ground-truth poses (world_from_camera) and calibration.
struct SequenceData {
  std::string dir;    // the sequence folder
  std::string name;   // e.g. "T0_J1_K0"
  io::Calibration calib;
  Trajectory gt;      // world_from_camera, one pose per image (may be empty: no ground truth)
  std::vector<std::string> image_paths;
  size_t size() const { return image_paths.size(); }
};

// An estimated trajectory with its per-frame results, aligned by frame index.
struct Estimate {
  std::string name;                 // "enforcenet", "file:est.tum"
  std::vector<std::optional<Pose>> world_from_camera;  // per frame; empty where not run
  std::vector<double> value;        // value head per frame (NaN when none)
  // Multi-start runs (localizer dock's Starts > 1): how far the other starts' ends lie
  // from the estimate, metres, per frame (NaN when none; empty for single-start runs).
  std::vector<double> start_spread_m;
};

class Session : public QObject {
  Q_OBJECT

 public:
  explicit Session(QObject* parent = nullptr);
  ~Session() override;

  // Setters are called on the GUI thread with data loaded by a job.
  // The renderer is built by the loading job (building its index takes time).
  // `manhattan_yaw_rad`: the turn about z of the directions the map is built along
  // (core/map/manhattan_axes.h), found by the loading job; none when it has none, with the
  // reason in `manhattan_error`.
  void SetMap(std::shared_ptr<const PointCloud> map_world,
              std::shared_ptr<const render::DepthRenderer> renderer, const QString& path,
              std::optional<double> manhattan_yaw_rad, const QString& manhattan_error);
  void SetSequence(std::shared_ptr<const SequenceData> sequence);
  void SetEstimate(const Estimate& estimate);
  void RemoveEstimate(const std::string& name);
  void SetFrame(int index);
  // The next sequence set opens at this frame instead of 0 (`camloc --frame N`), once; past
  // the sequence's end it opens at the last frame and logs a warning that says so.
  void ShowFrameWhenOpened(int index) { pending_frame_ = index; }
  void SetDatasetRoot(const QString& root) { dataset_root_ = root; }
  void SetModelPath(const QString& path);
  // The refine stages' models, in order (each runs from the estimate of the one before):
  // Set replaces them (one RefineModelChanged for the whole list), Add appends a stage.
  void SetRefineModelPaths(const QStringList& paths);
  void AddRefineModelPath(const QString& path);

  std::shared_ptr<const PointCloud> map() const { return map_; }
  std::shared_ptr<const render::DepthRenderer> renderer() const { return renderer_; }
  std::shared_ptr<const SequenceData> sequence() const { return sequence_; }
  const std::map<std::string, Estimate>& estimates() const { return estimates_; }
  // The estimate set last (SetEstimate), or null when it was removed or none is set.
  const Estimate* latest_estimate() const;
  int frame() const { return frame_; }
  int frame_count() const { return sequence_ ? static_cast<int>(sequence_->size()) : 0; }
  const QString& map_path() const { return map_path_; }
  // The map's Manhattan axes (turn about z, radians): what the Manhattan rotation stage needs.
  const std::optional<double>& manhattan_yaw_rad() const { return manhattan_yaw_rad_; }
  const QString& manhattan_error() const { return manhattan_error_; }
  const QString& dataset_root() const { return dataset_root_; }
  const QString& model_path() const { return model_path_; }
  const QStringList& refine_model_paths() const { return refine_model_paths_; }
  // Ground-truth pose of the current frame, if any.
  std::optional<Pose> GroundTruth(int frame) const;

  // Named world_from_camera poses of the current frame that the views can show: "ground
  // truth" and one per estimate are set on every frame change; the localizer adds
  // "initial guess", "iteration <k>" and "candidate <k>". Ordered by insertion.
  void SetFramePose(const std::string& name, const Pose& world_from_camera);
  void RemoveFramePosesWithPrefix(const std::string& prefix);
  const std::vector<std::pair<std::string, Pose>>& frame_poses() const { return frame_poses_; }
  std::optional<Pose> FramePose(const std::string& name) const;

 Q_SIGNALS:
  void MapChanged();
  void SequenceChanged();
  void EstimatesChanged();
  void FrameChanged(int frame);
  void ModelChanged();
  void RefineModelChanged();
  void FramePosesChanged();
  // level: 0 info, 1 warning, 2 error.
  void Log(int level, const QString& message);

 private:
  std::shared_ptr<const PointCloud> map_;
  std::shared_ptr<const render::DepthRenderer> renderer_;
  std::shared_ptr<const SequenceData> sequence_;
  std::map<std::string, Estimate> estimates_;
  std::string latest_estimate_;
  QString map_path_, dataset_root_, model_path_;
  std::optional<double> manhattan_yaw_rad_;
  QString manhattan_error_;
  QStringList refine_model_paths_;
  int frame_ = 0;
  std::optional<int> pending_frame_;
  std::vector<std::pair<std::string, Pose>> frame_poses_;
  void ResetFramePoses();
};

}  // namespace camloc::app
