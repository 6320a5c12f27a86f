// The localizer dock: method, initial guess, Step / Run / Reset, the table of iterations,
// and the whole-sequence run. A view: values in through setters, intents out as signals.
#pragma once

#include <QWidget>
#include <array>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QSpinBox;
class QPushButton;
class QTableWidget;
class QLabel;

namespace camloc::widgets {

struct LocalizerPanelValues {
  QString method;           // "enforcenet", "poseregression", "nmi"
  int candidates = 4;       // learned: poses scored per iteration
  QString fusion = "best";  // learned: "best" (by value), "mean" or "weighted"
  int max_iterations = 3;   // learned: Run stops after this many iterations
  int refine_iterations = 1;  // learned, with a refine model open: its iterations after those (0: off)
  bool manhattan = true;    // learned: the Manhattan rotation stage last (core/localize/manhattan.h)
  // The Manhattan stage turns up to 6 deg (coarse level sigma 4 deg, the 1.5 deg search beside
  // it, turns beyond 1.5 deg penalised) instead of 1.5 deg: camloc-cli localize
  // --manhattan-max-correction 6 --manhattan-sigma 4 2 0.5, the default (docs/accuracy.md "A wider
  // Manhattan search", "The wider search again"); false: 1.5 deg, levels 2 and 0.5 deg.
  bool manhattan_wider = true;
  // Learned, with a wide model open: it takes the model's place as the first stage (far
  // guesses). Checking it sets 1 candidate and 3 refine iterations (the far-guess chain; its
  // translation stages are the default chain's); unchecking it puts back what was set before.
  bool wide = false;
  int translation_iterations = 1;  // learned, with translation models open: the translation stages
  // The forward stages apply the vertical part (camera y) of their prediction too, only the
  // sideways part dropped (camloc-cli localize --forward-vertical; not the default).
  bool forward_vertical = false;
  // Run and Run sequence: starts per frame (1: the guess alone; more: MultiStartLocalizer,
  // the others drawn within +-start_spread_m per axis, +-start_spread_deg per angle).
  int starts = 1;
  double start_spread_m = 0.25, start_spread_deg = 2.5;
  bool start_mean = false;  // the mean of the ends that agree, not the chosen end (--start-fusion mean)
  QString nmi_channel = "auto";  // nmi: "auto", "intensity", "depth-edges" or "both"
  int init_mode = 0;        // 0 ground truth + noise, 1 previous estimate, 2 by hand
  double trans_noise_m = 0.5;
  double rot_noise_deg = 5.0;
  int seed = 1;
  std::array<double, 6> manual{};  // x y z (m), roll pitch yaw (deg), world_from_camera
};

struct IterationRow {
  QString pose;      // "x y z | r p y"
  QString step;      // "12.3 cm, 0.84 deg"
  double value = 0;  // NaN when none
  double error_m = -1, error_deg = -1;  // < 0 when there is no ground truth
  double ms = 0;
};

class LocalizerPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LocalizerPanel(QWidget* parent = nullptr);
  LocalizerPanelValues values() const;
  void SetMethod(const QString& method);
  void SetCandidates(int k, const QString& fusion);
  void SetMaxIterations(int n);
  void SetRefineIterations(int n);
  void SetManhattan(bool on);
  void SetManhattanWider(bool on);
  // The translation stages' file names (run after the Manhattan stage), empty when none.
  void SetTranslationModel(const QStringList& names);
  // How many translation stages run (the models open in order, the last repeated).
  void SetTranslationIterations(int n);
  // The forward stages' file names (run after the translation stages, their move along the
  // optical axis alone), empty when none.
  void SetForwardModel(const QStringList& names);
  QString forward_model_text() const;  // what the dock shows of them
  void SetForwardVertical(bool on);
  void SetStarts(int n, double spread_m, double spread_deg);
  void SetStartMean(bool on);
  // The refine model's file name, or empty when none is open (its options are disabled then).
  void SetRefineModel(const QString& name);
  // The wide model's file name (the first stage for far guesses), empty when none is open
  // (its box is disabled then).
  void SetWideModel(const QString& name);
  void SetWide(bool on);
  // What checking "wide stage first" sets: the first stage's candidates and the refine
  // stages' iterations (the app gives the bundled far chain's); until set, it sets neither.
  void SetWideSettings(int candidates, int refine_iterations);
  void SetNmiChannel(const QString& channel);
  void SetManualPose(const std::array<double, 6>& xyz_rpy_deg);
  void SetIterations(const std::vector<IterationRow>& rows);
  void SelectIteration(int row);
  void SetBusy(bool busy);
  void SetStatus(const QString& text);
  QString status() const;  // the line under the iteration table
  int iteration_rows() const;
  int selected_row() const;  // the table's selected row (0 = the guess), -1 when none
  QString iteration_step_text(int row) const;  // the "step" column of a row (0 = the guess)

 Q_SIGNALS:
  void StepRequested();
  void RunRequested();
  void ResetRequested();
  void RunSequenceRequested();
  void CancelRequested();
  void SaveRequested();
  void IterationSelected(int row);  // -1: the initial guess row

 private:
  void UpdateEnabled();  // the learned methods' options or NMI's, by method

  QComboBox* method_;
  QComboBox* init_;
  QSpinBox* candidates_;
  QComboBox* fusion_;
  QSpinBox* max_iterations_;
  QSpinBox* refine_iterations_;
  QLabel* refine_model_;
  QCheckBox* manhattan_;
  QCheckBox* manhattan_wider_;
  QLabel* translation_model_;
  QCheckBox* wide_;
  QSpinBox* translation_iterations_;
  QLabel* forward_model_;
  QCheckBox* forward_vertical_;
  QSpinBox* starts_;
  QDoubleSpinBox *start_spread_m_, *start_spread_deg_;
  QCheckBox* start_mean_;
  // What "wide stage first" replaced: candidates and refine iterations.
  std::array<int, 2> before_wide_{4, 1};
  std::array<int, 2> wide_settings_{-1, -1};  // what it sets (SetWideSettings); -1: leave it
  QLabel* wide_model_;
  bool has_wide_model_ = false;
  bool has_refine_model_ = false;
  QComboBox* nmi_channel_;
  QDoubleSpinBox* trans_noise_;
  QDoubleSpinBox* rot_noise_;
  QSpinBox* seed_;
  std::array<QDoubleSpinBox*, 6> manual_{};
  QPushButton *step_, *run_, *reset_, *run_seq_, *cancel_, *save_;
  QTableWidget* table_;
  QLabel* status_;
};

}  // namespace camloc::widgets
