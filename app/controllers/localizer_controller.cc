#include "app/controllers/localizer_controller.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QRegularExpression>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "app/job_runner.h"
#include "app/session.h"
#include "core/base/parallel.h"
#include "core/geometry/perturb.h"
#include "core/io/image_io.h"
#include "core/io/trajectory_io.h"
#include "core/localize/chain_plan.h"
#include "core/localize/learned_localizer.h"
#include "core/localize/manhattan.h"
#include "core/localize/multi_start.h"
#include "core/localize/sequence.h"
#include "core/localize/nmi_localizer.h"
#include "core/localize/pose_predictor.h"
#include "core/model/pose_net.h"
#include "widgets/localizer_panel.h"
#include "widgets/view_options.h"

namespace camloc::app {

namespace {
QString PoseText(const Pose& p) {
  const Eigen::Vector3d t = p.translation();
  const Eigen::Vector3d rpy = RollPitchYawFromQuaternion(p.rotation()) * (180.0 / M_PI);
  return QStringLiteral("%1 %2 %3 | %4 %5 %6")
      .arg(t.x(), 0, 'f', 3).arg(t.y(), 0, 'f', 3).arg(t.z(), 0, 'f', 3)
      .arg(rpy[0], 0, 'f', 2).arg(rpy[1], 0, 'f', 2).arg(rpy[2], 0, 'f', 2);
}

// The files' names, without their folders.
QStringList FileNameList(const QStringList& paths) {
  QStringList names;
  for (const QString& p : paths) names << QFileInfo(p).fileName();
  return names;
}

// The files' names, "a.pt → b.pt", as the dock shows a cascade.
QString FileNames(const QStringList& paths) { return FileNameList(paths).join(QStringLiteral(" \u2192 ")); }

// LibTorch's thread count is the process's: one while a localization built for one thread
// runs, all again after (the localizer runs one job at a time: busy_).
struct OneComputeThread {
  explicit OneComputeThread(bool one) : one_(one) { if (one_) model::SetComputeThreads(1); }
  ~OneComputeThread() { if (one_) model::SetComputeThreads(0); }
  OneComputeThread(const OneComputeThread&) = delete;
  OneComputeThread& operator=(const OneComputeThread&) = delete;
  bool one_;
};
}  // namespace

LocalizerController::LocalizerController(Session* session, JobRunner* jobs, widgets::LocalizerPanel* panel,
                                         widgets::ViewOptions* view_options, QObject* parent)
    : QObject(parent), session_(session), jobs_(jobs), panel_(panel), view_options_(view_options) {
  connect(panel_, &widgets::LocalizerPanel::StepRequested, this, &LocalizerController::Step);
  connect(panel_, &widgets::LocalizerPanel::RunRequested, this, &LocalizerController::Run);
  connect(panel_, &widgets::LocalizerPanel::ResetRequested, this, &LocalizerController::Reset);
  connect(panel_, &widgets::LocalizerPanel::RunSequenceRequested, this, &LocalizerController::RunSequence);
  connect(panel_, &widgets::LocalizerPanel::CancelRequested, this, [this] {
    if (sequence_job_ >= 0) jobs_->Cancel(sequence_job_);
  });
  connect(panel_, &widgets::LocalizerPanel::SaveRequested, this, &LocalizerController::Save);
  connect(panel_, &widgets::LocalizerPanel::IterationSelected, this, &LocalizerController::SelectIteration);
  connect(session_, &Session::ModelChanged, this, &LocalizerController::LoadModel);
  connect(session_, &Session::RefineModelChanged, this, &LocalizerController::LoadRefineModel);
  connect(jobs_, &JobRunner::JobFinished, this, [this](int id, const QString&, bool, const QString&) {
    if (id != sequence_job_) return;
    busy_ = false;
    sequence_job_ = -1;
    panel_->SetBusy(false);
  });
  connect(session_, &Session::FrameChanged, this, [this] {
    initial_.reset();
    iterations_.clear();
    iteration_stage_names_.clear();
    ShowIterations();
  });
  connect(session_, &Session::SequenceChanged, this, [this] {
    initial_.reset();
    iterations_.clear();
    iteration_stage_names_.clear();
    ShowIterations();
  });
}

void LocalizerController::LoadModel() {
  const QString path = session_->model_path();
  jobs_->Start(tr("load model %1").arg(QFileInfo(path).fileName()), [this, path](Progress&) -> JobRunner::Continuation {
    auto net = model::PoseNet::Load(path.toStdString());
    if (!net.ok()) throw std::runtime_error(net.message());
    auto shared = std::make_shared<const model::PoseNet>(std::move(*net));
    return [this, shared, path] {
      net_ = shared;
      Q_EMIT session_->Log(0, tr("model %1: %2, %3 parameters, input %4x%5")
                                   .arg(path, QString::fromStdString(model::ArchitectureName(shared->config().arch)))
                                   .arg(shared->parameter_count()).arg(shared->config().input_width)
                                   .arg(shared->config().input_height));
    };
  });
}

void LocalizerController::LoadStageModels(const QString& what, const QStringList& paths, int* generation,
                                          const QStringList& open_paths, const Nets& open_nets,
                                          std::function<void(const Nets&, const QStringList&)> keep) {
  if (paths.isEmpty()) return;
  for (const QString& p : paths)
    if (!QFileInfo::exists(p)) {
      Q_EMIT session_->Log(2, tr("%1 %2 does not exist").arg(what, p));
      return;
    }
  const int this_load = ++*generation;
  // Stages already open from the same file are reused (an added stage reads only the new one).
  Nets loaded(static_cast<size_t>(paths.size()));
  for (int i = 0; i < paths.size(); ++i) {
    const int k = open_paths.indexOf(paths[i]);
    if (k >= 0 && static_cast<size_t>(k) < open_nets.size()) loaded[static_cast<size_t>(i)] = open_nets[static_cast<size_t>(k)];
  }
  jobs_->Start(tr("load %1 %2").arg(what, FileNames(paths)),
               [this, what, paths, generation, this_load, keep = std::move(keep),
                nets = std::move(loaded)](Progress&) mutable -> JobRunner::Continuation {
    for (int i = 0; i < paths.size(); ++i) {
      auto& slot = nets[static_cast<size_t>(i)];
      if (slot) continue;
      // A file given for several stages (the bundled finer stage, three times) is read once.
      if (const int first = paths.indexOf(paths[i]); first < i) {
        slot = nets[static_cast<size_t>(first)];
        continue;
      }
      auto net = model::PoseNet::Load(paths[i].toStdString());
      if (!net.ok()) throw std::runtime_error(net.message());
      slot = std::make_shared<const model::PoseNet>(std::move(*net));
    }
    return [this, what, paths, generation, this_load, keep, nets] {
      if (this_load != *generation) return;  // a later load is on its way
      keep(nets, paths);
      for (size_t i = 0; i < nets.size(); ++i)
        Q_EMIT session_->Log(0, tr("%1 %2: %3, %4 parameters, input %5x%6")
                                    .arg(what, paths[static_cast<int>(i)],
                                         QString::fromStdString(model::ArchitectureName(nets[i]->config().arch)))
                                    .arg(nets[i]->parameter_count())
                                    .arg(nets[i]->config().input_width)
                                    .arg(nets[i]->config().input_height));
    };
  });
}

void LocalizerController::LoadRefineModel() {
  LoadStageModels(tr("refine model"), session_->refine_model_paths(), &refine_load_generation_, refine_paths_,
                  refine_nets_, [this](const Nets& nets, const QStringList& paths) {
    refine_nets_ = nets;
    refine_paths_ = paths;
    panel_->SetRefineModel(FileNames(paths));
  });
}

int LocalizerController::translation_network_count() const {
  std::set<const model::PoseNet*> distinct;
  for (const auto& n : translation_nets_) distinct.insert(n.get());
  return static_cast<int>(distinct.size());
}

void LocalizerController::OpenTranslationModel(const QString& path) { OpenTranslationModels({path}); }

void LocalizerController::AddTranslationModel(const QString& path) {
  OpenTranslationModels(translation_paths_ + QStringList{path});
}

void LocalizerController::OpenTranslationModels(const QStringList& paths) {
  LoadStageModels(tr("translation model"), paths, &translation_load_generation_, translation_paths_,
                  translation_nets_, [this](const Nets& nets, const QStringList& paths) {
    translation_nets_ = nets;
    translation_paths_ = paths;
    panel_->SetTranslationModel(FileNameList(paths));
    panel_->SetTranslationIterations(static_cast<int>(nets.size()));
  });
}

void LocalizerController::OpenForwardModels(const QStringList& paths) {
  LoadStageModels(tr("forward model"), paths, &forward_load_generation_, forward_paths_, forward_nets_,
                  [this](const Nets& nets, const QStringList& paths) {
    forward_nets_ = nets;
    forward_paths_ = paths;
    panel_->SetForwardModel(FileNameList(paths));
  });
}

void LocalizerController::CloseForwardModels() {
  ++forward_load_generation_;
  forward_nets_.clear();
  forward_paths_.clear();
  panel_->SetForwardModel({});
}

void LocalizerController::OpenWideModel(const QString& path) {
  LoadStageModels(tr("wide model"), {path}, &wide_load_generation_, {}, {},
                  [this](const Nets& nets, const QStringList& paths) {
    wide_net_ = nets.front();
    panel_->SetWideModel(QFileInfo(paths.front()).fileName());
  });
}

Result<std::shared_ptr<const localize::Localizer>> LocalizerController::MakeLocalizer(StepPlan* step, int* stage,
                                                                                     std::vector<QString>* stage_names,
                                                                                     bool one_thread) const {
  using R = Result<std::shared_ptr<const localize::Localizer>>;
  if (stage) *stage = 0;
  if (stage_names) stage_names->clear();  // NMI: no names (one stage)
  auto renderer = session_->renderer();
  if (!renderer) return R::Error("no map is open");
  const auto values = panel_->values();
  const QString method = values.method;
  if (method == "nmi") {
    localize::NmiLocalizerOptions o;
    auto channel = localize::ParseNmiChannel(values.nmi_channel.toStdString());
    if (!channel.ok()) return channel.status();
    o.channel = *channel;
    if (one_thread) o.render.threads = 1;
    if (step) {
      // A step: one level from the last estimate, its simplex as small as the level after
      // the rows so far (NMI's trace has a row per simplex update, not per level).
      const int done = static_cast<int>(iterations_.size());
      o.step_trans_m *= std::pow(o.level_shrink, done);
      o.step_rot_deg *= std::pow(o.level_shrink, done);
      o.levels = 1;
      step->start = iterations_.empty() ? *initial_ : iterations_.back().pose_after;
      step->iterations = 1;
    }
    return std::shared_ptr<const localize::Localizer>(std::make_shared<localize::NmiLocalizer>(renderer, o));
  }
  if (!net_) return R::Error("the " + method.toStdString() + " method needs a model: File > Open model");
  const bool is_enforcenet = net_->config().has_value_head();
  if ((method == "enforcenet") != is_enforcenet)
    return R::Error("the open model is a " + model::ArchitectureName(net_->config().arch) + " model, not " +
                    method.toStdString());
  localize::LearnedLocalizerOptions o;
  o.seed = static_cast<uint64_t>(values.seed);
  o.num_candidates = values.candidates;
  o.max_iterations = values.max_iterations;
  if (one_thread) o.threads = o.render.threads = 1;  // the later stages derive theirs from o
  auto fusion = localize::ParseCandidateFusion(values.fusion.toStdString());
  if (!fusion.ok()) return fusion.status();
  o.fusion = *fusion;
  // The Manhattan stage needs the map's axes (found when it was loaded; a map without them
  // skips the stage, as its load said).
  const std::optional<double> axes_yaw = session_->manhattan_yaw_rad();
  const bool manhattan = values.manhattan && axes_yaw.has_value();
  localize::ManhattanOptions manhattan_options;
  manhattan_options.axes_yaw_rad = axes_yaw.value_or(0.0);
  manhattan_options =
      values.manhattan_wider ? manhattan_options.WithWideSearch() : manhattan_options.WithNarrowSearch();
  const bool translation = manhattan && !translation_nets_.empty();

  // The stages in order, as camloc-cli localize chains them (localize::PlanChain): the
  // model (in its place the wide model when far guesses are asked for) with the panel's
  // candidates and iterations, then the refine stages (plain regression, one pose an
  // iteration, each with its model), the Manhattan stage, the translation stages (for k
  // below the number open the k-th translation model, the last one for those beyond, as
  // camloc-cli localize given --translation-model for each stage) and the forward stages
  // (the forward part of the prediction alone, one for each forward model open).
  const bool wide = values.wide && wide_net_;
  const std::shared_ptr<const model::PoseNet> first_net = wide ? wide_net_ : net_;
  localize::ChainShape shape;
  if (!refine_nets_.empty() && values.refine_iterations > 0)
    for (size_t s = 0; s < refine_nets_.size(); ++s) shape.refine.push_back({values.refine_iterations, 1});
  shape.manhattan = manhattan;
  shape.translation = translation ? std::max(1, values.translation_iterations) : 0;
  shape.forward = translation ? static_cast<int>(forward_nets_.size()) : 0;
  shape.forward_vertical = values.forward_vertical;
  if (Status st = shape.Check(); !st.ok()) return st;
  const std::vector<localize::PlannedStage> plan = localize::PlanChain(o, shape);
  const int manhattan_levels = static_cast<int>(manhattan_options.sigma_deg.size());
  // What the stages run: each translation stage k the k-th translation model open, the
  // last one for those beyond.
  localize::ChainStages with;
  with.first = std::make_shared<const localize::PoseNetPredictor>(first_net);
  for (const auto& net : refine_nets_) with.refine.push_back(std::make_shared<const localize::PoseNetPredictor>(net));
  std::vector<std::shared_ptr<const localize::PosePredictor>> translation_predictors;
  for (const auto& net : translation_nets_) translation_predictors.push_back(localize::MakeTranslationPredictor(net));
  for (int k = 0; k < shape.translation; ++k)
    with.translation.push_back(translation_predictors[std::min(static_cast<size_t>(k), translation_predictors.size() - 1)]);
  for (const auto& net : forward_nets_) with.forward.push_back(localize::MakeTranslationPredictor(net));
  if (manhattan) with.manhattan = std::make_shared<const localize::ManhattanLocalizer>(manhattan_options);
  // Stage i of the plan, only its first `iterations` iterations (a Step's, which are a
  // Run's first ones: same candidates, same spreads; the Manhattan stage's first levels).
  auto make_stage = [&](size_t i, int iterations) -> R {
    const localize::PlannedStage& p = plan[i];
    localize::LearnedLocalizerOptions r = p.options;
    r.max_iterations = std::min(r.max_iterations, iterations);
    localize::ChainStages w = with;
    if (p.kind == localize::StageKind::kManhattan) {
      localize::ManhattanOptions levels = manhattan_options;
      levels.sigma_deg.resize(static_cast<size_t>(std::min(iterations, manhattan_levels)));
      w.manhattan = std::make_shared<const localize::ManhattanLocalizer>(levels);
    }
    return localize::MakePlannedStage(p, r, renderer, w);
  };
  // The stages' names, numbered as IterationTrace::stage numbers them.
  std::vector<QString> names;
  for (const localize::PlannedStage& p : plan) {
    const auto numbered = [&p](const QString& first, const QString& later) {
      return p.index == 0 ? first : later.arg(p.index + 1);
    };
    switch (p.kind) {
      case localize::StageKind::kFirst: names.push_back(wide ? tr("wide") : QString()); break;
      case localize::StageKind::kRefine: names.push_back(numbered(tr("refine"), tr("refine %1"))); break;
      case localize::StageKind::kManhattan: names.push_back(tr("manhattan")); break;
      case localize::StageKind::kNmi: names.push_back(tr("nmi")); break;
      case localize::StageKind::kTranslation:
        names.push_back(numbered(tr("translation"), tr("translation %1")));
        break;
      case localize::StageKind::kForward: names.push_back(numbered(tr("forward"), tr("forward %1"))); break;
    }
  }
  if (stage_names) *stage_names = names;

  if (step) {
    // A step is the next iteration a Run would make after the rows so far: the stage of
    // the last row goes on unless it has made all its iterations (levels) or, a learned
    // stage that scores candidates or regresses the whole pose, converged; then the next
    // stage begins; beyond the last, the last stage again. The step re-runs its stage from
    // where the stage began for as many iterations as it has made, plus one, and keeps the
    // last: a Run's iterations exactly, since a stage's iterations draw their candidates
    // from one sequence (frame seeded).
    const int num_stages = static_cast<int>(plan.size());
    auto iterations_of = [&](int s) {
      const localize::PlannedStage& p = plan[static_cast<size_t>(s)];
      return p.learned() ? p.options.max_iterations : manhattan_levels;
    };
    int s = 0, made = 0;
    step->start = *initial_;
    if (!iterations_.empty()) {
      const localize::IterationTrace& last = iterations_.back();
      size_t first = iterations_.size() - 1;
      while (first > 0 && iterations_[first - 1].stage == last.stage) --first;
      const int ran = static_cast<int>(iterations_.size() - first);
      const bool in_plan = last.stage >= 0 && last.stage < num_stages;
      const bool whole_pose = in_plan && (plan[static_cast<size_t>(last.stage)].kind == localize::StageKind::kFirst ||
                                          plan[static_cast<size_t>(last.stage)].kind == localize::StageKind::kRefine);
      const bool converged = whole_pose && last.step_trans_m < o.stop_trans_m && last.step_rot_deg < o.stop_rot_deg;
      if (in_plan && ran < iterations_of(last.stage) && !converged) {
        s = last.stage;
        made = ran;
        step->start = iterations_[first].pose_before;
      } else {
        s = in_plan && last.stage + 1 < num_stages ? last.stage + 1 : num_stages - 1;
        step->start = last.pose_after;
      }
    }
    step->iterations = made + 1;
    if (stage) *stage = s;
    return make_stage(static_cast<size_t>(s), made + 1);
  }
  return localize::MakeChain(plan, renderer, with);
}

Result<localize::Frame> LocalizerController::LoadFrame(const SequenceData* seq, int frame) {
  if (!seq || frame < 0 || frame >= static_cast<int>(seq->size())) return Result<localize::Frame>::Error("no frame");
  auto img = io::ReadColorImage(seq->image_paths[frame]);
  if (!img.ok()) return img.status();
  localize::Frame f;
  f.image = *img;
  f.camera = seq->calib.camera;
  f.index = frame;
  if (frame < static_cast<int>(seq->gt.stamps.size())) f.stamp_s = seq->gt.stamps[frame];
  if (Status s = localize::CheckFrame(f); !s.ok()) return Result<localize::Frame>::Error(seq->image_paths[frame] + ": " + s.message());
  return f;
}

std::optional<Pose> LocalizerController::MakeInitialGuess(int frame) const {
  const auto v = panel_->values();
  if (v.init_mode == 2) {
    const auto& m = v.manual;
    return Pose::FromRollPitchYaw(DegToRad(m[3]), DegToRad(m[4]), DegToRad(m[5]), Eigen::Vector3d(m[0], m[1], m[2]));
  }
  if (v.init_mode == 1) {
    for (const auto& [name, est] : session_->estimates())
      if (frame > 0 && frame - 1 < static_cast<int>(est.world_from_camera.size()) && est.world_from_camera[frame - 1])
        return *est.world_from_camera[frame - 1];
    // Without a previous estimate fall through to ground truth + noise.
  }
  auto gt = session_->GroundTruth(frame);
  if (!gt) return std::nullopt;
  // Seeded per frame: the guess camloc-cli localize --init gt-noise --seed draws.
  return localize::GroundTruthNoiseGuess(*gt, static_cast<uint64_t>(v.seed), frame,
                                         PerturbationRange::Symmetric(v.trans_noise_m, v.rot_noise_deg));
}

void LocalizerController::Reset() {
  initial_ = MakeInitialGuess(session_->frame());
  iterations_.clear();
  iteration_stage_names_.clear();
  if (!initial_) Q_EMIT session_->Log(2, tr("no initial guess: this frame has no ground truth; set one by hand"));
  ShowIterations();
}

void LocalizerController::Step() { LocalizeCurrentFrame(/*single_step=*/true); }

void LocalizerController::Run() { LocalizeCurrentFrame(/*single_step=*/false); }

void LocalizerController::LocalizeCurrentFrame(bool single_step) {
  if (busy_) return;
  if (!initial_) Reset();
  if (!initial_) return;
  int stage = 0;
  std::vector<QString> stage_names;
  // On one thread, as camloc-cli localize computes a frame: a Run gives the CLI's estimate
  // of this frame for the same settings and seed.
  StepPlan plan;
  auto loc = MakeLocalizer(single_step ? &plan : nullptr, &stage, &stage_names, /*one_thread=*/true);
  // A Run from several starts when the panel asks for them (the iterations shown are the
  // chosen start's); a Step follows the guess's own run.
  const auto values = panel_->values();
  const int starts = values.starts;
  if (loc.ok() && !single_step) loc = WithStarts(*loc, values);
  if (!loc.ok()) {
    Q_EMIT session_->Log(2, QString::fromStdString(loc.message()));
    return;
  }
  if (single_step && starts > 1 && iterations_.empty())
    Q_EMIT session_->Log(0, tr("step: Steps follow the guess's own run; Run and Run sequence use the %1 starts")
                                .arg(starts));
  auto frame = LoadFrame(session_->sequence().get(), session_->frame());
  if (!frame.ok()) {
    Q_EMIT session_->Log(2, QString::fromStdString(frame.message()));
    return;
  }
  // A step goes on from where its stage began (plan); a run starts again from the guess.
  const Pose start = single_step ? plan.start : *initial_;
  const std::optional<Pose> last_pose =
      single_step && !iterations_.empty() ? std::optional<Pose>(iterations_.back().pose_after) : std::nullopt;
  busy_ = true;
  panel_->SetBusy(true);
  const int at_frame = session_->frame();
  auto localizer = *loc;
  auto f = *frame;
  const QString name = single_step ? tr("localizer step") : tr("localize frame %1").arg(at_frame);
  jobs_->Start(name, [this, localizer, f, start, at_frame, single_step, stage, stage_names, last_pose,
                      starts](Progress& p) -> JobRunner::Continuation {
    const OneComputeThread compute_threads(true);
    auto r = localizer->Localize(f, start, &p);
    return [this, r, at_frame, single_step, stage, stage_names, last_pose, starts] {
      busy_ = false;
      panel_->SetBusy(false);
      if (!r.ok()) {
        Q_EMIT session_->Log(2, QString::fromStdString(r.message()));
        return;
      }
      if (session_->frame() != at_frame) return;  // the user moved on
      const auto name_of = [&stage_names](int s) {
        if (s == -1) return tr("starts mean");  // MultiStartLocalizer's mean of the agreeing ends
        return s >= 0 && s < static_cast<int>(stage_names.size()) ? stage_names[static_cast<size_t>(s)] : QString();
      };
      if (single_step) {
        if (!r->iterations.empty()) {
          // The stage's earlier iterations are the rows before; if the settings changed
          // since the stage began they are not, and the step is the current settings'.
          if (last_pose) {
            double moved_m = 0, turned_deg = 0;
            localize::PoseStep(*last_pose, r->iterations.back().pose_before, &moved_m, &turned_deg);
            if (moved_m > 1e-6 || turned_deg > 1e-4)
              Q_EMIT session_->Log(1, tr("step: with the current settings this stage's iterations so far end %1 cm, "
                                         "%2° from the last row's estimate; this step goes on from there "
                                         "(Reset starts the frame again)")
                                          .arg(moved_m * 100, 0, 'f', 1).arg(turned_deg, 0, 'f', 2));
          }
          iterations_.push_back(r->iterations.back());
          iterations_.back().stage = stage;
          iteration_stage_names_.resize(iterations_.size() - 1);
          iteration_stage_names_.push_back(name_of(stage));
        }
      } else {
        iterations_ = r->iterations;
        iteration_stage_names_.clear();
        for (const auto& it : iterations_) iteration_stage_names_.push_back(name_of(it.stage));
        QString status = tr("%1 after %2 iterations, %3 ms")
                             .arg(QString::fromStdString(localize::ToString(r->stop_reason)))
                             .arg(r->iterations.size()).arg(r->total_ms, 0, 'f', 1);
        if (r->agreeing_starts > 0)
          status += tr("; %1 of %2 starts agree, the others end %3 cm away (median)")
                        .arg(r->agreeing_starts).arg(starts).arg(r->start_spread_m * 100, 0, 'f', 1);
        panel_->SetStatus(status);
      }
      ShowIterations();
      SelectIteration(static_cast<int>(iterations_.size()) - 1);
    };
  });
}

Result<std::shared_ptr<const localize::Localizer>> LocalizerController::WithStarts(
    std::shared_ptr<const localize::Localizer> localizer, const widgets::LocalizerPanelValues& values) const {
  using R = Result<std::shared_ptr<const localize::Localizer>>;
  if (values.starts <= 1) return localizer;
  // From several starts around each guess, as camloc-cli localize --starts.
  localize::MultiStartOptions mo;
  mo.starts = values.starts;
  mo.spread_trans_m = values.start_spread_m;
  mo.spread_rot_deg = values.start_spread_deg;
  mo.seed = static_cast<uint64_t>(values.seed);
  mo.fusion = values.start_mean ? localize::StartFusion::kMean : localize::StartFusion::kChosen;
  if (Status st = mo.Check(); !st.ok()) return R::Error(st.message());
  return std::shared_ptr<const localize::Localizer>(std::make_shared<localize::MultiStartLocalizer>(localizer, mo));
}

void LocalizerController::RunSequence() {
  if (busy_) return;
  auto seq = session_->sequence();
  if (!seq) {
    Q_EMIT session_->Log(2, tr("open a sequence first"));
    return;
  }
  const auto values = panel_->values();
  // Frames several at once, each on one thread, as camloc-cli localize runs them: the
  // results then depend neither on the core count nor on how many run at once. From the
  // previous frame's estimate, one at a time on every thread.
  const bool previous = values.init_mode == 1;
  auto loc = MakeLocalizer(nullptr, nullptr, nullptr, /*one_thread=*/!previous);
  if (!loc.ok()) {
    Q_EMIT session_->Log(2, QString::fromStdString(loc.message()));
    return;
  }
  auto started = WithStarts(*loc, values);
  if (!started.ok()) {
    Q_EMIT session_->Log(2, QString::fromStdString(started.message()));
    return;
  }
  std::shared_ptr<const localize::Localizer> localizer = *started;
  busy_ = true;
  panel_->SetBusy(true);
  sequence_job_ = jobs_->Start(tr("localize %1 (%2)").arg(QString::fromStdString(seq->name), values.method),
      [this, localizer, seq, values, previous](Progress& p) -> JobRunner::Continuation {
    // Each frame from its seeded guess, or from the previous frame's estimate; frames
    // localized before a failure are kept.
    const int n = static_cast<int>(seq->size());
    localize::SequenceOptions so;
    so.from_previous = previous;
    so.workers = previous ? 1 : HardwareThreads();
    const OneComputeThread compute_threads(!previous);
    so.label = "localizing";
    so.frame_name = [&seq](int i) { return seq->image_paths[static_cast<size_t>(i)]; };
    const auto load = [&seq](int i) { return LoadFrame(seq.get(), i); };
    const auto guess = [&seq, &values](int i) -> Result<Pose> {
      if (i >= static_cast<int>(seq->gt.size()))
        return Result<Pose>::Error("frame " + std::to_string(i) + " has no ground truth to perturb");
      return localize::GroundTruthNoiseGuess(seq->gt.poses[i], static_cast<uint64_t>(values.seed), i,
                                             PerturbationRange::Symmetric(values.trans_noise_m, values.rot_noise_deg));
    };
    const localize::SequenceRun run = localize::LocalizeSequence(*localizer, 0, n, load, guess, so, &p);
    if (run.done.empty() && !run.failure.empty()) throw std::runtime_error(run.failure);
    Estimate est;
    est.name = values.method.toStdString();
    est.world_from_camera.resize(seq->size());
    est.value.assign(seq->size(), std::numeric_limits<double>::quiet_NaN());
    if (values.starts > 1) est.start_spread_m.assign(seq->size(), std::numeric_limits<double>::quiet_NaN());
    for (const auto& f : run.done) {
      est.world_from_camera[static_cast<size_t>(f.frame)] = f.result.world_from_camera;
      est.value[static_cast<size_t>(f.frame)] = f.result.value;
      if (values.starts > 1) est.start_spread_m[static_cast<size_t>(f.frame)] = f.result.start_spread_m;
    }
    const int kept = static_cast<int>(run.done.size());
    return [this, est, kept, n, failure = run.failure, cancelled = run.cancelled]() mutable {
      // A run that stopped early does not replace a whole estimate of the same name: it is
      // added beside it, as "<method> (stopped)".
      const std::string whole = est.name;
      const bool replaced = kept < n && session_->estimates().count(whole) > 0;
      if (replaced) est.name += " (stopped)";
      session_->SetEstimate(est);
      Q_EMIT session_->Log(0, tr("estimate '%1' added").arg(QString::fromStdString(est.name)));
      const QString keeps = replaced ? tr("; '%1' is kept as it was").arg(QString::fromStdString(whole)) : QString();
      if (!failure.empty())
        Q_EMIT session_->Log(2, tr("localization stopped: %1 (the %2 of %3 frames localized before are kept%4)")
                                    .arg(QString::fromStdString(failure)).arg(kept).arg(n).arg(keeps));
      else if (cancelled)
        Q_EMIT session_->Log(1, tr("localization cancelled: %1 of %2 frames localized%3").arg(kept).arg(n).arg(keeps));
    };
  });
}

void LocalizerController::ShowIterations() {
  session_->RemoveFramePosesWithPrefix("initial guess");
  session_->RemoveFramePosesWithPrefix("iteration");
  session_->RemoveFramePosesWithPrefix("candidate");
  std::vector<widgets::IterationRow> rows;
  auto gt = session_->GroundTruth(session_->frame());
  auto row_for = [&](const Pose& p, double value, double ms, const QString& step) {
    widgets::IterationRow r;
    r.pose = PoseText(p);
    r.step = step;
    r.value = value;
    r.ms = ms;
    if (gt) {
      const PoseError e = ComputePoseError(p, *gt);
      r.error_m = e.trans_m;
      r.error_deg = e.rot_deg();
    }
    return r;
  };
  if (initial_) {
    rows.push_back(row_for(*initial_, std::numeric_limits<double>::quiet_NaN(), 0, QString()));
    session_->SetFramePose("initial guess", *initial_);
  }
  for (size_t k = 0; k < iterations_.size(); ++k) {
    const auto& it = iterations_[k];
    const QString step = QStringLiteral("%1 cm, %2°").arg(it.step_trans_m * 100, 0, 'f', 1).arg(it.step_rot_deg, 0, 'f', 2);
    const QString stage_name = k < iteration_stage_names_.size() ? iteration_stage_names_[k] : QString();
    const QString label = stage_name.isEmpty() ? step : tr("%1: %2").arg(stage_name, step);
    rows.push_back(row_for(it.pose_after, it.value, it.total_ms, label));
    session_->SetFramePose("iteration " + std::to_string(k + 1), it.pose_after);
  }
  panel_->SetIterations(rows);
  Q_EMIT Updated();
}

void LocalizerController::SelectIteration(int k) {
  session_->RemoveFramePosesWithPrefix("candidate");
  if (k < 0) {
    view_options_->SelectPose("initial guess");
    return;
  }
  if (k >= static_cast<int>(iterations_.size())) return;
  const auto& it = iterations_[k];
  for (size_t c = 0; c < it.candidates.size(); ++c)
    session_->SetFramePose("candidate " + std::to_string(c), it.candidates[c].world_from_camera);
  view_options_->SelectPose("iteration " + std::to_string(k + 1));
  panel_->SelectIteration(k);  // its row: k + 1 (row 0 is the guess)
}

void LocalizerController::Save() {
  if (session_->estimates().empty()) {
    Q_EMIT session_->Log(1, tr("no estimated trajectory to save: run the sequence first"));
    return;
  }
  QStringList names;
  for (const auto& [name, est] : session_->estimates()) names << QString::fromStdString(name);
  QString name = names.front();
  if (names.size() > 1) {
    // The estimate set last (the latest Run sequence's or opened trajectory) first.
    bool ok = false;
    const Estimate* latest = session_->latest_estimate();
    const int at = latest ? static_cast<int>(names.indexOf(QString::fromStdString(latest->name))) : 0;
    name = QInputDialog::getItem(nullptr, tr("Save estimated trajectory"), tr("Estimate:"), names, std::max(0, at),
                                 false, &ok);
    if (!ok) return;
  }
  QString file = name;
  file.replace(QRegularExpression(QStringLiteral("[^A-Za-z0-9._-]+")), QStringLiteral("-"));
  const QString path = QFileDialog::getSaveFileName(nullptr, tr("Save estimated trajectory '%1'").arg(name),
                                                    file + ".tum", tr("TUM (*.tum *.txt);;KITTI (*.kitti)"));
  if (path.isEmpty()) return;
  SaveEstimate(name, path);
}

bool LocalizerController::SaveEstimate(const QString& name, const QString& path) {
  const auto found = session_->estimates().find(name.toStdString());
  auto seq = session_->sequence();
  if (found == session_->estimates().end() || !seq) {
    Q_EMIT session_->Log(2, tr("no estimate '%1' to save").arg(name));
    return false;
  }
  const Estimate& est = found->second;
  Trajectory t;
  for (size_t i = 0; i < est.world_from_camera.size(); ++i)
    if (est.world_from_camera[i])
      t.Add(i < seq->gt.stamps.size() ? seq->gt.stamps[i] : static_cast<double>(i), *est.world_from_camera[i]);
  const auto fmt = path.endsWith(".kitti") ? io::TrajectoryFormat::kKitti : io::TrajectoryFormat::kTum;
  const Status s = io::WriteTrajectory(path.toStdString(), t, fmt);
  if (!s.ok()) {
    Q_EMIT session_->Log(2, QString::fromStdString(s.message()));
    return false;
  }
  Q_EMIT session_->Log(0, tr("saved %1 poses of '%2' to %3").arg(t.size()).arg(name, path));
  return true;
}

}  // namespace camloc::app
