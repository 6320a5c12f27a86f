// Failure-case annotation of the open sequence: the annotations.json sidecar beside it
// (core/annotate's AnnotationStore: autosaved atomically, undo / redo, never overwriting a
// file it could not read without being told), the annotations dock, the timeline's marks
// (filtered by the dock's tag filter) and the review of suggested failure frames.
#pragma once

#include <QObject>
#include <QPointer>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "core/annotate/annotation_store.h"
#include "core/annotate/suggestions.h"

namespace camloc::widgets {
class AnnotationPanel;
class Timeline;
}  // namespace camloc::widgets

namespace camloc::app {

class Session;

class AnnotationController : public QObject {
  Q_OBJECT

 public:
  AnnotationController(Session* session, widgets::AnnotationPanel* panel, widgets::Timeline* timeline,
                       QObject* parent = nullptr);
  ~AnnotationController() override;

  // The store of the open sequence (null when none is open).
  const annotate::AnnotationStore* store() const { return store_.get(); }
  // Frames the timeline marks now (annotated frames passing the filter).
  const std::vector<int>& marks() const { return marks_; }

  void Undo();
  void Redo();
  // Proposes failure frames of the first estimate: by its error against the ground truth
  // when there is one, otherwise by the value head. Returns the number of suggestions.
  int Suggest();
  const annotate::SuggestionReview* review() const { return review_ ? &*review_ : nullptr; }

 private:
  void OpenForSequence();
  void Refresh();           // list, marks, editor, undo state
  void ShowCurrent();
  void ShowSuggestion();
  void Report(const Status& s, const QString& what);
  template <typename F>
  void Edit(F&& f, const QString& what);

  Session* session_;
  QPointer<widgets::AnnotationPanel> panel_;  // may go before this controller does
  widgets::Timeline* timeline_;
  std::unique_ptr<annotate::AnnotationStore> store_;
  std::optional<annotate::SuggestionReview> review_;
  std::vector<int> marks_;
  QString filter_;
};

}  // namespace camloc::app
