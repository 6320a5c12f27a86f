#include "core/base/progress.h"

#include <cstdio>

namespace camloc {

std::string FormatDuration(double seconds) {
  char buf[64];
  if (seconds < 0) seconds = 0;
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.1fs", seconds);
  } else if (seconds < 3600) {
    int s = static_cast<int>(seconds + 0.5);
    std::snprintf(buf, sizeof buf, "%dm%02ds", s / 60, s % 60);
  } else {
    int m = static_cast<int>(seconds / 60 + 0.5);
    std::snprintf(buf, sizeof buf, "%dh%02dm", m / 60, m % 60);
  }
  return buf;
}

double EstimateRemainingSeconds(double elapsed_s, int64_t first_done, int64_t done, int64_t total) {
  if (total <= 0 || done <= first_done || !(elapsed_s > 0)) return -1;
  if (done >= total) return 0;
  return elapsed_s * static_cast<double>(total - done) / static_cast<double>(done - first_done);
}

void RecentRate::Add(double t_s, int64_t done) {
  if (!samples_.empty() && done < samples_.back().second) samples_.clear();
  samples_.emplace_back(t_s, done);
  // Keep one sample at or before the window's start as the anchor.
  while (samples_.size() > 2 && samples_[1].first <= t_s - window_s_) samples_.pop_front();
}

double RecentRate::Remaining(int64_t total) const {
  if (samples_.size() < 2) return total > 0 && !samples_.empty() && samples_.back().second >= total ? 0 : -1;
  const auto& a = samples_.front();
  const auto& b = samples_.back();
  return EstimateRemainingSeconds(b.first - a.first, a.second, b.second, total);
}

ConsoleProgress::ConsoleProgress(const CancelFlag* cancel, double min_interval_s, bool enabled)
    : cancel_(cancel), min_interval_s_(min_interval_s), enabled_(enabled),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

ConsoleProgress::~ConsoleProgress() { Finish(); }

void ConsoleProgress::Report(int64_t done, int64_t total, const std::string& what) {
  if (!enabled_) return;
  bool expected = false;
  if (!busy_.compare_exchange_strong(expected, true)) return;  // another thread prints
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  const bool final_report = total > 0 && done >= total;
  // The rate counts from the first report: setup before it (loading) is not work done.
  const double t = std::chrono::duration<double>(now - start_).count();
  if (rate_.last_time() < 0 || t - rate_.last_time() >= 0.25 || final_report) rate_.Add(t, done);
  if (since_last >= min_interval_s_ || final_report || !printed_) {
    last_ = now;
    const double left = rate_.Remaining(total);
    const std::string eta = left < 0 ? "?" : FormatDuration(left);
    const double pct = total > 0 ? 100.0 * done / total : 0.0;
    std::fprintf(stderr, "\r%s  %lld/%lld  %5.1f%%  elapsed %s  ETA %s\033[K", what.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total), pct,
                 FormatDuration(t).c_str(), eta.c_str());
    std::fflush(stderr);
    printed_ = true;
  }
  busy_.store(false);
}

void ConsoleProgress::Finish() {
  if (enabled_ && printed_) {
    std::fprintf(stderr, "\n");
    printed_ = false;
  }
}

}  // namespace camloc
