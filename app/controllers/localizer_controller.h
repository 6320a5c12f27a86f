// Interactive localization of the current frame (Step, Run, Reset, stepping through the
// iterations in every view) and localization of the whole sequence in the background.
#pragma once

#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/localize/localizer.h"

namespace camloc::model {
class PoseNet;
}
namespace camloc::widgets {
class LocalizerPanel;
struct LocalizerPanelValues;
class ViewOptions;
}  // namespace camloc::widgets

namespace camloc::app {

class Session;
class JobRunner;
struct SequenceData;

class LocalizerController : public QObject {
  Q_OBJECT

 public:
  LocalizerController(Session* session, JobRunner* jobs, widgets::LocalizerPanel* panel,
                      widgets::ViewOptions* view_options, QObject* parent = nullptr);

  void Reset();
  void Step();
  void Run();
  void RunSequence();
  bool busy() const { return busy_; }
  const std::vector<localize::IterationTrace>& iterations() const { return iterations_; }
  std::optional<Pose> initial() const { return initial_; }
  bool model_loaded() const { return static_cast<bool>(net_); }
  bool refine_model_loaded() const { return !refine_nets_.empty(); }
  int refine_stage_count() const { return static_cast<int>(refine_nets_.size()); }
  const model::PoseNet* refine_net(int stage) const { return refine_nets_.at(static_cast<size_t>(stage)).get(); }
  // The translation-only stages run after the Manhattan stage (networks trained on guesses
  // with little rotation error), in order, read off the GUI thread in one job; a missing or
  // bad file is logged and the stages already open kept. Opening sets the panel's count of
  // translation stages to the models' (more stages repeat the last model). Open replaces
  // the stages with one model, Add appends one.
  void OpenTranslationModels(const QStringList& paths);
  void OpenTranslationModel(const QString& path);
  void AddTranslationModel(const QString& path);
  bool translation_model_loaded() const { return !translation_nets_.empty(); }
  int translation_model_count() const { return static_cast<int>(translation_nets_.size()); }
  // How many different networks the translation stages use (a file given twice is read once).
  int translation_network_count() const;
  // The forward stages: after the translation stages (only when they run), one for each
  // model, of which only the forward part (camera z) of the prediction is applied (as
  // camloc-cli localize --forward-model); read off the GUI thread like the translation
  // models, a bad file logged and the stages already open kept.
  void OpenForwardModels(const QStringList& paths);
  void CloseForwardModels();  // no forward stages (a load on its way is dropped)
  int forward_model_count() const { return static_cast<int>(forward_nets_.size()); }
  // The first stage for far guesses (a network trained on guesses up to +-2 m / +-10 deg),
  // run in the model's place when the panel's "wide stage first" is checked; read off the
  // GUI thread, a bad file logged and the stage already open kept.
  void OpenWideModel(const QString& path);
  bool wide_model_loaded() const { return static_cast<bool>(wide_net_); }
  // Writes the estimate `name` as TUM (KITTI when `path` ends in .kitti; frames without an
  // estimate left out); false, logged, when there is none of that name or the write fails.
  // Save trajectory asks which estimate (the one set last first) and where.
  bool SaveEstimate(const QString& name, const QString& path);
  // Shows iteration k (0-based; -1 = the initial guess) of the current frame's trace: its
  // row in the table, its pose in the views and its candidates (the panel's row selection,
  // the error plots' iterations tab).
  void SelectIteration(int k);

 Q_SIGNALS:
  void Updated();

 private:
  // What a Step runs: `iterations` iterations (levels) of one stage from `start`, where
  // that stage began; the last of them is the step, the ones before are the rows shown.
  struct StepPlan {
    Pose start;
    int iterations = 1;
  };
  // A localizer for the panel's method. `step` null: the full schedule, which chains, as
  // camloc-cli localize does, the model (or in its place the wide model, when checked and
  // open), the refine stages (each the refine iterations), the Manhattan stage's two
  // levels (when checked), the translation stage's iterations (when a translation model is
  // open: that many stages, the open translation models in order, the last repeated), then
  // the forward stages (one for each forward model open, "forward", "forward 2", ...).
  // `step` non-null: the next iteration a Run would make after
  // iterations_ (the iteration of the stage it falls in, or a level of the Manhattan
  // stage; the last stage again beyond them all; for NMI one level from the last
  // estimate), with *step filled in. *stage receives the step's stage number
  // (IterationTrace::stage). `stage_names` receives the rows' name of each stage number of
  // what is built: "" for the model ("wide" for the wide one), "refine", "refine 2", ...,
  // "manhattan", "translation", "translation 2", ...
  // `one_thread`: every stage computes on one thread (frames run at once, each on its own;
  // localize::LocalizeSequence).
  Result<std::shared_ptr<const localize::Localizer>> MakeLocalizer(StepPlan* step, int* stage = nullptr,
                                                                   std::vector<QString>* stage_names = nullptr,
                                                                   bool one_thread = false) const;
  // `localizer` run from values.starts starts a frame (MultiStartLocalizer, as camloc-cli
  // localize --starts), or itself for one start; an error for bad start options.
  Result<std::shared_ptr<const localize::Localizer>> WithStarts(std::shared_ptr<const localize::Localizer> localizer,
                                                                const widgets::LocalizerPanelValues& values) const;
  using Nets = std::vector<std::shared_ptr<const model::PoseNet>>;
  // Reads a stage's models (`paths`, in order) off the GUI thread, reusing those of
  // `open_paths` already read (`open_nets`), and hands them to `keep` on the GUI thread
  // unless a later load of the same kind (`*generation`) started since; each is logged
  // ("refine model PATH: enforcenet, N parameters"). A missing or bad file is logged, `keep`
  // not called and what was open stays.
  void LoadStageModels(const QString& what, const QStringList& paths, int* generation, const QStringList& open_paths,
                       const Nets& open_nets, std::function<void(const Nets&, const QStringList&)> keep);
  // The next iteration of a Run (Step; the same iterations as a Run, one at a time) or a
  // full run from the initial guess.
  void LocalizeCurrentFrame(bool single_step);
  static Result<localize::Frame> LoadFrame(const SequenceData* seq, int frame);
  std::optional<Pose> MakeInitialGuess(int frame) const;
  void ShowIterations();
  void LoadModel();
  void LoadRefineModel();
  void Save();

  Session* session_;
  JobRunner* jobs_;
  widgets::LocalizerPanel* panel_;
  widgets::ViewOptions* view_options_;
  std::shared_ptr<const model::PoseNet> net_;
  std::vector<std::shared_ptr<const model::PoseNet>> refine_nets_;  // the refine stages, in order
  QStringList refine_paths_;  // the files refine_nets_ were loaded from (reused by a reload)
  int refine_load_generation_ = 0;  // the latest LoadRefineModel's; older loads are dropped
  std::vector<std::shared_ptr<const model::PoseNet>> translation_nets_;  // the translation stages, in order
  QStringList translation_paths_;      // the files translation_nets_ were loaded from
  int translation_load_generation_ = 0;  // the latest OpenTranslationModels'; older loads are dropped
  std::vector<std::shared_ptr<const model::PoseNet>> forward_nets_;  // the forward stages, in order
  QStringList forward_paths_;
  int forward_load_generation_ = 0;
  int wide_load_generation_ = 0;
  std::shared_ptr<const model::PoseNet> wide_net_;
  // The stage name of each of iterations_, fixed when it ran (the panel may change since).
  std::vector<QString> iteration_stage_names_;
  std::optional<Pose> initial_;
  std::vector<localize::IterationTrace> iterations_;
  bool busy_ = false;
  int sequence_job_ = -1;
};

}  // namespace camloc::app
