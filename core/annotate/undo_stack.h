// Undo/redo of annotation edits as a command stack. Each Edit records the state of what it
// changed before and after (frames, vocabulary, dismissals), so undoing and redoing are
// exact and independent of the order other frames were edited in.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/annotate/annotation_set.h"

namespace camloc::annotate {

struct FrameChange {
  int64_t frame = 0;
  FrameAnnotation before;  // IsEmpty(): the frame had no annotation
  FrameAnnotation after;
  bool dismissed_before = false;
  bool dismissed_after = false;
};

struct Edit {
  std::string label;  // for menus: "Undo <label>" ("set severity of frame 12")
  std::vector<FrameChange> frames;
  std::optional<std::vector<std::string>> vocabulary_before, vocabulary_after;

  bool IsNoOp() const;
  void ApplyAfter(AnnotationSet* set) const;   // redo
  void ApplyBefore(AnnotationSet* set) const;  // undo
};

class UndoStack {
 public:
  explicit UndoStack(size_t limit = 1000) : limit_(limit) {}

  // Records an edit already applied; drops the redo branch. No-op edits are ignored.
  void Push(Edit edit);
  bool CanUndo() const { return !undo_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }
  // Label of the edit Undo / Redo would act on ("" when none).
  std::string UndoLabel() const { return undo_.empty() ? "" : undo_.back().label; }
  std::string RedoLabel() const { return redo_.empty() ? "" : redo_.back().label; }
  // Reverts the last edit on `set`; false when there is none.
  bool Undo(AnnotationSet* set);
  bool Redo(AnnotationSet* set);
  void Clear();
  size_t undo_size() const { return undo_.size(); }
  size_t redo_size() const { return redo_.size(); }

 private:
  size_t limit_;
  std::vector<Edit> undo_, redo_;
};

}  // namespace camloc::annotate
