#include "widgets/localizer_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <initializer_list>

namespace camloc::widgets {

LocalizerPanel::LocalizerPanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  auto* form = new QFormLayout();
  method_ = new QComboBox(this);
  method_->addItems({"enforcenet", "poseregression", "nmi"});
  method_->setToolTip(tr("enforcenet / poseregression need a model (File > Open model); nmi needs none"));
  form->addRow(tr("Method"), method_);
  auto* cand = new QHBoxLayout();
  candidates_ = new QSpinBox(this);
  candidates_->setRange(1, 64);
  candidates_->setValue(4);
  candidates_->setSuffix(tr(" poses"));
  candidates_->setToolTip(tr("Learned methods: poses the network sees per iteration, the estimate included"));
  fusion_ = new QComboBox(this);
  fusion_->addItems({"best", "mean", "weighted"});
  fusion_->setToolTip(tr("best: the highest-valued candidate's correction (EnforceNet); mean: the mean of all "
                         "corrections; weighted: their mean weighted by the values"));
  cand->addWidget(candidates_);
  cand->addWidget(fusion_);
  form->addRow(tr("Candidates"), cand);
  wide_ = new QCheckBox(tr("wide stage first"), this);
  wide_->setChecked(false);
  wide_->setToolTip(tr("Learned methods, for guesses off by up to 2 m / 10 degrees: a network trained on such "
                       "guesses (File > Open wide model) takes the model's place as the first stage. Checking it "
                       "sets 1 candidate and 3 refine iterations (the far-guess chain); "
                       "unchecking puts back the earlier values. From guesses within 0.5 m / 5 degrees it does "
                       "harm: leave it off"));
  // The model-name labels may be cut short rather than widen the dock (and with it the
  // window, past a laptop's screen, once long chains are open); their tooltips hold the names.
  const auto shrinkable = [](QLabel* label) { label->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred); };
  wide_model_ = new QLabel(tr("no wide model"), this);
  shrinkable(wide_model_);
  auto* wide_row = new QHBoxLayout();
  wide_row->addWidget(wide_);
  wide_row->addWidget(wide_model_, 1);
  form->addRow(tr("Far guesses"), wide_row);
  max_iterations_ = new QSpinBox(this);
  max_iterations_->setRange(1, 50);
  max_iterations_->setValue(3);
  max_iterations_->setToolTip(tr("Learned methods: Run stops after this many iterations, or earlier when an "
                                 "update moves less than 1 cm and 0.1 degrees"));
  form->addRow(tr("Iterations"), max_iterations_);
  auto* refine = new QHBoxLayout();
  refine_iterations_ = new QSpinBox(this);
  refine_iterations_->setRange(0, 10);
  refine_iterations_->setValue(1);
  refine_iterations_->setSuffix(tr(" it."));
  refine_iterations_->setToolTip(tr("Learned methods: iterations of each refine stage (File > Open refine model, Add refine stage), "
                                    "plain regression from the first model's estimate; 0: off"));
  refine_model_ = new QLabel(tr("no refine model"), this);
  shrinkable(refine_model_);
  refine->addWidget(refine_iterations_);
  refine->addWidget(refine_model_, 1);
  form->addRow(tr("Refine"), refine);
  manhattan_ = new QCheckBox(tr("turn to the map's axes"), this);
  manhattan_->setChecked(true);
  manhattan_->setToolTip(tr("Learned methods: a last stage that corrects the rotation alone from the image's straight "
                            "lines along the garage's three axes (vertical, and the two horizontal ones); the "
                            "position is kept. No map rendering, no learning"));
  manhattan_wider_ = new QCheckBox(tr("up to 6°"), this);
  manhattan_wider_->setChecked(true);
  manhattan_wider_->setToolTip(tr("The Manhattan stage turns up to 6 degrees, not 1.5 (a search within 1.5 degrees "
                                  "beside it; turns beyond 1.5 kept only if they fit the lines clearly better): "
                                  "brings back frames the learned stages left a few degrees off. Unticked: 1.5 "
                                  "degrees at most, the default before"));
  translation_model_ = new QLabel(this);
  shrinkable(translation_model_);
  translation_model_->setToolTip(tr("After the Manhattan stage: one iteration of each of these networks in order, "
                                    "their translation alone"));
  translation_iterations_ = new QSpinBox(this);
  translation_iterations_->setRange(1, 12);
  translation_iterations_->setValue(1);
  translation_iterations_->setPrefix(QString::fromUtf8("× "));
  translation_iterations_->setToolTip(tr("Translation stages: the translation models in order, the last repeated"));
  forward_model_ = new QLabel(this);
  shrinkable(forward_model_);
  forward_vertical_ = new QCheckBox(tr("vertical too"), this);
  forward_vertical_->setChecked(false);
  forward_vertical_->setToolTip(tr("The forward stages also apply the vertical part of their prediction (camera "
                                   "y), only the sideways part dropped: lower medians on the test garages, a "
                                   "slightly higher mean on the unseen ones, so not the default"));
  SetTranslationModel({});
  SetForwardModel({});
  auto* manhattan_row = new QHBoxLayout();
  manhattan_row->addWidget(manhattan_);
  manhattan_row->addWidget(manhattan_wider_, 1);
  form->addRow(tr("Manhattan"), manhattan_row);
  auto* translation_row = new QHBoxLayout();
  translation_row->addWidget(translation_iterations_);
  translation_row->addWidget(translation_model_, 1);
  form->addRow(tr("Translation"), translation_row);
  auto* forward_row = new QHBoxLayout();
  forward_row->addWidget(forward_vertical_);
  forward_row->addWidget(forward_model_, 1);
  form->addRow(tr("Forward"), forward_row);
  nmi_channel_ = new QComboBox(this);
  nmi_channel_->addItems({"auto", "intensity", "depth-edges", "both"});
  nmi_channel_->setToolTip(tr("nmi: what the grey image is compared with: the map's intensity, its "
                              "inverse-depth edges (image gradients against them), or both; auto: "
                              "intensity when the map has it"));
  form->addRow(tr("NMI compares"), nmi_channel_);
  init_ = new QComboBox(this);
  init_->addItems({tr("ground truth + noise"), tr("previous estimate"), tr("by hand")});
  form->addRow(tr("Initial guess"), init_);
  auto* noise = new QHBoxLayout();
  trans_noise_ = new QDoubleSpinBox(this);
  trans_noise_->setRange(0, 5);
  trans_noise_->setSingleStep(0.1);
  trans_noise_->setValue(0.5);
  trans_noise_->setSuffix(" m");
  rot_noise_ = new QDoubleSpinBox(this);
  rot_noise_->setRange(0, 45);
  rot_noise_->setValue(5);
  rot_noise_->setSuffix(QString::fromUtf8(" °"));
  seed_ = new QSpinBox(this);
  seed_->setRange(0, 1000000);
  seed_->setValue(1);
  seed_->setPrefix(tr("seed "));
  noise->addWidget(trans_noise_);
  noise->addWidget(rot_noise_);
  noise->addWidget(seed_);
  form->addRow(tr("Noise (±)"), noise);
  auto* manual = new QGridLayout();
  const char* labels[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i) {
    manual_[i] = new QDoubleSpinBox(this);
    manual_[i]->setRange(i < 3 ? -10000 : -180, i < 3 ? 10000 : 180);
    manual_[i]->setDecimals(i < 3 ? 3 : 2);
    manual_[i]->setSingleStep(i < 3 ? 0.05 : 0.5);
    manual_[i]->setPrefix(QString(labels[i]) + " ");
    manual->addWidget(manual_[i], i / 3, i % 3);
  }
  form->addRow(tr("By hand"), manual);
  auto* starts = new QHBoxLayout();
  starts_ = new QSpinBox(this);
  starts_->setRange(1, 16);
  starts_->setValue(1);
  starts_->setPrefix(QString::fromUtf8("× "));
  starts_->setToolTip(tr("Run and Run sequence: localize each frame from the guess and from this many minus one "
                         "starts around it, and keep the end most of them agree on (the iteration table shows "
                         "that start's run; Step follows the guess's own). How far the others end from it "
                         "(the start spread) tells a failure without ground truth: the Annotations dock "
                         "suggests such frames (camloc-cli localize --starts)"));
  start_spread_m_ = new QDoubleSpinBox(this);
  start_spread_m_->setRange(0, 5);
  start_spread_m_->setSingleStep(0.05);
  start_spread_m_->setValue(0.25);
  start_spread_m_->setPrefix(QString::fromUtf8("± "));
  start_spread_m_->setSuffix(" m");
  start_spread_deg_ = new QDoubleSpinBox(this);
  start_spread_deg_->setRange(0, 45);
  start_spread_deg_->setValue(2.5);
  start_spread_deg_->setPrefix(QString::fromUtf8("± "));
  start_spread_deg_->setSuffix(QString::fromUtf8(" °"));
  start_mean_ = new QCheckBox(tr("mean"), this);
  start_mean_->setChecked(false);
  start_mean_->setToolTip(tr("With several starts: the estimate is the mean of the ends that agree with the "
                             "chosen one (within 10 cm), one more row \"starts mean\" after its run; "
                             "ends that do not agree are left out (camloc-cli localize --start-fusion mean)"));
  starts->addWidget(starts_);
  starts->addWidget(start_spread_m_);
  starts->addWidget(start_spread_deg_);
  starts->addWidget(start_mean_);
  form->addRow(tr("Starts"), starts);
  v->addLayout(form);

  auto* buttons = new QHBoxLayout();
  step_ = new QPushButton(tr("Step"), this);
  step_->setToolTip(tr("The next iteration a Run would make (Steps from a Reset are the Run's iterations)"));
  run_ = new QPushButton(tr("Run"), this);
  run_->setToolTip(tr("Iterate from the initial guess until it converges"));
  reset_ = new QPushButton(tr("Reset"), this);
  reset_->setToolTip(tr("Draw a new initial guess and clear the iterations"));
  buttons->addWidget(step_);
  buttons->addWidget(run_);
  buttons->addWidget(reset_);
  v->addLayout(buttons);

  table_ = new QTableWidget(0, 6, this);
  table_->setHorizontalHeaderLabels({tr("iter"), tr("pose x y z | r p y"), tr("step"), tr("value"), tr("error"), tr("ms")});
  table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  v->addWidget(table_, 1);

  auto* seq = new QHBoxLayout();
  run_seq_ = new QPushButton(tr("Run sequence"), this);
  run_seq_->setToolTip(tr("Localize every frame in the background"));
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setEnabled(false);
  save_ = new QPushButton(tr("Save trajectory..."), this);
  seq->addWidget(run_seq_);
  seq->addWidget(cancel_);
  seq->addWidget(save_);
  v->addLayout(seq);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  v->addWidget(status_);

  connect(method_, &QComboBox::currentTextChanged, this, [this] { UpdateEnabled(); });
  connect(manhattan_, &QCheckBox::toggled, this, [this] { UpdateEnabled(); });
  connect(wide_, &QCheckBox::toggled, this, [this](bool on) {
    // The far-guess chain's translation stages are the default chain's: left as they are.
    if (on) {
      before_wide_ = {candidates_->value(), refine_iterations_->value()};
      if (wide_settings_[0] > 0) candidates_->setValue(wide_settings_[0]);
      if (wide_settings_[1] > 0) refine_iterations_->setValue(wide_settings_[1]);
    } else {
      candidates_->setValue(before_wide_[0]);
      refine_iterations_->setValue(before_wide_[1]);
    }
  });
  UpdateEnabled();
  connect(step_, &QPushButton::clicked, this, &LocalizerPanel::StepRequested);
  connect(run_, &QPushButton::clicked, this, &LocalizerPanel::RunRequested);
  connect(reset_, &QPushButton::clicked, this, &LocalizerPanel::ResetRequested);
  connect(run_seq_, &QPushButton::clicked, this, &LocalizerPanel::RunSequenceRequested);
  connect(cancel_, &QPushButton::clicked, this, &LocalizerPanel::CancelRequested);
  connect(save_, &QPushButton::clicked, this, &LocalizerPanel::SaveRequested);
  connect(table_, &QTableWidget::currentCellChanged, this,
          [this](int row, int, int, int) { Q_EMIT IterationSelected(row - 1); });
}

LocalizerPanelValues LocalizerPanel::values() const {
  LocalizerPanelValues v;
  v.method = method_->currentText();
  v.candidates = candidates_->value();
  v.fusion = fusion_->currentText();
  v.max_iterations = max_iterations_->value();
  v.refine_iterations = refine_iterations_->value();
  v.manhattan = manhattan_->isChecked();
  v.manhattan_wider = manhattan_wider_->isChecked();
  v.wide = wide_->isChecked();
  v.translation_iterations = translation_iterations_->value();
  v.forward_vertical = forward_vertical_->isChecked();
  v.starts = starts_->value();
  v.start_mean = start_mean_->isChecked();
  v.start_spread_m = start_spread_m_->value();
  v.start_spread_deg = start_spread_deg_->value();
  v.nmi_channel = nmi_channel_->currentText();
  v.init_mode = init_->currentIndex();
  v.trans_noise_m = trans_noise_->value();
  v.rot_noise_deg = rot_noise_->value();
  v.seed = seed_->value();
  for (int i = 0; i < 6; ++i) v.manual[i] = manual_[i]->value();
  return v;
}

void LocalizerPanel::SetMethod(const QString& method) {
  const int i = method_->findText(method);
  if (i >= 0) method_->setCurrentIndex(i);
}

void LocalizerPanel::SetCandidates(int k, const QString& fusion) {
  candidates_->setValue(k);
  const int i = fusion_->findText(fusion);
  if (i >= 0) fusion_->setCurrentIndex(i);
}

void LocalizerPanel::SetMaxIterations(int n) { max_iterations_->setValue(n); }

void LocalizerPanel::SetRefineIterations(int n) { refine_iterations_->setValue(n); }

void LocalizerPanel::SetManhattan(bool on) { manhattan_->setChecked(on); }
void LocalizerPanel::SetManhattanWider(bool on) { manhattan_wider_->setChecked(on); }

namespace {

// The first of the names and how many follow (several names would widen the dock; the
// tooltips hold all of them); `none` when there are none.
QString FirstAndCount(const QStringList& names, const QString& none) {
  if (names.empty()) return none;
  if (names.size() == 1) return names.front();
  return LocalizerPanel::tr("%1 + %2 more").arg(names.front()).arg(names.size() - 1);
}

QString Chain(const QStringList& names) { return names.join(QString::fromUtf8(" \u2192 ")); }

}  // namespace

void LocalizerPanel::SetTranslationModel(const QStringList& names) {
  translation_model_->setText(FirstAndCount(names, tr("no translation model")));
  translation_model_->setToolTip(tr("After the Manhattan stage: one iteration of each of these networks in order, "
                                    "their translation alone: %1").arg(names.empty() ? tr("none open") : Chain(names)));
}

void LocalizerPanel::SetTranslationIterations(int n) {
  // More models open than the box holds: it grows, so that none of them is left out.
  if (n > translation_iterations_->maximum()) translation_iterations_->setMaximum(n);
  translation_iterations_->setValue(n);
}

void LocalizerPanel::SetForwardModel(const QStringList& names) {
  forward_model_->setText(FirstAndCount(names, tr("no forward model")));
  forward_model_->setToolTip(tr("After the translation stages: one iteration of each of these networks, of "
                                "its prediction the move along the camera's optical axis alone: %1")
                                 .arg(names.empty() ? tr("none open (File > Open forward model)") : Chain(names)));
  forward_vertical_->setEnabled(!names.empty());
}

void LocalizerPanel::SetForwardVertical(bool on) { forward_vertical_->setChecked(on); }

QString LocalizerPanel::forward_model_text() const { return forward_model_->text(); }

void LocalizerPanel::SetStartMean(bool on) { start_mean_->setChecked(on); }

void LocalizerPanel::SetStarts(int n, double spread_m, double spread_deg) {
  starts_->setValue(n);
  start_spread_m_->setValue(spread_m);
  start_spread_deg_->setValue(spread_deg);
}

void LocalizerPanel::SetRefineModel(const QString& name) {
  has_refine_model_ = !name.isEmpty();
  refine_model_->setText(has_refine_model_ ? name : tr("no refine model"));
  refine_model_->setToolTip(refine_model_->text());
  UpdateEnabled();
}

void LocalizerPanel::SetWideModel(const QString& name) {
  has_wide_model_ = !name.isEmpty();
  wide_model_->setText(has_wide_model_ ? name : tr("no wide model"));
  wide_model_->setToolTip(wide_model_->text());
  UpdateEnabled();
}

void LocalizerPanel::SetWide(bool on) { wide_->setChecked(on); }

void LocalizerPanel::SetWideSettings(int candidates, int refine_iterations) {
  wide_settings_ = {candidates, refine_iterations};
}

void LocalizerPanel::SetNmiChannel(const QString& channel) {
  const int i = nmi_channel_->findText(channel);
  if (i >= 0) nmi_channel_->setCurrentIndex(i);
}

void LocalizerPanel::UpdateEnabled() {
  const bool nmi = method_->currentText() == "nmi";
  for (QWidget* w : std::initializer_list<QWidget*>{candidates_, fusion_, max_iterations_}) w->setEnabled(!nmi);
  refine_iterations_->setEnabled(!nmi && has_refine_model_);
  manhattan_->setEnabled(!nmi);
  manhattan_wider_->setEnabled(!nmi && manhattan_->isChecked());
  wide_->setEnabled(!nmi && has_wide_model_);
  nmi_channel_->setEnabled(nmi);
}

void LocalizerPanel::SetManualPose(const std::array<double, 6>& p) {
  for (int i = 0; i < 6; ++i) {
    QSignalBlocker b(manual_[i]);
    manual_[i]->setValue(p[i]);
  }
}

void LocalizerPanel::SetIterations(const std::vector<IterationRow>& rows) {
  QSignalBlocker b(table_);
  table_->setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const IterationRow& row = rows[r];
    auto set = [&](int c, const QString& t) { table_->setItem(r, c, new QTableWidgetItem(t)); };
    set(0, r == 0 ? tr("init") : QString::number(r));
    set(1, row.pose);
    set(2, row.step);
    set(3, std::isfinite(row.value) ? QString::number(row.value, 'f', 3) : QStringLiteral("–"));
    set(4, row.error_m >= 0 ? QStringLiteral("%1 cm, %2°").arg(row.error_m * 100, 0, 'f', 1).arg(row.error_deg, 0, 'f', 2)
                            : QStringLiteral("–"));
    set(5, QString::number(row.ms, 'f', 1));
  }
}

void LocalizerPanel::SelectIteration(int row) {
  QSignalBlocker b(table_);
  table_->selectRow(row + 1);
  // The selected iteration in sight (after a Run: the last one).
  if (QTableWidgetItem* item = table_->item(row + 1, 0)) table_->scrollToItem(item);
}

int LocalizerPanel::iteration_rows() const { return table_->rowCount(); }

int LocalizerPanel::selected_row() const {
  const QModelIndexList rows = table_->selectionModel()->selectedRows();
  return rows.isEmpty() ? -1 : rows.front().row();
}

QString LocalizerPanel::iteration_step_text(int row) const {
  const QTableWidgetItem* item = table_->item(row, 2);
  return item ? item->text() : QString();
}

void LocalizerPanel::SetBusy(bool busy) {
  for (QPushButton* b : {step_, run_, reset_, run_seq_}) b->setEnabled(!busy);
  cancel_->setEnabled(busy);
}

void LocalizerPanel::SetStatus(const QString& text) { status_->setText(text); }

QString LocalizerPanel::status() const { return status_->text(); }

}  // namespace camloc::widgets
