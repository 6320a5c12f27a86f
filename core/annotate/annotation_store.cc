#include "core/annotate/annotation_store.h"

#include <algorithm>
#include <filesystem>

#include "core/annotate/atomic_file.h"

namespace camloc::annotate {

namespace fs = std::filesystem;

AnnotationStore::AnnotationStore(std::string path) : path_(std::move(path)) {}

Result<std::unique_ptr<AnnotationStore>> AnnotationStore::Open(const std::string& sequence_dir) {
  std::error_code ec;
  if (!fs::is_directory(sequence_dir, ec))
    return Result<std::unique_ptr<AnnotationStore>>::Error(sequence_dir + ": not a directory (expected a sequence folder)");
  return OpenFile((fs::path(sequence_dir) / kAnnotationsFileName).string());
}

std::unique_ptr<AnnotationStore> AnnotationStore::OpenFile(const std::string& path) {
  std::unique_ptr<AnnotationStore> store(new AnnotationStore(path));
  store->Load();
  return store;
}

void AnnotationStore::Load() {
  RemoveStaleTemporaries(path_);
  LoadErrorKind kind = LoadErrorKind::kNone;
  auto r = ReadAnnotationsFile(path_, &kind);
  if (r.ok()) {
    set_ = std::move(*r);
    load_kind_ = LoadErrorKind::kNone;
    return;
  }
  set_ = AnnotationSet();
  if (kind == LoadErrorKind::kMissing) {
    load_kind_ = LoadErrorKind::kNone;
    return;
  }
  load_kind_ = kind;
  load_error_ = r.status();
  save_blocked_ = true;
}

Status AnnotationStore::AllowOverwrite() {
  if (save_blocked_) {
    std::error_code ec;
    if (fs::exists(path_, ec)) {
      fs::copy_file(path_, path_ + ".rejected", fs::copy_options::overwrite_existing, ec);
      if (ec) return Status::Error(path_ + ": cannot keep a copy as " + path_ + ".rejected: " + ec.message());
    }
    save_blocked_ = false;
  }
  dirty_ = true;
  return Save();
}

Status AnnotationStore::Save() {
  if (save_blocked_) {
    last_save_ = Status::Error("not saved: " + path_ + " could not be loaded (" + load_error_.message() +
                               "); it is kept untouched until you choose to overwrite it");
    return last_save_;
  }
  last_save_ = WriteFileAtomic(path_, AnnotationsToJson(set_));
  if (last_save_.ok()) dirty_ = false;
  return last_save_;
}

Status AnnotationStore::Changed() {
  dirty_ = true;
  if (!autosave_) return Status::Ok();
  return Save();
}

FrameChange AnnotationStore::Change(int64_t frame, const FrameAnnotation& after) const {
  FrameChange c;
  c.frame = frame;
  c.before = set_.Get(frame);
  c.after = after;
  c.after.frame = frame;
  c.dismissed_before = c.dismissed_after = set_.dismissed().count(frame) > 0;
  return c;
}

Status AnnotationStore::Apply(Edit edit) {
  if (edit.IsNoOp()) return Status::Ok();
  edit.ApplyAfter(&set_);
  undo_.Push(std::move(edit));
  return Changed();
}

Status AnnotationStore::SetAnnotation(const FrameAnnotation& a, const std::string& label) {
  CAMLOC_CHECK(a.severity >= kSeverityNone && a.severity <= kSeverityMax, "severity ", a.severity);
  CAMLOC_CHECK(a.frame >= 0, "frame ", a.frame);
  Edit e;
  e.label = label.empty() ? "edit frame " + std::to_string(a.frame) : label;
  e.frames.push_back(Change(a.frame, a));
  return Apply(std::move(e));
}

Status AnnotationStore::SetTags(int64_t frame, const std::set<std::string>& tags) {
  FrameAnnotation a = set_.Get(frame);
  a.tags = tags;
  return SetAnnotation(a, "set tags of frame " + std::to_string(frame));
}

Status AnnotationStore::ToggleTag(int64_t frame, const std::string& tag) {
  CAMLOC_CHECK(!tag.empty(), "empty tag");
  FrameAnnotation a = set_.Get(frame);
  const bool had = a.tags.erase(tag) > 0;
  if (!had) a.tags.insert(tag);
  return SetAnnotation(a, std::string(had ? "remove" : "add") + " tag '" + tag + "' on frame " + std::to_string(frame));
}

Status AnnotationStore::SetSeverity(int64_t frame, int severity) {
  CAMLOC_CHECK(severity >= kSeverityNone && severity <= kSeverityMax, "severity ", severity, " not in 0..3");
  FrameAnnotation a = set_.Get(frame);
  a.severity = severity;
  return SetAnnotation(a, "set severity of frame " + std::to_string(frame));
}

Status AnnotationStore::SetNote(int64_t frame, const std::string& note) {
  FrameAnnotation a = set_.Get(frame);
  a.note = note;
  return SetAnnotation(a, "edit note of frame " + std::to_string(frame));
}

Status AnnotationStore::SetBookmark(int64_t frame, bool bookmark) {
  FrameAnnotation a = set_.Get(frame);
  a.bookmark = bookmark;
  return SetAnnotation(a, std::string(bookmark ? "bookmark" : "remove bookmark of") + " frame " + std::to_string(frame));
}

Status AnnotationStore::ToggleBookmark(int64_t frame) { return SetBookmark(frame, !set_.Get(frame).bookmark); }

Status AnnotationStore::ClearFrame(int64_t frame) {
  FrameAnnotation empty;
  empty.frame = frame;
  return SetAnnotation(empty, "clear frame " + std::to_string(frame));
}

Status AnnotationStore::SetDismissed(int64_t frame, bool dismissed) {
  CAMLOC_CHECK(frame >= 0, "frame ", frame);
  FrameChange c = Change(frame, set_.Get(frame));
  c.dismissed_after = dismissed;
  Edit e;
  e.label = std::string(dismissed ? "dismiss" : "restore") + " suggestion at frame " + std::to_string(frame);
  e.frames.push_back(c);
  return Apply(std::move(e));
}

Status AnnotationStore::AddTag(const std::string& tag) {
  CAMLOC_CHECK(!tag.empty(), "empty tag");
  if (set_.HasTagInVocabulary(tag)) return Status::Ok();
  Edit e;
  e.label = "add tag '" + tag + "'";
  e.vocabulary_before = set_.tags();
  e.vocabulary_after = set_.tags();
  e.vocabulary_after->push_back(tag);
  return Apply(std::move(e));
}

Status AnnotationStore::RemoveTag(const std::string& tag) {
  Edit e;
  e.label = "remove tag '" + tag + "'";
  e.vocabulary_before = set_.tags();
  e.vocabulary_after = set_.tags();
  auto& v = *e.vocabulary_after;
  v.erase(std::remove(v.begin(), v.end(), tag), v.end());
  for (int64_t frame : set_.FramesWithTag(tag)) {
    FrameAnnotation a = set_.Get(frame);
    a.tags.erase(tag);
    e.frames.push_back(Change(frame, a));
  }
  return Apply(std::move(e));
}

Status AnnotationStore::RenameTag(const std::string& from, const std::string& to) {
  CAMLOC_CHECK(!to.empty(), "empty tag");
  if (from == to) return Status::Ok();
  Edit e;
  e.label = "rename tag '" + from + "' to '" + to + "'";
  e.vocabulary_before = set_.tags();
  std::vector<std::string> v;
  const bool merge = set_.HasTagInVocabulary(to);
  for (const auto& t : set_.tags()) {
    if (t == from) {
      if (!merge) v.push_back(to);
    } else {
      v.push_back(t);
    }
  }
  e.vocabulary_after = v;
  for (int64_t frame : set_.FramesWithTag(from)) {
    FrameAnnotation a = set_.Get(frame);
    a.tags.erase(from);
    a.tags.insert(to);
    e.frames.push_back(Change(frame, a));
  }
  return Apply(std::move(e));
}

Status AnnotationStore::Undo() {
  if (!undo_.Undo(&set_)) return Status::Ok();
  return Changed();
}

Status AnnotationStore::Redo() {
  if (!undo_.Redo(&set_)) return Status::Ok();
  return Changed();
}

}  // namespace camloc::annotate
