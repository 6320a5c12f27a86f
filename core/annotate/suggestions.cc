#include "core/annotate/suggestions.h"

#include <algorithm>
#include <optional>
#include <cmath>
#include <cstdio>
#include <map>

namespace camloc::annotate {
namespace {

struct Candidate {
  int64_t frame;
  double value;
  double badness;  // > 1 beyond the threshold
  std::string reason;
};

std::string Format(const char* fmt, double a, double b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

int SeverityFor(double badness) {
  if (badness >= 4) return kSeverityHigh;
  if (badness >= 2) return kSeverityMedium;
  return kSeverityLow;
}

std::vector<Suggestion> Group(std::vector<Candidate> c, const SuggestOptions& o, const AnnotationSet* set) {
  std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.frame < b.frame; });
  std::vector<Suggestion> out;
  size_t i = 0;
  while (i < c.size()) {
    size_t j = i, worst = i;
    while (j + 1 < c.size() && c[j + 1].frame - c[j].frame <= o.merge_gap + 1) {
      ++j;
      if (c[j].badness > c[worst].badness) worst = j;
    }
    Suggestion s;
    s.frame = c[worst].frame;
    s.first_frame = c[i].frame;
    s.last_frame = c[j].frame;
    s.value = c[worst].value;
    s.badness = c[worst].badness;
    s.severity = SeverityFor(s.badness);
    s.reason = c[worst].reason;
    if (s.first_frame != s.last_frame)
      s.reason += " (frames " + std::to_string(s.first_frame) + "-" + std::to_string(s.last_frame) + ")";
    bool skip = false;
    if (set) {
      if (o.skip_dismissed && set->dismissed().count(s.frame)) skip = true;
      if (o.skip_annotated) {
        AnnotationFilter f;
        f.first_frame = s.first_frame;
        f.last_frame = s.last_frame;
        if (!set->Query(f).empty()) skip = true;
      }
    }
    if (!skip) out.push_back(std::move(s));
    i = j + 1;
  }
  return out;
}

}  // namespace

Status SuggestOptions::Check() const {
  if (!(trans_threshold_m > 0) || !(rot_threshold_deg > 0))
    return Status::Error("suggestions: thresholds must be positive (trans " + std::to_string(trans_threshold_m) +
                         " m, rot " + std::to_string(rot_threshold_deg) + " deg)");
  if (!std::isfinite(confidence_threshold))
    return Status::Error("suggestions: confidence threshold must be finite");
  if (!(spread_threshold_m > 0) || !std::isfinite(spread_threshold_m))
    return Status::Error("suggestions: the spread threshold must be finite and positive");
  if (merge_gap < 0) return Status::Error("suggestions: merge_gap must be >= 0");
  return Status::Ok();
}

namespace {
// Checks the options and every sample's frame, keeps what `candidate` makes of each sample
// (nullopt: not a candidate) and groups them into suggestions.
template <typename Sample, typename MakeCandidate>
std::vector<Suggestion> SuggestFrom(const std::vector<Sample>& samples, const SuggestOptions& o,
                                    const AnnotationSet* set, MakeCandidate candidate) {
  const Status st = o.Check();
  CAMLOC_CHECK(st.ok(), st.message());
  std::vector<Candidate> c;
  for (const Sample& s : samples) {
    CAMLOC_CHECK(s.frame >= 0, "frame ", s.frame);
    if (std::optional<Candidate> k = candidate(s)) c.push_back(std::move(*k));
  }
  return Group(std::move(c), o, set);
}
}  // namespace

std::vector<Suggestion> SuggestFromErrors(const std::vector<ErrorSample>& samples, const SuggestOptions& o,
                                          const AnnotationSet* set) {
  return SuggestFrom(samples, o, set, [&o](const ErrorSample& s) -> std::optional<Candidate> {
    if (!std::isfinite(s.trans_m) || !std::isfinite(s.rot_deg)) return std::nullopt;  // no estimate
    const double bt = s.trans_m / o.trans_threshold_m, br = s.rot_deg / o.rot_threshold_deg;
    if (bt <= 1 && br <= 1) return std::nullopt;
    if (bt >= br)
      return Candidate{s.frame, s.trans_m, bt, Format("trans error %.3f m > %.3f m", s.trans_m, o.trans_threshold_m)};
    return Candidate{s.frame, s.rot_deg, br, Format("rot error %.2f deg > %.2f deg", s.rot_deg, o.rot_threshold_deg)};
  });
}

std::vector<Suggestion> SuggestFromConfidences(const std::vector<ConfidenceSample>& samples,
                                               const SuggestOptions& o, const AnnotationSet* set) {
  return SuggestFrom(samples, o, set, [&o](const ConfidenceSample& s) -> std::optional<Candidate> {
    if (!std::isfinite(s.confidence) || s.confidence >= o.confidence_threshold) return std::nullopt;
    // Badness grows as confidence falls. A positive threshold: threshold / confidence
    // (infinite at 0, capped). A negative one (EnforceNet's value head estimates minus the
    // pose loss, so its outputs are negative): confidence / threshold. Zero: 1 - confidence.
    const double t = o.confidence_threshold;
    double b;
    if (t > 0) b = s.confidence > 0 ? std::min(t / s.confidence, 1e6) : 1e6;
    else if (t < 0) b = std::min(s.confidence / t, 1e6);
    else b = std::min(1.0 - s.confidence, 1e6);
    return Candidate{s.frame, s.confidence, b, Format("confidence %.3f < %.3f", s.confidence, o.confidence_threshold)};
  });
}

std::vector<Suggestion> SuggestFromSpreads(const std::vector<SpreadSample>& samples, const SuggestOptions& o,
                                           const AnnotationSet* set) {
  return SuggestFrom(samples, o, set, [&o](const SpreadSample& s) -> std::optional<Candidate> {
    if (!std::isfinite(s.spread_m) || s.spread_m <= o.spread_threshold_m) return std::nullopt;
    return Candidate{s.frame, s.spread_m, s.spread_m / o.spread_threshold_m,
                     Format("starts disagree by %.3f m > %.3f m", s.spread_m, o.spread_threshold_m)};
  });
}

SuggestionReview::SuggestionReview(std::vector<Suggestion> suggestions)
    : suggestions_(std::move(suggestions)), decisions_(suggestions_.size(), Decision::kPending) {}

size_t SuggestionReview::count(Decision d) const {
  return static_cast<size_t>(std::count(decisions_.begin(), decisions_.end(), d));
}

Status SuggestionReview::Accept(AnnotationStore* store, const std::set<std::string>& tags) {
  CAMLOC_CHECK(!done(), "no current suggestion");
  CAMLOC_CHECK(store != nullptr, "null store");
  const Suggestion& s = suggestions_[index_];
  FrameAnnotation a = store->set().Get(s.frame);
  a.bookmark = true;
  a.severity = std::max(a.severity, s.severity);
  a.tags.insert(tags.begin(), tags.end());
  if (a.note.find(s.reason) == std::string::npos) a.note += (a.note.empty() ? "" : "\n") + s.reason;
  Edit e;
  e.label = "accept suggestion at frame " + std::to_string(s.frame);
  FrameChange c;
  c.frame = s.frame;
  c.before = store->set().Get(s.frame);
  c.after = a;
  c.dismissed_before = store->set().dismissed().count(s.frame) > 0;
  c.dismissed_after = false;
  e.frames.push_back(c);
  const Status st = store->Apply(std::move(e));
  decisions_[index_] = Decision::kAccepted;
  ++index_;
  return st;
}

Status SuggestionReview::Dismiss(AnnotationStore* store) {
  CAMLOC_CHECK(!done(), "no current suggestion");
  CAMLOC_CHECK(store != nullptr, "null store");
  const Status st = store->SetDismissed(suggestions_[index_].frame, true);
  decisions_[index_] = Decision::kDismissed;
  ++index_;
  return st;
}

void SuggestionReview::Skip() {
  CAMLOC_CHECK(!done(), "no current suggestion");
  decisions_[index_] = Decision::kSkipped;
  ++index_;
}

bool SuggestionReview::Back() {
  if (index_ == 0) return false;
  --index_;
  return true;
}

bool SuggestionReview::NextUndecided() {
  const size_t n = suggestions_.size();
  for (size_t k = 1; k <= n; ++k) {
    const size_t i = (std::min(index_, n) + k) % n;
    if (n && (decisions_[i] == Decision::kPending || decisions_[i] == Decision::kSkipped)) {
      index_ = i;
      return true;
    }
  }
  index_ = n;
  return false;
}

}  // namespace camloc::annotate
