#include "app/session.h"

#include <algorithm>

#include "core/render/depth_renderer.h"

namespace camloc::app {

Session::Session(QObject* parent) : QObject(parent) {}
Session::~Session() = default;

void Session::SetMap(std::shared_ptr<const PointCloud> map_world,
                     std::shared_ptr<const render::DepthRenderer> renderer, const QString& path,
                     std::optional<double> manhattan_yaw_rad, const QString& manhattan_error) {
  map_ = std::move(map_world);
  renderer_ = std::move(renderer);
  map_path_ = path;
  manhattan_yaw_rad_ = manhattan_yaw_rad;
  manhattan_error_ = manhattan_error;
  Q_EMIT MapChanged();
}

void Session::SetSequence(std::shared_ptr<const SequenceData> sequence) {
  sequence_ = std::move(sequence);
  estimates_.clear();
  frame_ = 0;
  if (pending_frame_ && frame_count() > 0) {
    if (*pending_frame_ >= frame_count())
      Q_EMIT Log(1, tr("frame %1: the sequence has %2 frames; showing the last").arg(*pending_frame_).arg(frame_count()));
    frame_ = std::clamp(*pending_frame_, 0, frame_count() - 1);
    pending_frame_.reset();
  }
  ResetFramePoses();
  Q_EMIT SequenceChanged();
  Q_EMIT EstimatesChanged();
  Q_EMIT FrameChanged(frame_);
}

void Session::SetEstimate(const Estimate& estimate) {
  estimates_[estimate.name] = estimate;
  latest_estimate_ = estimate.name;
  ResetFramePoses();
  Q_EMIT EstimatesChanged();
}

const Estimate* Session::latest_estimate() const {
  const auto it = estimates_.find(latest_estimate_);
  return it == estimates_.end() ? nullptr : &it->second;
}

void Session::RemoveEstimate(const std::string& name) {
  if (estimates_.erase(name)) Q_EMIT EstimatesChanged();
}

void Session::SetFrame(int index) {
  if (frame_count() == 0) return;
  index = std::clamp(index, 0, frame_count() - 1);
  if (index == frame_) return;
  frame_ = index;
  ResetFramePoses();
  Q_EMIT FrameChanged(frame_);
}

void Session::SetModelPath(const QString& path) {
  model_path_ = path;
  Q_EMIT ModelChanged();
}

void Session::SetRefineModelPaths(const QStringList& paths) {
  refine_model_paths_ = paths;
  Q_EMIT RefineModelChanged();
}

void Session::AddRefineModelPath(const QString& path) {
  refine_model_paths_.append(path);
  Q_EMIT RefineModelChanged();
}

std::optional<Pose> Session::GroundTruth(int frame) const {
  if (!sequence_ || frame < 0 || frame >= static_cast<int>(sequence_->gt.size())) return std::nullopt;
  return sequence_->gt.poses[frame];
}

void Session::ResetFramePoses() {
  frame_poses_.clear();
  if (auto gt = GroundTruth(frame_)) frame_poses_.emplace_back("ground truth", *gt);
  for (const auto& [name, est] : estimates_)
    if (frame_ < static_cast<int>(est.world_from_camera.size()) && est.world_from_camera[frame_])
      frame_poses_.emplace_back("estimate: " + name, *est.world_from_camera[frame_]);
}

void Session::SetFramePose(const std::string& name, const Pose& world_from_camera) {
  for (auto& [n, p] : frame_poses_)
    if (n == name) {
      p = world_from_camera;
      Q_EMIT FramePosesChanged();
      return;
    }
  frame_poses_.emplace_back(name, world_from_camera);
  Q_EMIT FramePosesChanged();
}

void Session::RemoveFramePosesWithPrefix(const std::string& prefix) {
  const auto n = frame_poses_.size();
  frame_poses_.erase(std::remove_if(frame_poses_.begin(), frame_poses_.end(),
                                    [&](const auto& np) { return np.first.rfind(prefix, 0) == 0; }),
                     frame_poses_.end());
  if (n != frame_poses_.size()) Q_EMIT FramePosesChanged();
}

std::optional<Pose> Session::FramePose(const std::string& name) const {
  for (const auto& [n, p] : frame_poses_)
    if (n == name) return p;
  return std::nullopt;
}

}  // namespace camloc::app
