// Progress and cancel without Qt, so the CLI and the GUI run the same long jobs.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>

namespace camloc {

// Receives progress reports from a long job and tells it whether to stop.
// Implementations must be thread-safe: jobs may report from worker threads.
class Progress {
 public:
  virtual ~Progress() = default;
  // `done` of `total` units finished; `what` names the stage ("rendering", "epoch 2").
  virtual void Report(int64_t done, int64_t total, const std::string& what) = 0;
  // True once the user asked to stop; jobs check it between units of work.
  virtual bool Cancelled() const { return false; }
};

// A Progress that ignores reports and is never cancelled.
class NullProgress : public Progress {
 public:
  void Report(int64_t, int64_t, const std::string&) override {}
};

// Holds a cancel flag that another thread (signal handler, GUI button) can set.
class CancelFlag {
 public:
  void Cancel() { flag_.store(true); }
  bool IsCancelled() const { return flag_.load(); }
  void Reset() { flag_.store(false); }

 private:
  std::atomic<bool> flag_{false};
};

// Seconds left of a job that went from `first_done` to `done` of `total` units in
// `elapsed_s`; negative when that cannot be told yet (no progress since first_done). A job
// resumed at unit first_done (a training from its checkpoint) is timed by what this run did.
double EstimateRemainingSeconds(double elapsed_s, int64_t first_done, int64_t done, int64_t total);

// Time left from the recent rate: of the samples (seconds, done) added, those of the last
// `window_s` seconds plus one older anchor. A job that speeds up (a first epoch reading
// every image from disk, caches warming) or slows down gets an ETA from how it goes now,
// not from its average since the start; a job resumed part-way is timed by this run only.
// A sample with fewer units done than the one before starts afresh (a new phase).
class RecentRate {
 public:
  explicit RecentRate(double window_s = 60.0) : window_s_(window_s) {}
  void Add(double t_s, int64_t done);
  // Seconds left to `total`; negative when that cannot be told yet.
  double Remaining(int64_t total) const;
  double last_time() const { return samples_.empty() ? -1.0 : samples_.back().first; }

 private:
  double window_s_;
  std::deque<std::pair<double, int64_t>> samples_;
};

// Prints "what  done/total  pct%  elapsed  ETA" on one terminal line (stderr), at most
// every `min_interval_s` seconds, and a final line at the end. The ETA comes from the rate
// over the last minute (RecentRate), so a job that resumes part-way or speeds up after a
// slow start gets an honest one.
class ConsoleProgress : public Progress {
 public:
  explicit ConsoleProgress(const CancelFlag* cancel = nullptr, double min_interval_s = 0.5,
                           bool enabled = true);
  ~ConsoleProgress() override;
  void Report(int64_t done, int64_t total, const std::string& what) override;
  bool Cancelled() const override { return cancel_ && cancel_->IsCancelled(); }
  void Finish();

 private:
  const CancelFlag* cancel_;
  double min_interval_s_;
  bool enabled_;
  bool printed_ = false;
  RecentRate rate_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  std::atomic<bool> busy_{false};
};

// "1h02m", "3m05s", "12.3s"
std::string FormatDuration(double seconds);

}  // namespace camloc
