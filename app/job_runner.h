// Runs core work off the GUI thread. A job is a function run on a worker thread that
// returns a continuation; the continuation is run on the GUI thread (queued), so results
// are handed back owned, and widgets are only ever touched from the GUI thread.
// Progress reports are merged: at most one signal every 100 ms per job.
#pragma once

#include <QObject>
#include <QString>
#include <atomic>
#include <functional>
#include <map>
#include <memory>

#include "core/base/progress.h"

namespace camloc::app {

class JobRunner : public QObject {
  Q_OBJECT

 public:
  // Work runs on a worker thread; it returns what to do on the GUI thread with its result.
  // Throwing is allowed: the message is reported through JobFinished(ok = false).
  using Continuation = std::function<void()>;
  using Work = std::function<Continuation(Progress& progress)>;

  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;

  int Start(const QString& name, Work work);
  void Cancel(int id);
  void CancelAll();
  bool busy() const { return !jobs_.empty(); }
  int active_jobs() const { return static_cast<int>(jobs_.size()); }
  // Processes GUI events until no job is left or timeout_ms passed; false on timeout.
  // For headless modes and tests only.
  bool WaitForIdle(int timeout_ms);

 Q_SIGNALS:
  void JobStarted(int id, const QString& name);
  void JobProgress(int id, const QString& what, qint64 done, qint64 total);
  void JobFinished(int id, const QString& name, bool ok, const QString& message);

 private:
  struct Job;
  void Finish(int id, bool ok, const QString& message, const Continuation& cont);
  std::map<int, std::shared_ptr<Job>> jobs_;
  int next_id_ = 1;
};

}  // namespace camloc::app
