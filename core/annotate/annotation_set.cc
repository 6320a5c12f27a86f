#include "core/annotate/annotation_set.h"

#include <algorithm>

#include "core/base/status.h"

namespace camloc::annotate {

const char* SeverityName(int severity) {
  switch (severity) {
    case kSeverityNone: return "none";
    case kSeverityLow: return "low";
    case kSeverityMedium: return "medium";
    case kSeverityHigh: return "high";
    default: return "?";
  }
}

std::optional<int> ParseSeverity(const std::string& text) {
  for (int s = kSeverityNone; s <= kSeverityMax; ++s)
    if (text == SeverityName(s) || text == std::to_string(s)) return s;
  return std::nullopt;
}

const std::vector<std::string>& DefaultTags() {
  static const std::vector<std::string> tags = {
      "lighting change", "low texture",    "repetitive structure", "occlusion",
      "map changed",     "dynamic object", "calibration",          "motion blur"};
  return tags;
}

AnnotationSet::AnnotationSet() : tags_(DefaultTags()) {}

bool AnnotationSet::HasTagInVocabulary(const std::string& tag) const {
  return std::find(tags_.begin(), tags_.end(), tag) != tags_.end();
}

void AnnotationSet::SetVocabulary(std::vector<std::string> tags) {
  tags_.clear();
  for (auto& t : tags)
    if (!t.empty() && !HasTagInVocabulary(t)) tags_.push_back(std::move(t));
}

bool AnnotationSet::AddTag(const std::string& tag) {
  if (tag.empty() || HasTagInVocabulary(tag)) return false;
  tags_.push_back(tag);
  return true;
}

FrameAnnotation AnnotationSet::Get(int64_t frame) const {
  const auto it = frames_.find(frame);
  if (it != frames_.end()) return it->second;
  FrameAnnotation a;
  a.frame = frame;
  return a;
}

const FrameAnnotation* AnnotationSet::Find(int64_t frame) const {
  const auto it = frames_.find(frame);
  return it == frames_.end() ? nullptr : &it->second;
}

void AnnotationSet::Put(const FrameAnnotation& a) {
  CAMLOC_CHECK(a.frame >= 0, "frame index ", a.frame);
  CAMLOC_CHECK(a.severity >= kSeverityNone && a.severity <= kSeverityMax, "severity ", a.severity);
  if (a.IsEmpty()) {
    frames_.erase(a.frame);
    return;
  }
  for (const auto& t : a.tags) AddTag(t);
  frames_[a.frame] = a;
}

void AnnotationSet::SetDismissed(int64_t frame, bool dismissed) {
  if (dismissed)
    dismissed_.insert(frame);
  else
    dismissed_.erase(frame);
}

bool Matches(const FrameAnnotation& a, const AnnotationFilter& f) {
  if (a.frame < f.first_frame || a.frame > f.last_frame) return false;
  if (a.severity < f.min_severity) return false;
  if (f.bookmarked_only && !a.bookmark) return false;
  if (!f.any_of_tags.empty() &&
      std::none_of(f.any_of_tags.begin(), f.any_of_tags.end(), [&](const std::string& t) { return a.HasTag(t); }))
    return false;
  for (const auto& t : f.all_of_tags)
    if (!a.HasTag(t)) return false;
  if (!f.note_contains.empty() && a.note.find(f.note_contains) == std::string::npos) return false;
  return true;
}

std::vector<int64_t> AnnotationSet::FramesWithTag(const std::string& tag) const {
  AnnotationFilter f;
  f.any_of_tags = {tag};
  return Query(f);
}

std::vector<int64_t> AnnotationSet::Bookmarks() const {
  AnnotationFilter f;
  f.bookmarked_only = true;
  return Query(f);
}

std::vector<int64_t> AnnotationSet::Query(const AnnotationFilter& filter) const {
  std::vector<int64_t> out;
  for (const auto& [frame, a] : frames_)
    if (Matches(a, filter)) out.push_back(frame);
  return out;
}

std::vector<FrameAnnotation> AnnotationSet::Filtered(const AnnotationFilter& filter) const {
  std::vector<FrameAnnotation> out;
  for (const auto& [frame, a] : frames_)
    if (Matches(a, filter)) out.push_back(a);
  return out;
}

std::map<std::string, int> AnnotationSet::TagCounts() const {
  std::map<std::string, int> counts;
  for (const auto& t : tags_) counts[t] = 0;
  for (const auto& [frame, a] : frames_)
    for (const auto& t : a.tags) ++counts[t];
  return counts;
}

std::optional<int64_t> AnnotationSet::NextAnnotated(int64_t frame, bool bookmarks_only) const {
  for (auto it = frames_.upper_bound(frame); it != frames_.end(); ++it)
    if (!bookmarks_only || it->second.bookmark) return it->first;
  return std::nullopt;
}

std::optional<int64_t> AnnotationSet::PreviousAnnotated(int64_t frame, bool bookmarks_only) const {
  auto it = frames_.lower_bound(frame);
  while (it != frames_.begin()) {
    --it;
    if (!bookmarks_only || it->second.bookmark) return it->first;
  }
  return std::nullopt;
}

}  // namespace camloc::annotate
