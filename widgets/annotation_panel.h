// The annotations dock: the current frame's tags, severity, note and bookmark; the list of
// annotated frames with a tag filter (which also filters the timeline's marks); the review
// of suggested failure frames (accept / dismiss / skip, one key press each); undo / redo.
// A view: values in through setters, intents out as signals. Setters never emit.
#pragma once

#include <QString>
#include <QStringList>
#include <QWidget>
#include <set>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QPlainTextEdit;
class QPushButton;
class QTableWidget;
class QTimer;
class QToolButton;

namespace camloc::widgets {

struct AnnotationRow {
  int frame = 0;
  QString tags;      // "low texture, occlusion"
  QString severity;  // "high"
  QString note;
  bool bookmark = false;
};

struct SuggestionThresholds {
  double trans_m = 0.2;      // frames with a larger translation error are candidates
  double rot_deg = 2.0;      // ... or a larger rotation error
  double confidence = -1.0;  // without ground truth: value head below this
  double spread_m = 0.1;     // without ground truth, a multi-start estimate: starts apart by more
};

class AnnotationPanel : public QWidget {
  Q_OBJECT

 public:
  explicit AnnotationPanel(QWidget* parent = nullptr);
  ~AnnotationPanel() override;  // sends a note still being typed

  void SetVocabulary(const QStringList& tags);
  // The editor shows `frame`'s annotation; enabled = a sequence is open.
  void SetCurrent(int frame, const std::set<QString>& tags, int severity, const QString& note, bool bookmark,
                  bool enabled);
  void SetRows(const std::vector<AnnotationRow>& rows);
  // A problem with the sidecar (empty: none); `can_overwrite` shows the "Replace file" button.
  void SetBanner(const QString& text, bool can_overwrite);
  void SetUndoState(bool can_undo, const QString& undo_label, bool can_redo, const QString& redo_label);
  // The suggestion under review ("" and active = false when none).
  void SetSuggestion(const QString& text, bool active);
  void SetStatus(const QString& text);

  QString filter_tag() const;  // "" = every annotated frame
  SuggestionThresholds thresholds() const;
  int rows() const;
  QString banner() const;
  QString suggestion_text() const;
  bool note_editing() const;  // the note has edits not yet sent

 Q_SIGNALS:
  void TagToggled(const QString& tag, bool on);
  void SeverityChanged(int severity);
  void NoteEdited(const QString& note);
  void BookmarkToggled(bool on);
  void ClearRequested();
  void AddTagRequested(const QString& tag);
  void FrameActivated(int frame);
  void FilterChanged(const QString& tag);
  void UndoRequested();
  void RedoRequested();
  void OverwriteRequested();
  void SuggestRequested();
  void AcceptRequested();
  void DismissRequested();
  void SkipRequested();
  void BackRequested();

 public Q_SLOTS:
  void CommitNote();  // sends the note being edited now (also 800 ms after the last keystroke)

 private:
  QLabel* frame_label_;
  QListWidget* tags_;
  QComboBox* severity_;
  QPlainTextEdit* note_;
  QCheckBox* bookmark_;
  QPushButton* clear_;
  QLineEdit* new_tag_;
  QComboBox* filter_;
  QTableWidget* table_;
  QLabel* banner_;
  QPushButton* overwrite_;
  QToolButton *undo_, *redo_;
  QDoubleSpinBox *trans_thr_, *rot_thr_, *conf_thr_, *spread_thr_;
  QPushButton *suggest_, *accept_, *dismiss_, *skip_, *back_;
  QLabel* suggestion_;
  QLabel* status_;
  QTimer* note_timer_;
  QString note_sent_;
  bool updating_ = false;
};

}  // namespace camloc::widgets
