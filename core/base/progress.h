// Progress and cancel without Qt, so the CLI and the GUI run the same long jobs.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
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

// Prints "what  done/total  pct%  elapsed  ETA" on one terminal line (stderr), at most
// every `min_interval_s` seconds, and a final line at the end. The ETA counts from the
// first report's `done`, so a job that resumes part-way gets an honest one.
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
  int64_t first_done_ = -1;  // `done` of the first report, and when it came
  std::chrono::steady_clock::time_point first_time_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  std::atomic<bool> busy_{false};
};

// "1h02m", "3m05s", "12.3s"
std::string FormatDuration(double seconds);

}  // namespace camloc
