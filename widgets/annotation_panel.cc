#include "widgets/annotation_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QShortcut>
#include <QTableWidget>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

namespace camloc::widgets {

AnnotationPanel::AnnotationPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);

  banner_ = new QLabel(this);
  banner_->setWordWrap(true);
  banner_->setStyleSheet("QLabel { background: #fff3cd; color: #664d03; padding: 4px; }");
  banner_->setVisible(false);
  overwrite_ = new QPushButton(tr("Replace the unreadable file"), this);
  overwrite_->setToolTip(tr("Keep a copy as annotations.json.rejected and save these annotations instead"));
  overwrite_->setVisible(false);
  layout->addWidget(banner_);
  layout->addWidget(overwrite_);

  // The current frame.
  auto* current = new QGroupBox(tr("This frame"), this);
  auto* cl = new QVBoxLayout(current);
  auto* head = new QHBoxLayout;
  frame_label_ = new QLabel(tr("no sequence"), current);
  bookmark_ = new QCheckBox(tr("Bookmark (M)"), current);
  undo_ = new QToolButton(current);
  undo_->setText(tr("Undo"));
  redo_ = new QToolButton(current);
  redo_->setText(tr("Redo"));
  head->addWidget(frame_label_, 1);
  head->addWidget(bookmark_);
  head->addWidget(undo_);
  head->addWidget(redo_);
  cl->addLayout(head);
  tags_ = new QListWidget(current);
  tags_->setMaximumHeight(150);
  tags_->setToolTip(tr("Tags of this frame; keys 1-9 toggle the first nine"));
  cl->addWidget(tags_);
  auto* add_row = new QHBoxLayout;
  new_tag_ = new QLineEdit(current);
  new_tag_->setPlaceholderText(tr("new tag, Enter to add"));
  add_row->addWidget(new_tag_, 1);
  cl->addLayout(add_row);
  auto* form = new QFormLayout;
  severity_ = new QComboBox(current);
  severity_->addItems({tr("none"), tr("low"), tr("medium"), tr("high")});
  form->addRow(tr("Severity"), severity_);
  note_ = new QPlainTextEdit(current);
  note_->setPlaceholderText(tr("note (saved as you type)"));
  note_->setMaximumHeight(70);
  form->addRow(tr("Note"), note_);
  cl->addLayout(form);
  clear_ = new QPushButton(tr("Clear this frame"), current);
  cl->addWidget(clear_);
  layout->addWidget(current);

  // All annotated frames.
  auto* list = new QGroupBox(tr("Annotated frames"), this);
  auto* ll = new QVBoxLayout(list);
  auto* frow = new QHBoxLayout;
  frow->addWidget(new QLabel(tr("Show"), list));
  filter_ = new QComboBox(list);
  filter_->addItem(tr("all annotated"), QString());
  frow->addWidget(filter_, 1);
  ll->addLayout(frow);
  table_ = new QTableWidget(0, 4, list);
  table_->setHorizontalHeaderLabels({tr("Frame"), tr("Severity"), tr("Tags"), tr("Note")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setVisible(false);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  ll->addWidget(table_);
  layout->addWidget(list, 1);

  // Suggestions.
  auto* sug = new QGroupBox(tr("Suggested failures"), this);
  auto* sl = new QVBoxLayout(sug);
  auto* thr = new QFormLayout;
  trans_thr_ = new QDoubleSpinBox(sug);
  trans_thr_->setRange(0.01, 100);
  trans_thr_->setDecimals(2);
  trans_thr_->setSingleStep(0.05);
  trans_thr_->setValue(0.2);
  trans_thr_->setSuffix(" m");
  rot_thr_ = new QDoubleSpinBox(sug);
  rot_thr_->setRange(0.1, 180);
  rot_thr_->setDecimals(1);
  rot_thr_->setValue(2.0);
  rot_thr_->setSuffix(" deg");
  conf_thr_ = new QDoubleSpinBox(sug);
  conf_thr_->setRange(-1000, 1000);
  conf_thr_->setDecimals(2);
  conf_thr_->setValue(-1.0);
  conf_thr_->setToolTip(tr("Without ground truth: frames whose value-head output is below this"));
  thr->addRow(tr("Error above"), trans_thr_);
  thr->addRow(tr("or rotation above"), rot_thr_);
  spread_thr_ = new QDoubleSpinBox(sug);
  spread_thr_->setRange(0.01, 100);
  spread_thr_->setDecimals(2);
  spread_thr_->setSingleStep(0.05);
  spread_thr_->setValue(0.1);
  spread_thr_->setSuffix(" m");
  spread_thr_->setToolTip(tr("Without ground truth, for an estimate run from several starts (localizer dock, "
                             "Starts): frames whose starts ended farther apart than this. The value "
                             "head is used only when there are no start spreads"));
  thr->addRow(tr("No ground truth: starts apart by"), spread_thr_);
  thr->addRow(tr("No ground truth: value below"), conf_thr_);
  sl->addLayout(thr);
  suggest_ = new QPushButton(tr("Suggest from the estimate"), sug);
  sl->addWidget(suggest_);
  suggestion_ = new QLabel(tr("no suggestions"), sug);
  suggestion_->setWordWrap(true);
  sl->addWidget(suggestion_);
  auto* brow = new QHBoxLayout;
  accept_ = new QPushButton(tr("Accept (A)"), sug);
  dismiss_ = new QPushButton(tr("Dismiss (D)"), sug);
  skip_ = new QPushButton(tr("Skip (S)"), sug);
  back_ = new QPushButton(tr("Back"), sug);
  for (auto* b : {accept_, dismiss_, skip_, back_}) {
    b->setEnabled(false);
    brow->addWidget(b);
  }
  sl->addLayout(brow);
  layout->addWidget(sug);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);

  note_timer_ = new QTimer(this);
  note_timer_->setSingleShot(true);
  note_timer_->setInterval(800);

  connect(tags_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    if (!updating_) Q_EMIT TagToggled(item->text(), item->checkState() == Qt::Checked);
  });
  connect(severity_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    if (!updating_) Q_EMIT SeverityChanged(i);
  });
  connect(note_, &QPlainTextEdit::textChanged, this, [this] {
    if (!updating_) note_timer_->start();
  });
  connect(note_timer_, &QTimer::timeout, this, &AnnotationPanel::CommitNote);
  connect(bookmark_, &QCheckBox::toggled, this, [this](bool on) {
    if (!updating_) Q_EMIT BookmarkToggled(on);
  });
  connect(clear_, &QPushButton::clicked, this, &AnnotationPanel::ClearRequested);
  connect(new_tag_, &QLineEdit::returnPressed, this, [this] {
    const QString t = new_tag_->text().trimmed();
    if (t.isEmpty()) return;
    new_tag_->clear();
    Q_EMIT AddTagRequested(t);
  });
  connect(filter_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    if (!updating_) Q_EMIT FilterChanged(filter_tag());
  });
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (auto* item = table_->item(row, 0)) Q_EMIT FrameActivated(item->data(Qt::UserRole).toInt());
  });
  connect(undo_, &QToolButton::clicked, this, &AnnotationPanel::UndoRequested);
  connect(redo_, &QToolButton::clicked, this, &AnnotationPanel::RedoRequested);
  connect(overwrite_, &QPushButton::clicked, this, &AnnotationPanel::OverwriteRequested);
  connect(suggest_, &QPushButton::clicked, this, &AnnotationPanel::SuggestRequested);
  connect(accept_, &QPushButton::clicked, this, &AnnotationPanel::AcceptRequested);
  connect(dismiss_, &QPushButton::clicked, this, &AnnotationPanel::DismissRequested);
  connect(skip_, &QPushButton::clicked, this, &AnnotationPanel::SkipRequested);
  connect(back_, &QPushButton::clicked, this, &AnnotationPanel::BackRequested);

  // One key press per decision, anywhere in this panel's window (text fields keep their
  // letters: they take printable keys before shortcuts).
  auto key = [this](const QKeySequence& seq, auto fn) {
    auto* s = new QShortcut(seq, this);
    s->setContext(Qt::WindowShortcut);
    connect(s, &QShortcut::activated, this, fn);
  };
  key(QKeySequence(Qt::Key_A), [this] { if (accept_->isEnabled()) Q_EMIT AcceptRequested(); });
  key(QKeySequence(Qt::Key_D), [this] { if (dismiss_->isEnabled()) Q_EMIT DismissRequested(); });
  key(QKeySequence(Qt::Key_S), [this] { if (skip_->isEnabled()) Q_EMIT SkipRequested(); });
  key(QKeySequence(Qt::Key_M), [this] { if (bookmark_->isEnabled()) bookmark_->toggle(); });
  for (int i = 1; i <= 9; ++i)
    key(QKeySequence(Qt::Key_0 + i), [this, i] {
      if (!tags_->isEnabled() || i > tags_->count()) return;
      QListWidgetItem* item = tags_->item(i - 1);
      item->setCheckState(item->checkState() == Qt::Checked ? Qt::Unchecked : Qt::Checked);
    });
  SetCurrent(0, {}, 0, {}, false, false);
  SetUndoState(false, {}, false, {});
}

AnnotationPanel::~AnnotationPanel() {
  if (note_timer_->isActive()) CommitNote();
}

void AnnotationPanel::SetVocabulary(const QStringList& tags) {
  updating_ = true;
  std::set<QString> checked;
  for (int i = 0; i < tags_->count(); ++i)
    if (tags_->item(i)->checkState() == Qt::Checked) checked.insert(tags_->item(i)->text());
  tags_->clear();
  for (const QString& t : tags) {
    auto* item = new QListWidgetItem(t, tags_);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(checked.count(t) ? Qt::Checked : Qt::Unchecked);
  }
  const QString current = filter_tag();
  filter_->clear();
  filter_->addItem(tr("all annotated"), QString());
  filter_->addItem(tr("bookmarks"), QStringLiteral("\x01bookmarks"));
  for (const QString& t : tags) filter_->addItem(tr("tag: %1").arg(t), t);
  const int at = filter_->findData(current);
  filter_->setCurrentIndex(at < 0 ? 0 : at);
  updating_ = false;
}

void AnnotationPanel::SetCurrent(int frame, const std::set<QString>& tags, int severity, const QString& note,
                                 bool bookmark, bool enabled) {
  if (note_timer_->isActive()) CommitNote();  // never lose typing when the frame changes
  updating_ = true;
  frame_label_->setText(enabled ? tr("Frame %1").arg(frame) : tr("no sequence"));
  for (int i = 0; i < tags_->count(); ++i)
    tags_->item(i)->setCheckState(tags.count(tags_->item(i)->text()) ? Qt::Checked : Qt::Unchecked);
  severity_->setCurrentIndex(std::clamp(severity, 0, 3));
  if (note_->toPlainText() != note) note_->setPlainText(note);
  note_sent_ = note;
  bookmark_->setChecked(bookmark);
  for (QWidget* w : std::initializer_list<QWidget*>{tags_, severity_, note_, bookmark_, clear_, new_tag_, suggest_})
    w->setEnabled(enabled);
  updating_ = false;
}

void AnnotationPanel::CommitNote() {
  note_timer_->stop();
  const QString text = note_->toPlainText();
  if (text == note_sent_) return;
  note_sent_ = text;
  Q_EMIT NoteEdited(text);
}

bool AnnotationPanel::note_editing() const { return note_timer_->isActive(); }

void AnnotationPanel::SetRows(const std::vector<AnnotationRow>& rows) {
  table_->setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const auto& row = rows[r];
    auto* f = new QTableWidgetItem((row.bookmark ? QStringLiteral("\u2605 ") : QString()) + QString::number(row.frame));
    f->setData(Qt::UserRole, row.frame);
    table_->setItem(r, 0, f);
    table_->setItem(r, 1, new QTableWidgetItem(row.severity));
    table_->setItem(r, 2, new QTableWidgetItem(row.tags));
    table_->setItem(r, 3, new QTableWidgetItem(row.note));
  }
  table_->resizeColumnsToContents();
}

void AnnotationPanel::SetBanner(const QString& text, bool can_overwrite) {
  banner_->setText(text);
  banner_->setVisible(!text.isEmpty());
  overwrite_->setVisible(!text.isEmpty() && can_overwrite);
}

void AnnotationPanel::SetUndoState(bool can_undo, const QString& undo_label, bool can_redo, const QString& redo_label) {
  undo_->setEnabled(can_undo);
  undo_->setToolTip(can_undo ? tr("Undo %1 (Ctrl+Z)").arg(undo_label) : tr("Nothing to undo"));
  redo_->setEnabled(can_redo);
  redo_->setToolTip(can_redo ? tr("Redo %1 (Ctrl+Shift+Z)").arg(redo_label) : tr("Nothing to redo"));
}

void AnnotationPanel::SetSuggestion(const QString& text, bool active) {
  suggestion_->setText(text.isEmpty() ? tr("no suggestions") : text);
  for (auto* b : {accept_, dismiss_, skip_}) b->setEnabled(active);
  back_->setEnabled(!text.isEmpty());
}

void AnnotationPanel::SetStatus(const QString& text) { status_->setText(text); }

QString AnnotationPanel::filter_tag() const { return filter_->currentData().toString(); }

SuggestionThresholds AnnotationPanel::thresholds() const {
  return {trans_thr_->value(), rot_thr_->value(), conf_thr_->value(), spread_thr_->value()};
}

int AnnotationPanel::rows() const { return table_->rowCount(); }
QString AnnotationPanel::banner() const { return banner_->isHidden() ? QString() : banner_->text(); }
QString AnnotationPanel::suggestion_text() const { return suggestion_->text(); }

}  // namespace camloc::widgets
