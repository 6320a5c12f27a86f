#include "app/controllers/calibration_controller.h"

#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QPointer>
#include <QTimer>
#include <algorithm>
#include <cmath>

#include "app/job_runner.h"
#include "widgets/calibration_panel.h"
#include "widgets/image_pane.h"

namespace camloc::app {

namespace {
QString Q(const std::string& s) { return QString::fromStdString(s); }

QString ChangeText(const calib::Correction& c) {
  return QStringLiteral("Δx %1 cm, Δy %2 cm, Δz %3 cm, Δroll %4°, Δpitch %5°, Δyaw %6°")
      .arg(c.values(0) * 100, 0, 'f', 2).arg(c.values(1) * 100, 0, 'f', 2).arg(c.values(2) * 100, 0, 'f', 2)
      .arg(c.values(3), 0, 'f', 3).arg(c.values(4), 0, 'f', 3).arg(c.values(5), 0, 'f', 3);
}

Result<calib::ScoreMethod> MethodOf(const QString& name) { return calib::ParseScoreMethod(name.toStdString()); }
}  // namespace

CalibrationController::CalibrationController(JobRunner* jobs, widgets::CalibrationPanel* panel,
                                             widgets::ImagePane* pane, QObject* parent)
    : QObject(parent), jobs_(jobs), panel_(panel), pane_(pane) {
  using widgets::CalibrationPanel;
  connect(panel_, &CalibrationPanel::AxisEdited, this, [this](int axis, double value, bool dragging) {
    if (!session_.is_open()) return;
    session_.SetAxis(static_cast<calib::Axis>(axis), value, dragging);
    ScheduleUpdate();
  });
  connect(panel_, &CalibrationPanel::NudgeRequested, this,
          [this](int axis, int steps, bool coarse) { Nudge(static_cast<calib::Axis>(axis), steps, coarse); });
  connect(panel_, &CalibrationPanel::CoarseChanged, this, [this](bool c) { session_.SetCoarse(c); });
  connect(panel_, &CalibrationPanel::UndoRequested, this, &CalibrationController::Undo);
  connect(panel_, &CalibrationPanel::RedoRequested, this, &CalibrationController::Redo);
  connect(panel_, &CalibrationPanel::ResetRequested, this, &CalibrationController::Reset);
  connect(panel_, &CalibrationPanel::BlinkChanged, this, &CalibrationController::SetBlink);
  connect(panel_, &CalibrationPanel::RefineRequested, this, &CalibrationController::AutoRefine);
  connect(panel_, &CalibrationPanel::SweepRequested, this, &CalibrationController::Sweep);
  connect(panel_, &CalibrationPanel::CancelRequested, this, &CalibrationController::Cancel);
  connect(panel_, &CalibrationPanel::SaveRequested, this, &CalibrationController::SaveAs);
  connect(panel_, &CalibrationPanel::OverlaySettingsChanged, this, [this] {
    ApplyOverlaySettings();
    ScheduleUpdate();
  });
  connect(jobs_, &JobRunner::JobProgress, this, [this](int id, const QString& what, qint64 done, qint64 total) {
    if (id == job_) panel_->SetProgress(done, total, what);
  });
  connect(jobs_, &JobRunner::JobFinished, this, [this](int id, const QString& name, bool ok, const QString& msg) {
    if (id != job_) return;
    job_ = -1;
    panel_->SetBusy(false);
    if (!ok) Q_EMIT Log(2, name + ": " + msg);
  });
  ApplyOverlaySettings();
  session_.SetCoarse(panel_->coarse());
}

CalibrationController::~CalibrationController() {
  if (job_ >= 0) jobs_->Cancel(job_);
}

void CalibrationController::StartJob(const QString& name, std::function<std::function<void()>(Progress&)> work) {
  panel_->SetBusy(true);
  job_ = jobs_->Start(name, std::move(work));
}

void CalibrationController::Open(const CalibRigPaths& paths) {
  if (busy()) {
    Q_EMIT Log(1, tr("busy: cancel the running job before opening another rig"));
    return;
  }
  QPointer<CalibrationController> self(this);
  StartJob(tr("open rig %1").arg(QFileInfo(Q(paths.image)).fileName()),
           [self, paths](Progress& p) -> JobRunner::Continuation {
             p.Report(0, 2, "reading");
             auto data = LoadCalibRig(paths);
             if (!data.ok()) throw std::runtime_error(data.message());
             p.Report(1, 2, "preparing the scorer");
             // Open (size check, scorer) here too: it takes a moment on a large image.
             auto opened = std::make_shared<CalibSession>();
             const Status st = opened->Open(std::move(*data));
             if (!st.ok()) throw std::runtime_error(st.message());
             return [self, opened] {
               if (!self) return;
               self->job_ = -1;  // done: what Opened() starts may run at once
               self->panel_->SetBusy(false);
               CalibSession& s = self->session_;
               s = std::move(*opened);
               self->ApplyOverlaySettings();
               s.SetCoarse(self->panel_->coarse());
               self->panel_->SetSaveFormat(calib::ToString(s.input_format()));
               const auto& d = s.data();
               Q_EMIT self->Log(0, tr("opened %1 (%2x%3), %4 (%5 points%6), %7 (%8)")
                                       .arg(Q(d.paths.image)).arg(d.image.cols).arg(d.image.rows)
                                       .arg(Q(d.paths.scan)).arg(d.scan.size())
                                       .arg(d.scan.has_intensity() ? tr(", intensity") : tr(", no intensity"))
                                       .arg(Q(d.paths.calib)).arg(calib::ToString(s.input_format())));
               const CalibScores& o = s.original_scores();
               Q_EMIT self->Log(0, tr("score of the calibration as read: NMI %1, edge %2 (%3 pixels hit)")
                                       .arg(o.nmi, 0, 'f', 4).arg(o.edge, 0, 'f', 3).arg(o.pixels));
               self->UpdateViews();
               Q_EMIT self->Opened();
             };
           });
}

void CalibrationController::ApplyOverlaySettings() {
  const widgets::CalibOverlaySettings s = panel_->overlay_settings();
  CalibOverlayOptions& o = session_.overlay_options();
  o.color = static_cast<PointColor>(s.color);
  o.occlusion_filter = s.occlusion_filter;
  o.point_radius_px = s.point_radius_px;
  o.depth_scale = false;
}

void CalibrationController::Nudge(calib::Axis axis, int steps, bool coarse) {
  if (!session_.is_open()) return;
  session_.Nudge(axis, steps, coarse);
  ScheduleUpdate();
}

void CalibrationController::SetCorrection(const calib::Correction& c, const std::string& label) {
  if (!session_.is_open()) return;
  session_.SetEdited(calib::ApplyCorrection(session_.original(), c), label);
  ScheduleUpdate();
}

void CalibrationController::Undo() {
  if (session_.Undo()) ScheduleUpdate();
}

void CalibrationController::Redo() {
  if (session_.Redo()) ScheduleUpdate();
}

void CalibrationController::Reset() {
  if (!session_.is_open() || !session_.editor().modified()) return;
  session_.Reset();
  Q_EMIT Log(0, tr("reset to the calibration as read (Undo brings the edit back)"));
  ScheduleUpdate();
}

void CalibrationController::SetBlink(bool on) {
  if (!session_.is_open()) return;
  session_.SetBlink(on);
  UpdateViews();  // at once: blinking is about seeing the switch
}

void CalibrationController::ScheduleUpdate() {
  if (update_pending_) return;
  update_pending_ = true;
  QTimer::singleShot(0, this, [this] { UpdateViews(); });
}

void CalibrationController::UpdateViews() {
  update_pending_ = false;
  if (!session_.is_open()) return;
  QElapsedTimer timer;
  timer.start();
  const cv::Mat overlay = session_.RenderOverlay();
  pane_->SetImage(overlay);
  last_update_ms_ = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
  ++updates_done_;

  const calib::Correction c = session_.correction();
  std::array<double, 6> values{};
  for (int i = 0; i < 6; ++i) values[i] = c.values(i);
  panel_->SetCorrection(values);
  const Vector6d abs = session_.editor().AbsoluteValues();
  panel_->SetAbsolute(tr("edited camera_from_lidar: t = (%1, %2, %3) m, rpy = (%4, %5, %6)°")
                          .arg(abs(0), 0, 'f', 4).arg(abs(1), 0, 'f', 4).arg(abs(2), 0, 'f', 4)
                          .arg(abs(3), 0, 'f', 3).arg(abs(4), 0, 'f', 3).arg(abs(5), 0, 'f', 3));
  const auto& ed = session_.editor();
  panel_->SetHistory(ed.CanUndo(), Q(ed.UndoLabel()), ed.CanRedo(), Q(ed.RedoLabel()), ed.modified());
  panel_->SetBlink(session_.blinking());
  const CalibScores& shown = session_.ShownScores();
  const CalibScores& orig = session_.original_scores();
  panel_->SetScores(shown.nmi, shown.edge, orig.nmi, orig.edge, session_.blinking());
  std::vector<QPointF> nmi, edge;
  for (const ScoreSample& s : session_.score_history()) {
    if (s.scores.nmi > 0) nmi.emplace_back(s.index, s.scores.nmi);
    edge.emplace_back(s.index, s.scores.edge);
  }
  panel_->SetScoreHistory(nmi, edge);
  const auto& d = session_.data();
  pane_->SetCaption(tr("%1  |  %2  |  %3 points drawn, %4 ms")
                        .arg(session_.blinking() ? tr("ORIGINAL calibration") : tr("edited calibration"))
                        .arg(QFileInfo(Q(d.paths.image)).fileName())
                        .arg(session_.last_points_drawn())
                        .arg(last_update_ms_, 0, 'f', 1));
  Q_EMIT Updated();
}

void CalibrationController::AutoRefine() {
  if (!session_.is_open() || busy()) return;
  auto method = MethodOf(panel_->score_method());
  if (!method.ok()) {
    Q_EMIT Log(2, Q(method.message()));
    return;
  }
  const CalibSession::RefineRequest q = session_.MakeRefineRequest(*method);
  QPointer<CalibrationController> self(this);
  const QString name = tr("auto-refine (%1)").arg(calib::ToString(q.score.method));
  Q_EMIT Log(0, tr("%1 from the current edit...").arg(name));
  StartJob(name, [self, q](Progress& p) -> JobRunner::Continuation {
    auto r = CalibSession::RunRefine(q, &p);
    if (!r.ok()) throw std::runtime_error(r.message());
    auto result = *r;
    return [self, q, result] {
      if (!self) return;
      CalibSession& s = self->session_;
      if (s.shared_data() != q.data) return;  // another rig was opened meanwhile
      const bool moved = !(s.edited().Matrix() == q.start.Matrix());
      if (result.cancelled && !(result.score_after > result.score_before)) {
        Q_EMIT self->Log(1, tr("auto-refine cancelled after %1 evaluations; nothing changed").arg(result.evaluations));
        return;
      }
      s.ApplyRefinement(result);
      Q_EMIT self->Log(0, tr("auto-refine%1: score %2 -> %3 in %4 evaluations, %5 s; change %6 (%7 cm, %8°); Undo "
                             "takes it back")
                              .arg(result.cancelled ? tr(" (cancelled, best so far)") : QString())
                              .arg(result.score_before, 0, 'f', 4).arg(result.score_after, 0, 'f', 4)
                              .arg(result.evaluations).arg(result.seconds, 0, 'f', 1)
                              .arg(ChangeText(result.change))
                              .arg(result.change_size.trans_m * 100, 0, 'f', 2)
                              .arg(result.change_size.rot_deg, 0, 'f', 3));
      if (moved) Q_EMIT self->Log(1, tr("the edit changed while refining; the refinement replaced it"));
      self->UpdateViews();
    };
  });
}

void CalibrationController::Sweep() {
  if (!session_.is_open() || busy()) return;
  auto method = MethodOf(panel_->score_method());
  if (!method.ok()) {
    Q_EMIT Log(2, Q(method.message()));
    return;
  }
  auto q = session_.MakeSweepRequest(*method);
  if (!q.ok()) {
    Q_EMIT Log(2, Q(q.message()));
    return;
  }
  const widgets::CalibSweepSettings st = panel_->sweep_settings();
  q->axis_a = static_cast<calib::Axis>(st.axis_a);
  q->half_range_a = st.half_range_a;
  q->two_axes = st.axis_b >= 0;
  if (q->two_axes) {
    if (st.axis_b == st.axis_a) {
      Q_EMIT Log(2, tr("sweep: pick two different axes (or \"(one axis)\" for the second)"));
      return;
    }
    q->axis_b = static_cast<calib::Axis>(st.axis_b);
    q->half_range_b = st.half_range_b;
  }
  // A grid of two axes costs steps^2 scores: keep it to about 41 x 41.
  q->steps = q->two_axes ? std::min(st.steps, 41) : st.steps;
  const auto req = *q;
  const QString method_name = panel_->score_method();
  QPointer<CalibrationController> self(this);
  const QString name = req.two_axes ? tr("sweep %1 x %2").arg(calib::ToString(req.axis_a), calib::ToString(req.axis_b))
                                    : tr("sweep %1").arg(calib::ToString(req.axis_a));
  StartJob(name, [self, req, method_name](Progress& p) -> JobRunner::Continuation {
    auto r = CalibSession::RunSweep(req, &p);
    if (!r.ok()) throw std::runtime_error(r.message());
    auto result = *r;
    return [self, req, result, method_name] {
      if (!self) return;
      auto unit = [](calib::Axis a) { return calib::IsRotation(a) ? QStringLiteral("°") : QStringLiteral("m"); };
      std::vector<widgets::SweepCurve> curves;
      QString verdict;
      if (!result.two_axes) {
        const calib::Sweep1D& s = result.sweep;
        widgets::SweepCurve c;
        c.name = tr("%1 score").arg(method_name);
        for (size_t i = 0; i < s.offsets.size(); ++i) c.points.emplace_back(s.offsets[i], s.scores[i]);
        curves.push_back(c);
        const SweepVerdict v = ClassifySweep(s, ScoreBaseline(req.scorer->options().method));
        verdict = Q(v.text);
        Q_EMIT self->Log(0, tr("sweep %1 ±%2 %3 (%4 steps): %5")
                                .arg(calib::ToString(s.axis)).arg(req.half_range_a).arg(unit(s.axis))
                                .arg(s.offsets.size()).arg(verdict));
        self->panel_->SetSweep(tr("%1 offset (%2)").arg(calib::ToString(s.axis), unit(s.axis)), curves, verdict);
      } else {
        const calib::Sweep2D& s = result.sweep2d;
        // One curve per offset of the second axis; at most 7 of them, evenly spaced, and
        // always the one through the current edit.
        const int rows = s.scores.rows;
        const int every = std::max(1, (rows + 6) / 7);
        double best = -1e300;
        int bi = 0, bj = 0;
        for (int j = 0; j < rows; ++j)
          for (int i = 0; i < s.scores.cols; ++i)
            if (s.scores.at<double>(j, i) > best) best = s.scores.at<double>(j, i), bi = i, bj = j;
        for (int j = 0; j < rows; ++j) {
          if (j % every != 0 && j != rows / 2) continue;
          widgets::SweepCurve c;
          c.name = QStringLiteral("%1 %2%3").arg(calib::ToString(s.axis_b)).arg(s.offsets_b[j], 0, 'g', 3).arg(unit(s.axis_b));
          for (int i = 0; i < s.scores.cols; ++i) c.points.emplace_back(s.offsets_a[i], s.scores.at<double>(j, i));
          curves.push_back(c);
        }
        verdict = tr("best of the %1 x %2 grid: %3 %4 %5, %6 %7 %8 (score %9)")
                      .arg(s.scores.cols).arg(rows)
                      .arg(calib::ToString(s.axis_a)).arg(s.offsets_a[bi], 0, 'f', 3).arg(unit(s.axis_a))
                      .arg(calib::ToString(s.axis_b)).arg(s.offsets_b[bj], 0, 'f', 3).arg(unit(s.axis_b))
                      .arg(best, 0, 'f', 4);
        Q_EMIT self->Log(0, tr("sweep %1 x %2: %3").arg(calib::ToString(s.axis_a), calib::ToString(s.axis_b), verdict));
        self->panel_->SetSweep(tr("%1 offset (%2)").arg(calib::ToString(s.axis_a), unit(s.axis_a)), curves, verdict);
      }
    };
  });
}

void CalibrationController::Cancel() {
  if (job_ >= 0) jobs_->Cancel(job_);
}

void CalibrationController::SaveAs(const QString& format) {
  if (!session_.is_open()) {
    Q_EMIT Log(1, tr("nothing to save: open a rig first"));
    return;
  }
  const QFileInfo in(Q(session_.data().paths.calib));
  QString name, filter;
  if (format == "yaml") name = "calib_edited.yaml", filter = tr("camloc calibration (*.yaml *.yml)");
  else if (format == "kitti") name = "calib_edited.txt", filter = tr("KITTI calib.txt (*.txt)");
  else name = Q(session_.data().rig.camera_name) + "-intrinsic.json", filter = tr("OpenCalib intrinsic (*-intrinsic.json)");
  const QString path = QFileDialog::getSaveFileName(nullptr, tr("Save calibration as %1").arg(format),
                                                    in.dir().filePath(name), filter);
  if (!path.isEmpty()) SaveTo(path, format);
}

bool CalibrationController::SaveTo(const QString& path, const QString& format) {
  auto f = calib::ParseCalibFormat(format.toStdString());
  if (!f.ok()) {
    Q_EMIT Log(2, Q(f.message()));
    return false;
  }
  std::vector<std::string> written;
  const Status st = session_.Save(path.toStdString(), *f, &written);
  if (!st.ok()) {
    Q_EMIT Log(2, tr("could not save %1 as %2: %3").arg(path, format, Q(st.message())));
    return false;
  }
  QStringList files;
  for (const auto& w : written) files << Q(w);
  Q_EMIT Log(0, tr("saved the edited calibration (%1) as %2: %3").arg(ChangeText(session_.correction()), format,
                                                                       files.join(", ")));
  panel_->SetStatus(tr("saved %1").arg(files.join(", ")));
  return true;
}

}  // namespace camloc::app
