#include "app/controllers/plots_controller.h"

#include <cmath>

#include "app/session.h"
#include "widgets/error_plots.h"

namespace camloc::app {

PlotsController::PlotsController(Session* session, widgets::ErrorPlots* plots, QObject* parent)
    : QObject(parent), session_(session), plots_(plots) {
  connect(session_, &Session::EstimatesChanged, this, &PlotsController::Update);
  connect(session_, &Session::SequenceChanged, this, &PlotsController::Update);
  connect(plots_, &widgets::ErrorPlots::FrameClicked, session_, &Session::SetFrame);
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
