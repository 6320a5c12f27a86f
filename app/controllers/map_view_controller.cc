#include "app/controllers/map_view_controller.h"

#include "app/session.h"
#include "widgets/map_view.h"

namespace camloc::app {

MapViewController::MapViewController(Session* session, widgets::MapView* view, QObject* parent)
    : QObject(parent), session_(session), view_(view) {
  connect(session_, &Session::MapChanged, this, &MapViewController::UpdateMap);
  connect(session_, &Session::SequenceChanged, this, &MapViewController::UpdateTrajectories);
  connect(session_, &Session::EstimatesChanged, this, &MapViewController::UpdateTrajectories);
  connect(session_, &Session::FrameChanged, this, &MapViewController::UpdateFrusta);
  connect(session_, &Session::FramePosesChanged, this, &MapViewController::UpdateFrusta);
}

QColor MapViewController::ColorFor(const std::string& name) {
  if (name == "ground truth") return QColor(60, 220, 90);
  if (name == "initial guess") return QColor(235, 60, 60);
  if (name.rfind("estimate", 0) == 0) return QColor(255, 160, 20);
  if (name.rfind("iteration", 0) == 0) return QColor(250, 230, 60);
  if (name.rfind("candidate", 0) == 0) return QColor(150, 150, 160);
  return QColor(200, 200, 255);
}

void MapViewController::UpdateMap() {
  view_->SetMap(session_->map());
  UpdateTrajectories();
}

void MapViewController::UpdateTrajectories() {
  view_->RemovePrefix("trajectory/");
  auto seq = session_->sequence();
  if (!seq) {
    view_->Render();
    return;
  }
  std::vector<Eigen::Vector3d> gt;
  for (const auto& p : seq->gt.poses) gt.push_back(p.translation());
  view_->SetTrajectory("trajectory/ground truth", gt, ColorFor("ground truth"));
  for (const auto& [name, est] : session_->estimates()) {
    std::vector<Eigen::Vector3d> pos;
    std::vector<double> err;
    for (size_t i = 0; i < est.world_from_camera.size(); ++i) {
      if (!est.world_from_camera[i]) continue;
      pos.push_back(est.world_from_camera[i]->translation());
      if (i < seq->gt.size())
        err.push_back((est.world_from_camera[i]->translation() - seq->gt.poses[i].translation()).norm());
    }
    if (err.size() != pos.size()) err.clear();
    view_->SetTrajectory("trajectory/" + name, pos, ColorFor("estimate"), err, 0.3);
  }
  UpdateFrusta();
}

void MapViewController::UpdateFrusta() {
  view_->RemovePrefix("frustum/");
  auto seq = session_->sequence();
  if (!seq) return;
  const PinholeCamera& cam = seq->calib.camera;
  const Pose* focus = nullptr;
  for (const auto& [name, pose] : session_->frame_poses()) {
    const bool candidate = name.rfind("candidate", 0) == 0;
    view_->SetFrustum("frustum/" + name, cam, pose, ColorFor(name), candidate ? 0.6 : 1.2,
                      candidate ? 1.0 : 2.5);
    if (!focus) focus = &pose;
  }
  if (focus) {
    view_->SetFocusPosition(focus->translation());
    if (view_->follow_camera()) view_->LookFrom(*focus);
  }
  view_->Render();
}

}  // namespace camloc::app
