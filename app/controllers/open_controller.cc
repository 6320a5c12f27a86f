#include "app/controllers/open_controller.h"

#include <QDir>
#include <QFileInfo>
#include <QSettings>
#include <cmath>

#include "app/job_runner.h"
#include "app/loaders.h"
#include "app/session.h"
#include "core/dataset/generate.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"
#include "core/map/manhattan_axes.h"
#include "core/render/depth_renderer.h"

namespace camloc::app {

OpenController::OpenController(Session* session, JobRunner* jobs, QObject* parent)
    : QObject(parent), session_(session), jobs_(jobs) {}

void OpenController::Open(const QString& path, const QString& sequence) {
  const std::string p = path.toStdString();
  switch (ClassifyPath(p)) {
    case PathKind::kSequence:
      OpenSequence(path);
      break;
    case PathKind::kGarage:
    case PathKind::kDatasetRoot: {
      root_ = path;
      session_->SetDatasetRoot(path);
      sequences_.clear();
      for (const auto& s : ListSequences(p)) sequences_ << QString::fromStdString(s);
      Q_EMIT SequencesListed(sequences_);
      QString chosen = sequences_.isEmpty() ? QString() : sequences_.front();
      if (!sequence.isEmpty()) {
        chosen.clear();
        for (const auto& s : sequences_)
          if (s == sequence || s.endsWith("/" + sequence)) chosen = s;
        if (chosen.isEmpty()) {
          Q_EMIT session_->Log(2, tr("%1 has no sequence named %2").arg(path, sequence));
          return;
        }
      }
      if (!chosen.isEmpty()) OpenSequence(QDir(path).filePath(chosen));
      AddRecent(path);
      break;
    }
    case PathKind::kMap:
      OpenMap(path);
      break;
    case PathKind::kTrajectory:
      OpenEstimate(path);
      break;
    case PathKind::kModel:
      OpenModel(path);
      break;
    case PathKind::kUnknown:
      Q_EMIT session_->Log(2, tr("%1: not a dataset, sequence, map, trajectory or model").arg(path));
      break;
  }
}

void OpenController::OpenSequence(const QString& dir) {
  const std::string d = dir.toStdString();
  const QString map_path = QString::fromStdString(MapPathForSequence(d));
  const bool need_map = session_->map_path() != map_path && QFileInfo::exists(map_path);
  jobs_->Start(tr("open %1").arg(QFileInfo(dir).fileName()), [=](Progress&) -> JobRunner::Continuation {
    auto seq = LoadSequence(d);
    if (!seq.ok()) throw std::runtime_error(seq.message());
    auto data = std::make_shared<SequenceData>(std::move(*seq));
    return [this, data] { session_->SetSequence(data); };
  });
  if (need_map) OpenMap(map_path);
  AddRecent(dir);
}

void OpenController::OpenMap(const QString& path) {
  jobs_->Start(tr("load map %1").arg(QFileInfo(path).fileName()), [=](Progress& progress) -> JobRunner::Continuation {
    io::PointCloudFileInfo info;
    auto cloud = io::ReadPointCloud(path.toStdString(), &info, &progress);
    if (!cloud.ok()) throw std::runtime_error(cloud.message());
    auto map = std::make_shared<const PointCloud>(std::move(*cloud));
    auto renderer = std::make_shared<const render::DepthRenderer>(map);
    const size_t dropped = info.dropped_non_finite;
    // The directions it is built along, for the Manhattan rotation stage.
    const auto axes = map::EstimateManhattanAxes(*map);
    std::optional<double> yaw;
    if (axes.ok()) yaw = axes->yaw_rad;
    const QString axes_error = axes.ok() ? QString() : QString::fromStdString(axes.message());
    return [this, map, renderer, path, dropped, yaw, axes_error] {
      session_->SetMap(map, renderer, path, yaw, axes_error);
      Q_EMIT session_->Log(0, tr("map %1: %2 points").arg(path).arg(map->size()));
      if (dropped) Q_EMIT session_->Log(1, tr("map %1: %2 non-finite points dropped").arg(path).arg(dropped));
      if (yaw)
        Q_EMIT session_->Log(0, tr("map %1: built along x and y turned %2° about z (Manhattan stage)")
                                    .arg(path).arg(*yaw * 180.0 / M_PI, 0, 'f', 3));
      else
        Q_EMIT session_->Log(1, tr("map %1: no Manhattan axes (%2); the Manhattan stage is skipped").arg(path, axes_error));
    };
  });
  AddRecent(path);
}

void OpenController::OpenEstimate(const QString& path) {
  auto seq = session_->sequence();
  if (!seq) {
    Q_EMIT session_->Log(2, tr("open a sequence before an estimated trajectory"));
    return;
  }
  jobs_->Start(tr("load trajectory %1").arg(QFileInfo(path).fileName()), [=](Progress&) -> JobRunner::Continuation {
    auto traj = io::ReadTrajectory(path.toStdString());
    if (!traj.ok()) throw std::runtime_error(traj.message());
    Estimate est;
    est.name = "file:" + QFileInfo(path).fileName().toStdString();
    est.world_from_camera.resize(seq->size());
    est.value.assign(seq->size(), std::numeric_limits<double>::quiet_NaN());
    if (!traj->has_stamps || seq->gt.empty()) {
      // By index (KITTI files have no stamps).
      for (size_t i = 0; i < std::min(traj->size(), seq->size()); ++i) est.world_from_camera[i] = traj->poses[i];
    } else {
      // By nearest timestamp within 10 ms.
      size_t j = 0;
      for (size_t i = 0; i < seq->size(); ++i) {
        const double t = seq->gt.stamps[i];
        while (j + 1 < traj->size() && std::abs(traj->stamps[j + 1] - t) <= std::abs(traj->stamps[j] - t)) ++j;
        if (std::abs(traj->stamps[j] - t) <= 0.01) est.world_from_camera[i] = traj->poses[j];
      }
    }
    return [this, est] { session_->SetEstimate(est); };
  });
  AddRecent(path);
}

void OpenController::OpenModel(const QString& path) {
  if (!QFileInfo::exists(path)) {
    Q_EMIT session_->Log(2, tr("model %1 does not exist").arg(path));
    return;
  }
  session_->SetModelPath(path);
  AddRecent(path);
}

void OpenController::OpenRefineModels(const QStringList& paths) {
  for (const QString& path : paths) {
    if (!QFileInfo::exists(path)) {
      Q_EMIT session_->Log(2, tr("refine model %1 does not exist").arg(path));
      return;
    }
  }
  if (!paths.isEmpty()) session_->SetRefineModelPaths(paths);
}

void OpenController::AddRefineModel(const QString& path) {
  if (!QFileInfo::exists(path)) {
    Q_EMIT session_->Log(2, tr("refine model %1 does not exist").arg(path));
    return;
  }
  session_->AddRefineModelPath(path);
}

void OpenController::GenerateDemo(const QString& dir) {
  jobs_->Start(tr("generate the demo garage"), [this, dir](Progress& progress) -> JobRunner::Continuation {
    auto options = dataset::GenerateOptions::Preset("demo");
    if (!options.ok()) throw std::runtime_error(options.message());
    options->out_dir = dir.toStdString();
    auto report = dataset::GenerateDataset(*options, &progress);
    if (!report.ok()) throw std::runtime_error(report.message());
    if (progress.Cancelled()) return {};
    return [this, dir] { Open(dir); };
  });
}

QStringList OpenController::RecentFiles() const {
  return QSettings().value("recentFiles").toStringList();
}

void OpenController::AddRecent(const QString& path) {
  QSettings settings;
  QStringList list = settings.value("recentFiles").toStringList();
  const QString abs = QFileInfo(path).absoluteFilePath();
  list.removeAll(abs);
  list.prepend(abs);
  while (list.size() > 10) list.removeLast();
  settings.setValue("recentFiles", list);
  Q_EMIT RecentFilesChanged();
}

}  // namespace camloc::app
