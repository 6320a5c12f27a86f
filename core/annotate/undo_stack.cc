#include "core/annotate/undo_stack.h"

namespace camloc::annotate {
namespace {

void PutFrame(AnnotationSet* set, int64_t frame, const FrameAnnotation& a, bool dismissed) {
  FrameAnnotation copy = a;
  copy.frame = frame;
  set->Put(copy);
  set->SetDismissed(frame, dismissed);
}

}  // namespace

bool Edit::IsNoOp() const {
  if (vocabulary_before != vocabulary_after) return false;
  for (const auto& c : frames)
    if (c.before != c.after || c.dismissed_before != c.dismissed_after) return false;
  return true;
}

void Edit::ApplyAfter(AnnotationSet* set) const {
  if (vocabulary_after) set->SetVocabulary(*vocabulary_after);
  for (const auto& c : frames) PutFrame(set, c.frame, c.after, c.dismissed_after);
}

void Edit::ApplyBefore(AnnotationSet* set) const {
  // Frames first, then the vocabulary, so that Put's "unknown tags join the vocabulary"
  // cannot leave a tag the edit had removed.
  for (auto it = frames.rbegin(); it != frames.rend(); ++it)
    PutFrame(set, it->frame, it->before, it->dismissed_before);
  if (vocabulary_before) set->SetVocabulary(*vocabulary_before);
}

void UndoStack::Push(Edit edit) {
  if (edit.IsNoOp()) return;
  undo_.push_back(std::move(edit));
  redo_.clear();
  if (limit_ > 0 && undo_.size() > limit_) undo_.erase(undo_.begin());
}

bool UndoStack::Undo(AnnotationSet* set) {
  if (undo_.empty()) return false;
  undo_.back().ApplyBefore(set);
  redo_.push_back(std::move(undo_.back()));
  undo_.pop_back();
  return true;
}

bool UndoStack::Redo(AnnotationSet* set) {
  if (redo_.empty()) return false;
  redo_.back().ApplyAfter(set);
  undo_.push_back(std::move(redo_.back()));
  redo_.pop_back();
  return true;
}

void UndoStack::Clear() {
  undo_.clear();
  redo_.clear();
}

}  // namespace camloc::annotate
