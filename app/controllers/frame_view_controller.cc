#include "app/controllers/frame_view_controller.h"

#include <QString>
#include <opencv2/imgproc.hpp>

#include "app/job_runner.h"
#include "app/overlay.h"
#include "app/session.h"
#include "core/io/image_io.h"
#include "core/render/depth_renderer.h"
#include "widgets/image_pane.h"
#include "widgets/view_options.h"

namespace camloc::app {

FrameViewController::FrameViewController(Session* session, JobRunner* jobs, widgets::ViewOptions* options,
                                         widgets::ImagePane* rgb, widgets::ImagePane* depth,
                                         widgets::ImagePane* overlay, QObject* parent)
    : QObject(parent), session_(session), jobs_(jobs), options_(options), rgb_(rgb), depth_(depth),
      overlay_(overlay) {
  connect(session_, &Session::FrameChanged, this, [this] { UpdatePoseNames(); Refresh(); });
  connect(session_, &Session::FramePosesChanged, this, [this] { UpdatePoseNames(); Refresh(); });
  connect(session_, &Session::SequenceChanged, this, [this] { UpdatePoseNames(); Refresh(); });
  connect(session_, &Session::MapChanged, this, &FrameViewController::Refresh);
  connect(options_, &widgets::ViewOptions::Changed, this, &FrameViewController::Refresh);
  connect(jobs_, &JobRunner::JobFinished, this, [this](int id, const QString&, bool ok, const QString& msg) {
    if (id != render_job_) return;
    in_flight_ = false;
    ++renders_done_;
    if (!ok) Q_EMIT session_->Log(2, msg);
    Q_EMIT Rendered();
    if (pending_) StartRender();
  });
}

void FrameViewController::UpdatePoseNames() {
  std::vector<std::string> names;
  for (const auto& [n, p] : session_->frame_poses()) names.push_back(n);
  options_->SetPoseNames(names);
}

void FrameViewController::Refresh() {
  if (in_flight_) {
    pending_ = true;
    return;
  }
  StartRender();
}

namespace {
struct FrameImages {
  cv::Mat rgb, depth_view, overlay;
  cv::Mat depth, intensity;  // what was rendered, for picking
  QString rgb_caption, depth_caption, error;
};
}  // namespace

void FrameViewController::StartRender() {
  auto seq = session_->sequence();
  if (!seq || seq->size() == 0) {
    rgb_->Clear();
    depth_->Clear();
    overlay_->Clear();
    return;
  }
  const int frame = session_->frame();
  const auto values = options_->values();
  const auto pose = session_->FramePose(values.pose_name);
  auto renderer = session_->renderer();
  in_flight_ = true;
  pending_ = false;
  render_job_ = jobs_->Start(QStringLiteral("render frame %1").arg(frame), [=](Progress&) -> JobRunner::Continuation {
    auto out = std::make_shared<FrameImages>();
    auto rgb = io::ReadColorImage(seq->image_paths[frame]);
    if (!rgb.ok()) {
      out->error = QString::fromStdString(rgb.message());
    } else {
      out->rgb = *rgb;
      out->rgb_caption = QStringLiteral("frame %1, %2x%3").arg(frame).arg(rgb->cols).arg(rgb->rows);
      const PinholeCamera& cam = seq->calib.camera;
      if (rgb->cols != cam.width || rgb->rows != cam.height) {
        out->error = QStringLiteral("image %1 is %2x%3 but the calibration says %4x%5")
                         .arg(QString::fromStdString(seq->image_paths[frame]))
                         .arg(rgb->cols).arg(rgb->rows).arg(cam.width).arg(cam.height);
      } else if (renderer && pose) {
        render::RenderOptions ro;
        ro.splat_radius_px = std::max(0, (values.point_size - 1) / 2);
        ro.occlusion_filter = values.occlusion;
        ro.intensity = true;
        auto r = renderer->Render(cam, pose->Inverse(), ro);
        if (!r.ok()) {
          out->error = QString::fromStdString(r.message());
        } else {
          OverlayOptions oo;
          oo.mode = static_cast<OverlayMode>(values.overlay_mode);
          oo.alpha = values.alpha;
          double lo = 0, hi = 30;
          cv::minMaxLoc(r->depth, nullptr, &hi, nullptr, nullptr, r->depth > 0);
          oo.min_depth_m = 0.5;
          oo.max_depth_m = std::max(5.0, std::min(hi, 60.0));
          (void)lo;
          out->depth_view = AddDepthScale(ColorizeDepth(r->depth, oo.min_depth_m, oo.max_depth_m),
                                          oo.min_depth_m, oo.max_depth_m);
          out->overlay = ComposeOverlay(*rgb, r->depth, r->intensity, oo);
          out->depth_caption = QStringLiteral("%1, %2 points").arg(QString::fromStdString(values.pose_name))
                                   .arg(r->points_drawn);
          out->depth = std::move(r->depth);
          out->intensity = std::move(r->intensity);
        }
      }
    }
    const QString pose_name = QString::fromStdString(values.pose_name);
    const void* map = renderer.get();
    return [this, out, frame, pose_name, map] {
      if (!out->depth.empty()) Q_EMIT DepthRendered(frame, pose_name, map, out->depth, out->intensity);
      rgb_->SetImage(out->rgb);
      rgb_->SetCaption(out->rgb_caption);
      if (out->depth_view.empty()) {
        depth_->Clear();
        overlay_->Clear();
      } else {
        depth_->SetImage(out->depth_view);
        depth_->SetCaption(out->depth_caption);
        overlay_->SetImage(out->overlay);
      }
      if (!out->error.isEmpty()) Q_EMIT session_->Log(2, out->error);
    };
  });
}

}  // namespace camloc::app
