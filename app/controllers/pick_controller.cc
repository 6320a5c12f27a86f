#include "app/controllers/pick_controller.h"

#include "app/session.h"
#include "widgets/image_pane.h"
#include "widgets/map_view.h"
#include "widgets/view_options.h"

namespace camloc::app {

PickController::PickController(Session* session, widgets::ViewOptions* options, widgets::MapView* map_view,
                               std::vector<widgets::ImagePane*> panes, QObject* parent)
    : QObject(parent), session_(session), options_(options), map_view_(map_view), panes_(std::move(panes)) {
  if (map_view_)
    connect(map_view_, &widgets::MapView::PointPicked, this,
            [this](const Eigen::Vector3d&, int64_t index) { PickMapPoint(index); });
  for (auto* pane : panes_) connect(pane, &widgets::ImagePane::PixelHovered, this, &PickController::HoverPixel);
  // A new frame or pose moves where the picks fall; a new map or sequence drops them.
  connect(session_, &Session::FrameChanged, this, [this] {
    hovered_.reset();
    UpdateViews();
  });
  connect(session_, &Session::FramePosesChanged, this, &PickController::UpdateViews);
  connect(session_, &Session::MapChanged, this, &PickController::ClearPicks);
  connect(session_, &Session::SequenceChanged, this, &PickController::ClearPicks);
}

std::optional<Pose> PickController::ViewedPose() const {
  const std::string name = options_ ? options_->values().pose_name : std::string("ground truth");
  if (auto p = session_->FramePose(name)) return p;
  return session_->GroundTruth(session_->frame());
}

void PickController::PickMapPoint(int64_t index) {
  auto map = session_->map();
  if (!map || index < 0 || static_cast<size_t>(index) >= map->size()) return;
  PickedPoint p;
  p.world = map->xyz[static_cast<size_t>(index)].cast<double>();
  p.map_index = index;
  if (map->has_intensity()) p.intensity = map->intensity[static_cast<size_t>(index)];
  measurement_.Add(p);
  UpdateViews();
}

bool PickController::DepthReady() const {
  auto renderer = session_->renderer();
  const std::string name = options_ ? options_->values().pose_name : std::string();
  return session_->sequence() && renderer && ViewedPose() && !depth_.empty() && cached_frame_ == session_->frame() &&
         cached_pose_ == name && cached_map_ == renderer.get();
}

void PickController::SetDepth(int frame, const QString& pose_name, const void* renderer, const cv::Mat& depth,
                              const cv::Mat& intensity) {
  depth_ = depth;
  intensity_ = intensity;
  cached_frame_ = frame;
  cached_pose_ = pose_name.toStdString();
  cached_map_ = renderer;
  if (pending_hover_ && DepthReady()) {
    const auto [x, y] = *pending_hover_;
    HoverPixel(x, y);
  }
}

void PickController::HoverPixel(int x, int y) {
  std::optional<PickedPoint> hit;
  const bool inside = x >= 0 && y >= 0;
  const bool ready = inside && DepthReady();
  pending_hover_.reset();
  if (inside && !ready) pending_hover_ = std::make_pair(x, y);  // answered by SetDepth
  if (ready) {
    auto seq = session_->sequence();
    hit = PickPixel(depth_, intensity_, seq->calib.camera, *ViewedPose(), x, y);
  }
  const bool changed = hit.has_value() != hovered_.has_value() ||
                       (hit && (hit->world - hovered_->world).squaredNorm() > 1e-12);
  hovered_ = hit;
  if (changed) UpdateViews();
}

void PickController::ClearPicks() {
  measurement_.Clear();
  hovered_.reset();
  pending_hover_.reset();
  depth_.release();
  cached_frame_ = -1;
  UpdateViews();
}

void PickController::UpdateViews() {
  auto seq = session_->sequence();
  const auto pose = ViewedPose();
  std::vector<widgets::ImageMarker> marks;
  QStringList text;
  auto place = [&](std::optional<PickedPoint> p, const char* name, const QColor& color, const char* id) {
    if (!p) {
      if (map_view_) map_view_->Remove(id);
      return std::optional<PickedPoint>();
    }
    if (seq && pose) ProjectPick(seq->calib.camera, *pose, &*p);
    if (p->pixel) marks.push_back({QPointF(p->pixel->x(), p->pixel->y()), color, QString(name)});
    if (map_view_) map_view_->SetMarker(id, p->world, color, 0.12);
    text << QStringLiteral("%1 %2").arg(name, QString::fromStdString(DescribePick(*p)));
    return p;
  };
  auto a = place(measurement_.a(), "A", QColor(255, 60, 200), "pick/a");
  auto b = place(measurement_.b(), "B", QColor(60, 220, 255), "pick/b");
  if (a && b) {
    if (map_view_) map_view_->SetTrajectory("pick/line", {a->world, b->world}, QColor(255, 255, 255));
    text << QStringLiteral("A-B %1 m").arg((a->world - b->world).norm(), 0, 'f', 3);
  } else if (map_view_) {
    map_view_->Remove("pick/line");
  }
  place(hovered_, "hover", QColor(255, 230, 0), "pick/hover");
  for (auto* pane : panes_) pane->SetMarkers(marks);
  if (map_view_) map_view_->Render();
  info_ = text.join("   ");
  Q_EMIT InfoChanged(info_);
}

}  // namespace camloc::app
