#include "app/controllers/plots_controller.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>

#include "app/session.h"
#include "widgets/error_plots.h"

namespace camloc::app {

PlotsController::PlotsController(Session* session, widgets::ErrorPlots* plots, QObject* parent)
    : QObject(parent), session_(session), plots_(plots) {
  connect(session_, &Session::EstimatesChanged, this, &PlotsController::Update);
  connect(session_, &Session::SequenceChanged, this, &PlotsController::Update);
  connect(plots_, &widgets::ErrorPlots::FrameClicked, session_, &Session::SetFrame);
  connect(session_, &Session::FramePosesChanged, this, &PlotsController::UpdateIterations);
  connect(session_, &Session::FrameChanged, this, &PlotsController::UpdateIterations);
  UpdateIterations();
}

void PlotsController::UpdateIterations() {
  using P = widgets::ErrorPlots;
  const int frame = session_->frame();
  const std::optional<Pose> gt = session_->GroundTruth(frame);
  // Iteration k's pose at [k], the guess at [0].
  // The names LocalizerController::ShowIterations gives them.
  static const std::string kIteration = "iteration ";
  std::map<int, Pose> by_iteration;
  for (const auto& [name, pose] : session_->frame_poses()) {
    if (name == "initial guess") {
      by_iteration[0] = pose;
    } else if (name.rfind(kIteration, 0) == 0) {
      const int k = std::atoi(name.c_str() + kIteration.size());
      if (k > 0) by_iteration[k] = pose;
    }
  }
  std::vector<double> trans, rot;
  if (gt && !by_iteration.empty()) {
    const int last = by_iteration.rbegin()->first;
    trans.assign(static_cast<size_t>(last) + 1, std::nan(""));
    rot.assign(static_cast<size_t>(last) + 1, std::nan(""));
    for (const auto& [k, pose] : by_iteration) {
      const PoseError e = ComputePoseError(pose, *gt);
      trans[static_cast<size_t>(k)] = e.trans_m;
      rot[static_cast<size_t>(k)] = e.rot_deg();
    }
  }
  const bool had = !plots_->iteration_values(0).empty();
  plots_->SetIterations(frame, trans, rot);
  // With no sequence run to plot, the frame's iterations are what there is to see.
  if (!had && !trans.empty() && plots_->series_count(P::kTranslation) == 0) plots_->ShowChart(P::kIterations);
}

void PlotsController::Update() {
  using P = widgets::ErrorPlots;
  plots_->ClearAll();
  auto seq = session_->sequence();
  if (!seq) return;
  for (const auto& [name, est] : session_->estimates()) {
    std::vector<int> frames, vframes, sframes;
    std::vector<double> et, er, ex, ey, ez, eroll, epitch, eyaw, value, spread;
    for (size_t i = 0; i < est.world_from_camera.size(); ++i) {
      if (i < est.value.size() && std::isfinite(est.value[i])) {
        vframes.push_back(static_cast<int>(i));
        value.push_back(est.value[i]);
      }
      if (i < est.start_spread_m.size() && std::isfinite(est.start_spread_m[i])) {
        sframes.push_back(static_cast<int>(i));
        spread.push_back(est.start_spread_m[i]);
      }
      if (!est.world_from_camera[i] || i >= seq->gt.size()) continue;
      // Errors in the ground-truth camera frame, as in the paper.
      const PoseError e = ComputePoseError(*est.world_from_camera[i], seq->gt.poses[i]);
      frames.push_back(static_cast<int>(i));
      et.push_back(e.trans_m);
      er.push_back(e.rot_deg());
      ex.push_back(std::abs(e.trans_xyz.x()));
      ey.push_back(std::abs(e.trans_xyz.y()));
      ez.push_back(std::abs(e.trans_xyz.z()));
      eroll.push_back(std::abs(RadToDeg(e.rpy_rad[0])));
      epitch.push_back(std::abs(RadToDeg(e.rpy_rad[1])));
      eyaw.push_back(std::abs(RadToDeg(e.rpy_rad[2])));
    }
    const QString n = QString::fromStdString(name);
    plots_->SetSeries(P::kTranslation, n, frames, et);
    plots_->SetSeries(P::kRotation, n, frames, er);
    plots_->SetSeries(P::kAxesTrans, n + " x", frames, ex);
    plots_->SetSeries(P::kAxesTrans, n + " y", frames, ey);
    plots_->SetSeries(P::kAxesTrans, n + " z", frames, ez);
    plots_->SetSeries(P::kAxesRot, n + " roll", frames, eroll);
    plots_->SetSeries(P::kAxesRot, n + " pitch", frames, epitch);
    plots_->SetSeries(P::kAxesRot, n + " yaw", frames, eyaw);
    if (!value.empty()) plots_->SetSeries(P::kValue, n, vframes, value);
    if (!spread.empty()) plots_->SetSeries(P::kSpread, n, sframes, spread);
  }
}

}  // namespace camloc::app
