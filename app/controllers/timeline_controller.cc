#include "app/controllers/timeline_controller.h"

#include <algorithm>
#include <numeric>

#include "app/session.h"
#include "widgets/timeline.h"

namespace camloc::app {

TimelineController::TimelineController(Session* session, widgets::Timeline* timeline, QObject* parent)
    : QObject(parent), session_(session), timeline_(timeline) {
  connect(timeline_, &widgets::Timeline::FrameRequested, session_, &Session::SetFrame);
  connect(timeline_, &widgets::Timeline::PlayToggled, this, [this](bool on) {
    if (on) timer_.start(static_cast<int>(1000.0 / timeline_->rate_hz()));
    else timer_.stop();
    timeline_->SetPlaying(on);
  });
  connect(timeline_, &widgets::Timeline::RateChanged, this, [this](double hz) {
    if (timer_.isActive()) timer_.start(static_cast<int>(1000.0 / hz));
  });
  connect(timeline_, &widgets::Timeline::JumpToWorstRequested, this, &TimelineController::JumpToNextWorst);
  connect(&timer_, &QTimer::timeout, this, [this] {
    if (session_->frame() + 1 >= session_->frame_count()) {
      timer_.stop();
      timeline_->SetPlaying(false);
      return;
    }
    Step(1);
  });
  connect(session_, &Session::SequenceChanged, this, [this] {
    timeline_->SetFrameCount(session_->frame_count());
    timeline_->SetFrame(0);
    worst_rank_ = 0;
  });
  connect(session_, &Session::EstimatesChanged, this, [this] { worst_rank_ = 0; });
  connect(session_, &Session::FrameChanged, this, [this](int f) {
    timeline_->SetFrame(f);
    auto seq = session_->sequence();
    if (seq && f < static_cast<int>(seq->gt.stamps.size()))
      timeline_->SetTimeLabel(QStringLiteral("t = %1 s").arg(seq->gt.stamps[f], 0, 'f', 2));
  });
}

void TimelineController::Step(int delta) { session_->SetFrame(session_->frame() + delta); }

void TimelineController::TogglePlay() {
  const bool on = !timer_.isActive();
  if (on) timer_.start(static_cast<int>(1000.0 / timeline_->rate_hz()));
  else timer_.stop();
  timeline_->SetPlaying(on);
}

std::vector<int> TimelineController::WorstFrames() const {
  auto seq = session_->sequence();
  if (!seq || session_->estimates().empty()) return {};
  const Estimate& est = session_->estimates().begin()->second;
  std::vector<std::pair<double, int>> err;
  for (size_t i = 0; i < est.world_from_camera.size() && i < seq->gt.size(); ++i)
    if (est.world_from_camera[i])
      err.emplace_back((est.world_from_camera[i]->translation() - seq->gt.poses[i].translation()).norm(),
                       static_cast<int>(i));
  std::sort(err.begin(), err.end(), [](auto& a, auto& b) { return a.first > b.first; });
  std::vector<int> frames;
  for (auto& e : err) frames.push_back(e.second);
  return frames;
}

void TimelineController::JumpToNextWorst() {
  const auto worst = WorstFrames();
  if (worst.empty()) {
    Q_EMIT session_->Log(1, tr("no estimate with ground truth to rank frames by error"));
    return;
  }
  session_->SetFrame(worst[worst_rank_ % worst.size()]);
  ++worst_rank_;
}

}  // namespace camloc::app
