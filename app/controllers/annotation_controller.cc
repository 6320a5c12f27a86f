#include "app/controllers/annotation_controller.h"

#include <QStringList>
#include <cmath>

#include "app/session.h"
#include "widgets/annotation_panel.h"
#include "widgets/timeline.h"

namespace camloc::app {

namespace {
QString Q(const std::string& s) { return QString::fromStdString(s); }
constexpr char kBookmarksFilter[] = "\x01" "bookmarks";
}  // namespace

AnnotationController::AnnotationController(Session* session, widgets::AnnotationPanel* panel,
                                           widgets::Timeline* timeline, QObject* parent)
    : QObject(parent), session_(session), panel_(panel), timeline_(timeline) {
  using P = widgets::AnnotationPanel;
  connect(session_, &Session::SequenceChanged, this, &AnnotationController::OpenForSequence);
  connect(session_, &Session::FrameChanged, this, &AnnotationController::ShowCurrent);
  connect(panel_, &P::TagToggled, this, [this](const QString& tag, bool on) {
    Edit([&](annotate::AnnotationStore& s, int64_t f) {
      std::set<std::string> tags = s.set().Get(f).tags;
      if (on) tags.insert(tag.toStdString());
      else tags.erase(tag.toStdString());
      return s.SetTags(f, tags);
    }, tr("tag"));
  });
  connect(panel_, &P::SeverityChanged, this, [this](int sev) {
    Edit([&](annotate::AnnotationStore& s, int64_t f) { return s.SetSeverity(f, sev); }, tr("severity"));
  });
  connect(panel_, &P::NoteEdited, this, [this](const QString& note) {
    Edit([&](annotate::AnnotationStore& s, int64_t f) { return s.SetNote(f, note.toStdString()); }, tr("note"));
  });
  connect(panel_, &P::BookmarkToggled, this, [this](bool on) {
    Edit([&](annotate::AnnotationStore& s, int64_t f) { return s.SetBookmark(f, on); }, tr("bookmark"));
  });
  connect(panel_, &P::ClearRequested, this, [this] {
    Edit([&](annotate::AnnotationStore& s, int64_t f) { return s.ClearFrame(f); }, tr("clear"));
  });
  connect(panel_, &P::AddTagRequested, this, [this](const QString& tag) {
    Edit([&](annotate::AnnotationStore& s, int64_t) { return s.AddTag(tag.toStdString()); }, tr("new tag"));
  });
  connect(panel_, &P::FrameActivated, session_, &Session::SetFrame);
  connect(panel_, &P::FilterChanged, this, [this](const QString& tag) {
    filter_ = tag;
    Refresh();
  });
  connect(panel_, &P::UndoRequested, this, &AnnotationController::Undo);
  connect(panel_, &P::RedoRequested, this, &AnnotationController::Redo);
  connect(panel_, &P::OverwriteRequested, this, [this] {
    if (!store_) return;
    const Status s = store_->AllowOverwrite();
    Report(s, tr("replacing %1").arg(Q(store_->path())));
    if (s.ok()) session_->Log(0, tr("the unreadable annotations file was kept as %1.rejected").arg(Q(store_->path())));
    Refresh();
  });
  connect(panel_, &P::SuggestRequested, this, [this] { Suggest(); });
  connect(panel_, &P::AcceptRequested, this, [this] {
    if (!store_ || !review_ || review_->done()) return;
    Report(review_->Accept(store_.get()), tr("accepting the suggestion"));
    Refresh();
    ShowSuggestion();
  });
  connect(panel_, &P::DismissRequested, this, [this] {
    if (!store_ || !review_ || review_->done()) return;
    Report(review_->Dismiss(store_.get()), tr("dismissing the suggestion"));
    Refresh();
    ShowSuggestion();
  });
  connect(panel_, &P::SkipRequested, this, [this] {
    if (!review_ || review_->done()) return;
    review_->Skip();
    ShowSuggestion();
  });
  connect(panel_, &P::BackRequested, this, [this] {
    if (review_ && review_->Back()) ShowSuggestion();
  });
  OpenForSequence();
}

AnnotationController::~AnnotationController() {
  if (panel_) panel_->CommitNote();  // typing in progress is saved, not dropped
}

void AnnotationController::OpenForSequence() {
  if (store_) panel_->CommitNote();
  store_.reset();
  review_.reset();
  panel_->SetSuggestion({}, false);
  panel_->SetBanner({}, false);
  auto seq = session_->sequence();
  if (seq && !seq->dir.empty()) {
    auto opened = annotate::AnnotationStore::Open(seq->dir);
    if (!opened.ok()) {
      panel_->SetBanner(tr("Annotations cannot be kept for this sequence: %1").arg(Q(opened.message())), false);
      session_->Log(1, tr("annotations: %1").arg(Q(opened.message())));
    } else {
      store_ = std::move(*opened);
      if (!store_->load_error().ok()) {
        const QString msg = tr("%1 could not be read and is left untouched: %2. Edits stay in memory until you "
                               "replace the file.")
                                .arg(Q(store_->path()), Q(store_->load_error().message()));
        panel_->SetBanner(msg, true);
        session_->Log(2, msg);
      } else if (!store_->set().empty()) {
        session_->Log(0, tr("annotations: %1 frames from %2").arg(store_->set().size()).arg(Q(store_->path())));
      }
    }
  }
  QStringList vocab;
  const annotate::AnnotationSet defaults;
  for (const auto& t : store_ ? store_->set().tags() : defaults.tags()) vocab << Q(t);
  panel_->SetVocabulary(vocab);
  filter_ = panel_->filter_tag();
  Refresh();
}

template <typename F>
void AnnotationController::Edit(F&& f, const QString& what) {
  if (!store_) return;
  const int64_t frame = session_->frame();
  const size_t vocab = store_->set().tags().size();
  Report(f(*store_, frame), what);
  if (store_->set().tags().size() != vocab) {
    QStringList tags;
    for (const auto& t : store_->set().tags()) tags << Q(t);
    panel_->SetVocabulary(tags);
  }
  Refresh();
}

void AnnotationController::Report(const Status& s, const QString& what) {
  if (s.ok()) {
    if (store_) panel_->SetStatus(store_->dirty() ? tr("not saved") : tr("saved to %1").arg(Q(store_->path())));
    return;
  }
  const QString msg = tr("annotations (%1): %2").arg(what, Q(s.message()));
  panel_->SetStatus(msg);
  session_->Log(store_ && store_->save_blocked() ? 1 : 2, msg);
}

void AnnotationController::Undo() {
  if (!store_ || !store_->CanUndo()) return;
  panel_->CommitNote();
  Report(store_->Undo(), tr("undo"));
  Refresh();
}

void AnnotationController::Redo() {
  if (!store_ || !store_->CanRedo()) return;
  Report(store_->Redo(), tr("redo"));
  Refresh();
}

void AnnotationController::Refresh() {
  std::vector<widgets::AnnotationRow> rows;
  marks_.clear();
  if (store_) {
    const std::string f = filter_.toStdString();
    for (const auto& [frame, a] : store_->set().frames()) {
      const bool pass = f.empty() || (f == kBookmarksFilter ? a.bookmark : a.HasTag(f));
      if (!pass) continue;
      QStringList tags;
      for (const auto& t : a.tags) tags << Q(t);
      rows.push_back({static_cast<int>(frame), tags.join(", "), annotate::SeverityName(a.severity), Q(a.note),
                      a.bookmark});
      marks_.push_back(static_cast<int>(frame));
    }
  }
  panel_->SetRows(rows);
  if (timeline_) timeline_->SetMarks(marks_);
  panel_->SetUndoState(store_ && store_->CanUndo(), store_ ? Q(store_->UndoLabel()) : QString(),
                       store_ && store_->CanRedo(), store_ ? Q(store_->RedoLabel()) : QString());
  ShowCurrent();
}

void AnnotationController::ShowCurrent() {
  const int frame = session_->frame();
  if (!store_) {
    panel_->SetCurrent(frame, {}, 0, {}, false, false);
    return;
  }
  const annotate::FrameAnnotation a = store_->set().Get(frame);
  std::set<QString> tags;
  for (const auto& t : a.tags) tags.insert(Q(t));
  panel_->SetCurrent(frame, tags, a.severity, Q(a.note), a.bookmark, true);
}

namespace {
// The frames of a multi-start estimate that have a start spread.
std::vector<annotate::SpreadSample> SpreadSamples(const Estimate& est) {
  std::vector<annotate::SpreadSample> samples;
  for (size_t i = 0; i < est.start_spread_m.size(); ++i)
    if (std::isfinite(est.start_spread_m[i])) samples.push_back({static_cast<int64_t>(i), est.start_spread_m[i]});
  return samples;
}
}  // namespace

int AnnotationController::Suggest() {
  review_.reset();
  auto seq = session_->sequence();
  if (!store_ || !seq) {
    panel_->SetSuggestion(tr("open a sequence first"), false);
    return 0;
  }
  if (session_->estimates().empty()) {
    panel_->SetSuggestion(tr("no estimate yet: run the localizer over the sequence or open a trajectory"), false);
    return 0;
  }
  // The estimate set last (the latest Run sequence's, or a trajectory opened).
  const Estimate* latest = session_->latest_estimate();
  const Estimate& est = latest ? *latest : session_->estimates().begin()->second;
  const std::string& name = est.name;
  const widgets::SuggestionThresholds thr = panel_->thresholds();
  annotate::SuggestOptions opt;
  opt.trans_threshold_m = thr.trans_m;
  opt.rot_threshold_deg = thr.rot_deg;
  opt.confidence_threshold = thr.confidence;
  opt.spread_threshold_m = thr.spread_m;
  std::vector<annotate::Suggestion> found;
  QString source;
  if (!seq->gt.empty()) {
    std::vector<annotate::ErrorSample> samples;
    for (size_t i = 0; i < est.world_from_camera.size() && i < seq->gt.size(); ++i) {
      if (!est.world_from_camera[i]) continue;
      const PoseError e = ComputePoseError(*est.world_from_camera[i], seq->gt.poses[i]);
      samples.push_back({static_cast<int64_t>(i), e.trans_m, e.rot_deg()});
    }
    found = annotate::SuggestFromErrors(samples, opt, &store_->set());
    source = tr("error of %1 against the ground truth").arg(Q(name));
  } else if (std::vector<annotate::SpreadSample> spreads = SpreadSamples(est); !spreads.empty()) {
    found = annotate::SuggestFromSpreads(spreads, opt, &store_->set());
    source = tr("start spread of %1 (no ground truth)").arg(Q(name));
  } else {
    std::vector<annotate::ConfidenceSample> samples;
    for (size_t i = 0; i < est.value.size(); ++i)
      if (std::isfinite(est.value[i])) samples.push_back({static_cast<int64_t>(i), est.value[i]});
    found = annotate::SuggestFromConfidences(samples, opt, &store_->set());
    source = tr("value head of %1 (no ground truth)").arg(Q(name));
  }
  session_->Log(0, tr("%1 suggested failure frames from the %2").arg(found.size()).arg(source));
  if (found.empty()) {
    panel_->SetSuggestion(tr("no frame crosses the thresholds (%1)").arg(source), false);
    return 0;
  }
  const int n = static_cast<int>(found.size());
  review_.emplace(std::move(found));
  ShowSuggestion();
  return n;
}

void AnnotationController::ShowSuggestion() {
  if (!review_) return;
  if (review_->done()) {
    panel_->SetSuggestion(tr("review done: %1 accepted, %2 dismissed, %3 skipped")
                              .arg(review_->count(annotate::SuggestionReview::Decision::kAccepted))
                              .arg(review_->count(annotate::SuggestionReview::Decision::kDismissed))
                              .arg(review_->count(annotate::SuggestionReview::Decision::kSkipped)),
                          false);
    return;
  }
  const annotate::Suggestion& s = *review_->current();
  panel_->SetSuggestion(tr("%1 of %2: frame %3 (frames %4-%5), %6; proposed severity %7")
                            .arg(review_->index() + 1)
                            .arg(review_->size())
                            .arg(s.frame)
                            .arg(s.first_frame)
                            .arg(s.last_frame)
                            .arg(Q(s.reason))
                            .arg(annotate::SeverityName(s.severity)),
                        true);
  session_->SetFrame(static_cast<int>(s.frame));
}

}  // namespace camloc::app
