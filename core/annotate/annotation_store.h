// The annotations of one sequence as the GUI and the CLI edit them: the AnnotationSet, its
// undo/redo stack and its annotations.json sidecar, saved atomically after every change.
//
// A sidecar that cannot be loaded (malformed JSON, wrong types, a newer version) is never
// overwritten silently: the store opens empty with load_error() set and save_blocked() true,
// edits stay in memory and every save returns an error saying why, until the user chooses
// AllowOverwrite() (the old file is then first copied to "annotations.json.rejected").
//
// Not thread-safe: use one store from one thread (the GUI thread).
#pragma once

#include <memory>
#include <set>
#include <string>

#include "core/annotate/annotation_json.h"
#include "core/annotate/annotation_set.h"
#include "core/annotate/undo_stack.h"
#include "core/base/status.h"

namespace camloc::annotate {

class AnnotationStore {
 public:
  // Opens <sequence_dir>/annotations.json (missing: starts empty, the file is written on the
  // first change). Fails only when the directory does not exist; a bad sidecar gives a store
  // with load_error() set (see above).
  static Result<std::unique_ptr<AnnotationStore>> Open(const std::string& sequence_dir);
  // A store on an explicit file path (tests, exports).
  static std::unique_ptr<AnnotationStore> OpenFile(const std::string& path);

  const AnnotationSet& set() const { return set_; }
  const std::string& path() const { return path_; }

  // ---- load and save state ----
  const Status& load_error() const { return load_error_; }  // ok when loaded or missing
  LoadErrorKind load_error_kind() const { return load_kind_; }
  bool save_blocked() const { return save_blocked_; }
  // The user chose to replace the unreadable file: copies it to <path>.rejected, unblocks
  // and saves the current annotations.
  Status AllowOverwrite();
  // Autosave after each change (default true). When false, call Save() yourself.
  void set_autosave(bool on) { autosave_ = on; }
  Status Save();
  bool dirty() const { return dirty_; }            // changes not yet on disk
  const Status& last_save() const { return last_save_; }

  // ---- edits: each is one undo step, then autosaved; the returned Status is the save's ----
  Status SetAnnotation(const FrameAnnotation& a, const std::string& label = "");
  Status SetTags(int64_t frame, const std::set<std::string>& tags);
  Status ToggleTag(int64_t frame, const std::string& tag);
  Status SetSeverity(int64_t frame, int severity);  // CheckError outside 0..3
  Status SetNote(int64_t frame, const std::string& note);
  Status SetBookmark(int64_t frame, bool bookmark);
  Status ToggleBookmark(int64_t frame);
  Status ClearFrame(int64_t frame);
  Status SetDismissed(int64_t frame, bool dismissed);
  // Vocabulary. RemoveTag and RenameTag also change every frame carrying the tag (one step).
  Status AddTag(const std::string& tag);
  Status RemoveTag(const std::string& tag);
  Status RenameTag(const std::string& from, const std::string& to);  // merges if `to` exists
  // Applies an arbitrary prepared edit (already computed before/after), as one step.
  Status Apply(Edit edit);

  // ---- undo / redo ----
  bool CanUndo() const { return undo_.CanUndo(); }
  bool CanRedo() const { return undo_.CanRedo(); }
  std::string UndoLabel() const { return undo_.UndoLabel(); }
  std::string RedoLabel() const { return undo_.RedoLabel(); }
  Status Undo();  // ok and nothing done when there is nothing to undo
  Status Redo();

 private:
  explicit AnnotationStore(std::string path);
  void Load();
  Status Changed();
  FrameChange Change(int64_t frame, const FrameAnnotation& after) const;

  std::string path_;
  AnnotationSet set_;
  UndoStack undo_;
  Status load_error_;
  LoadErrorKind load_kind_ = LoadErrorKind::kNone;
  bool save_blocked_ = false;
  bool autosave_ = true;
  bool dirty_ = false;
  Status last_save_;
};

}  // namespace camloc::annotate
