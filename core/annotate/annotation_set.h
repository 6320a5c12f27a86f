// Failure-case annotations of one sequence: per frame, tags from an editable vocabulary, a
// severity, a free-text note and a bookmark. Plain values: a GUI shows them and sends edits
// through AnnotationStore (annotation_store.h), which records undo steps and autosaves.
//
// Frames are identified by their index in the sequence (0-based, as in the timeline).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace camloc::annotate {

// Severity of a failure: 0 none, 1 low, 2 medium, 3 high.
constexpr int kSeverityNone = 0;
constexpr int kSeverityLow = 1;
constexpr int kSeverityMedium = 2;
constexpr int kSeverityHigh = 3;
constexpr int kSeverityMax = kSeverityHigh;
// "none", "low", "medium", "high"; "?" out of range.
const char* SeverityName(int severity);
// Accepts the names above or a digit 0..3; nullopt otherwise.
std::optional<int> ParseSeverity(const std::string& text);

// The tag vocabulary a new AnnotationSet starts with.
const std::vector<std::string>& DefaultTags();

struct FrameAnnotation {
  int64_t frame = 0;              // index in the sequence, >= 0
  std::set<std::string> tags;     // members of the set's vocabulary
  int severity = kSeverityNone;   // 0..3
  std::string note;               // free text, UTF-8
  bool bookmark = false;

  // Nothing set: such frames are not stored.
  bool IsEmpty() const { return tags.empty() && severity == kSeverityNone && note.empty() && !bookmark; }
  bool HasTag(const std::string& tag) const { return tags.count(tag) > 0; }
  bool operator==(const FrameAnnotation& o) const {
    return frame == o.frame && tags == o.tags && severity == o.severity && note == o.note &&
           bookmark == o.bookmark;
  }
  bool operator!=(const FrameAnnotation& o) const { return !(*this == o); }
};

// Which frames a query returns; every set criterion must hold.
struct AnnotationFilter {
  std::vector<std::string> any_of_tags;  // at least one of these tags (empty: no condition)
  std::vector<std::string> all_of_tags;  // every one of these tags
  int min_severity = kSeverityNone;      // severity >= this
  bool bookmarked_only = false;
  std::string note_contains;             // case-sensitive substring of the note ("" = any)
  int64_t first_frame = 0;               // frame range, inclusive
  int64_t last_frame = INT64_MAX;
};

class AnnotationSet {
 public:
  AnnotationSet();  // default vocabulary, no frames

  // ---- vocabulary (in display order) ----
  const std::vector<std::string>& tags() const { return tags_; }
  bool HasTagInVocabulary(const std::string& tag) const;
  void SetVocabulary(std::vector<std::string> tags);  // duplicates and empty names dropped
  // Adds at the end; false when present or empty.
  bool AddTag(const std::string& tag);

  // ---- frames ----
  // The annotation of `frame`, or an empty one (with .frame set) when there is none.
  FrameAnnotation Get(int64_t frame) const;
  const FrameAnnotation* Find(int64_t frame) const;
  // Stores `a` (erasing the frame when a.IsEmpty()). Unknown tags join the vocabulary.
  // Precondition: a.frame >= 0 and severity in 0..3 (CheckError otherwise).
  void Put(const FrameAnnotation& a);
  void Erase(int64_t frame) { frames_.erase(frame); }
  const std::map<int64_t, FrameAnnotation>& frames() const { return frames_; }
  size_t size() const { return frames_.size(); }
  bool empty() const { return frames_.empty(); }

  // Frames whose suggested failure the user dismissed (so suggestions skip them).
  const std::set<int64_t>& dismissed() const { return dismissed_; }
  void SetDismissed(int64_t frame, bool dismissed);

  // ---- queries (frames in increasing order) ----
  std::vector<int64_t> FramesWithTag(const std::string& tag) const;
  std::vector<int64_t> Bookmarks() const;
  std::vector<int64_t> Query(const AnnotationFilter& filter) const;
  std::vector<FrameAnnotation> Filtered(const AnnotationFilter& filter) const;
  // Number of frames carrying each vocabulary tag (tags without frames count 0).
  std::map<std::string, int> TagCounts() const;
  // Next / previous annotated (or bookmarked) frame after / before `frame`; nullopt if none.
  std::optional<int64_t> NextAnnotated(int64_t frame, bool bookmarks_only = false) const;
  std::optional<int64_t> PreviousAnnotated(int64_t frame, bool bookmarks_only = false) const;

  bool operator==(const AnnotationSet& o) const {
    return tags_ == o.tags_ && frames_ == o.frames_ && dismissed_ == o.dismissed_;
  }
  bool operator!=(const AnnotationSet& o) const { return !(*this == o); }

 private:
  std::vector<std::string> tags_;
  std::map<int64_t, FrameAnnotation> frames_;
  std::set<int64_t> dismissed_;
};

bool Matches(const FrameAnnotation& a, const AnnotationFilter& filter);

}  // namespace camloc::annotate
