#include "app/job_runner.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QMetaObject>
#include <QPointer>
#include <QThread>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

namespace camloc::app {

struct JobRunner::Job : public Progress {
  int id = 0;
  QString name;
  CancelFlag cancel;
  QPointer<JobRunner> runner;
  std::mutex mu;
  std::chrono::steady_clock::time_point last_emit{};
  std::thread thread;

  void Report(int64_t done, int64_t total, const std::string& what) override {
    const auto now = std::chrono::steady_clock::now();
    {
      std::lock_guard<std::mutex> lock(mu);
      if (now - last_emit < std::chrono::milliseconds(100) && done < total) return;
      last_emit = now;
    }
    QPointer<JobRunner> r = runner;
    const int job_id = id;
    const QString text = QString::fromStdString(what);
    if (r)
      QMetaObject::invokeMethod(
          r, [r, job_id, text, done, total] { if (r) Q_EMIT r->JobProgress(job_id, text, done, total); },
          Qt::QueuedConnection);
  }
  bool Cancelled() const override { return cancel.IsCancelled(); }
};

JobRunner::JobRunner(QObject* parent) : QObject(parent) {}

JobRunner::~JobRunner() {
  CancelAll();
  for (auto& [id, job] : jobs_)
    if (job->thread.joinable()) job->thread.join();
}

int JobRunner::Start(const QString& name, Work work) {
  auto job = std::make_shared<Job>();
  job->id = next_id_++;
  job->name = name;
  job->runner = this;
  jobs_[job->id] = job;
  Q_EMIT JobStarted(job->id, name);
  job->thread = std::thread([job, work = std::move(work)] {
    Continuation cont;
    bool ok = true;
    QString message;
    try {
      cont = work(*job);
      if (job->Cancelled()) message = QStringLiteral("cancelled");
    } catch (const std::exception& e) {
      ok = false;
      message = QString::fromStdString(e.what());
    } catch (...) {
      ok = false;
      message = QStringLiteral("unknown error");
    }
    QPointer<JobRunner> r = job->runner;
    if (r)
      QMetaObject::invokeMethod(
          r, [r, id = job->id, ok, message, cont] { if (r) r->Finish(id, ok, message, cont); },
          Qt::QueuedConnection);
  });
  return job->id;
}

void JobRunner::Finish(int id, bool ok, const QString& message, const Continuation& cont) {
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return;
  auto job = it->second;
  if (job->thread.joinable()) job->thread.join();
  jobs_.erase(it);
  QString msg = message;
  if (ok && cont) {
    try {
      cont();
    } catch (const std::exception& e) {
      ok = false;
      msg = QString::fromStdString(e.what());
    }
  }
  Q_EMIT JobFinished(id, job->name, ok, msg);
}

void JobRunner::Cancel(int id) {
  auto it = jobs_.find(id);
  if (it != jobs_.end()) it->second->cancel.Cancel();
}

void JobRunner::CancelAll() {
  for (auto& [id, job] : jobs_) job->cancel.Cancel();
}

bool JobRunner::WaitForIdle(int timeout_ms) {
  QElapsedTimer t;
  t.start();
  while (!jobs_.empty()) {
    if (t.elapsed() > timeout_ms) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    QThread::msleep(5);
  }
  QCoreApplication::processEvents();
  return true;
}

}  // namespace camloc::app
