// Failure candidates proposed from per-frame signals, and a one-key-per-decision review.
//
// With ground truth, the signal is the localization error of each frame (E_trans in metres,
// E_rotation in degrees, as core/eval reports them); without it, the spread of a
// multi-start run or the value head's confidence. Frames beyond the threshold are
// candidates; a run of consecutive candidate frames (gaps of at most `merge_gap` frames)
// gives one suggestion at its worst frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/annotate/annotation_store.h"
#include "core/base/status.h"

namespace camloc::annotate {

struct ErrorSample {
  int64_t frame = 0;
  double trans_m = 0;   // translation error, metres
  double rot_deg = 0;   // rotation error, degrees
};

struct ConfidenceSample {
  int64_t frame = 0;
  double confidence = 0;  // value-head output; higher = more trustworthy
};

// From a multi-start run (camloc-cli localize --starts, the GUI's Starts): how far the other
// starts' ends lie from the estimate. Larger = the starts agree less: a sign of failure
// that, unlike the value head's, holds on the paper garages (README).
struct SpreadSample {
  int64_t frame = 0;
  double spread_m = 0;
};

struct SuggestOptions {
  double trans_threshold_m = 0.5;   // errors: a frame fails when trans_m > this ...
  double rot_threshold_deg = 5.0;   // ... or rot_deg > this
  double confidence_threshold = 0.5;  // confidences: a frame fails when confidence < this
                                      // (any finite value; EnforceNet's value is <= 0)
  double spread_threshold_m = 0.1;  // spreads: a frame fails when spread_m > this
  int merge_gap = 1;                // frames between candidates still joined into one run (>= 0)
  bool skip_annotated = true;       // no suggestion for runs already holding an annotation
  bool skip_dismissed = true;       // ... or whose worst frame was dismissed before
  Status Check() const;
};

struct Suggestion {
  int64_t frame = 0;                    // the worst frame of the run
  int64_t first_frame = 0, last_frame = 0;  // the run, inclusive
  double value = 0;                     // the worst frame's signal (m, or confidence)
  double badness = 0;                   // how far past the threshold: value/threshold (>1)
  int severity = kSeverityLow;          // proposed: low (<2x), medium (<4x), high
  std::string reason;                   // "trans error 1.23 m > 0.50 m" (for the note)
};

// Samples need not be sorted; frames must be >= 0 (CheckError otherwise). `set` (optional)
// provides the annotations and dismissals to skip.
std::vector<Suggestion> SuggestFromErrors(const std::vector<ErrorSample>& samples,
                                          const SuggestOptions& options,
                                          const AnnotationSet* set = nullptr);
std::vector<Suggestion> SuggestFromConfidences(const std::vector<ConfidenceSample>& samples,
                                               const SuggestOptions& options,
                                               const AnnotationSet* set = nullptr);
std::vector<Suggestion> SuggestFromSpreads(const std::vector<SpreadSample>& samples,
                                           const SuggestOptions& options,
                                           const AnnotationSet* set = nullptr);

// Walks the suggestions one at a time. Accept annotates the frame through the store (one
// undoable edit: bookmark, the proposed severity unless the frame has a higher one, the
// reason appended to the note, the dismissal cleared); Dismiss records the dismissal in
// the store (so later suggestion runs skip it); Skip leaves it pending. Each moves on to the
// next suggestion. Back returns to the previous one (its decision can be changed; an
// earlier Accept is not reverted, use the store's Undo for that).
class SuggestionReview {
 public:
  enum class Decision { kPending, kAccepted, kDismissed, kSkipped };

  explicit SuggestionReview(std::vector<Suggestion> suggestions);

  size_t size() const { return suggestions_.size(); }
  size_t index() const { return index_; }          // == size() when done
  bool done() const { return index_ >= suggestions_.size(); }
  const Suggestion* current() const { return done() ? nullptr : &suggestions_[index_]; }
  const std::vector<Suggestion>& suggestions() const { return suggestions_; }
  Decision decision(size_t i) const { return decisions_.at(i); }
  size_t count(Decision d) const;

  // Preconditions: !done() (CheckError otherwise); store not null. Return the store's save status.
  Status Accept(AnnotationStore* store, const std::set<std::string>& tags = {});
  Status Dismiss(AnnotationStore* store);
  void Skip();
  bool Back();  // false at the first suggestion
  // Moves to the next pending (or skipped) suggestion after the current one, wrapping;
  // false when every suggestion is decided.
  bool NextUndecided();

 private:
  std::vector<Suggestion> suggestions_;
  std::vector<Decision> decisions_;
  size_t index_ = 0;
};

}  // namespace camloc::annotate
