// Opening things: a dataset root, a garage, a sequence, a map, an estimate trajectory, a
// model. Loading runs as a job; a bad file is reported and the Session keeps what it had.
#pragma once

#include <QObject>
#include <QString>
#include <QStringList>

namespace camloc::app {

class Session;
class JobRunner;

class OpenController : public QObject {
  Q_OBJECT

 public:
  OpenController(Session* session, JobRunner* jobs, QObject* parent = nullptr);

  // Any path: decides by its kind. `sequence` picks a sequence of a root ("G0/T0_J0_K0" or
  // just "T0_J0_K0"); empty = the first.
  void Open(const QString& path, const QString& sequence = {});
  void OpenSequence(const QString& dir);
  void OpenMap(const QString& path);
  void OpenEstimate(const QString& path);
  void OpenModel(const QString& path);
  // A second model for the learned localizer's refine stage (e.g. one trained for translation),
  // in place of the refine stages open; Add appends one more stage after them.
  // OpenRefineModels opens a whole cascade at once (none if a file is missing).
  void OpenRefineModel(const QString& path) { OpenRefineModels({path}); }
  void OpenRefineModels(const QStringList& paths);
  void AddRefineModel(const QString& path);
  // Generates the demo data set into `dir` in the background (progress, cancel), then opens it.
  void GenerateDemo(const QString& dir);
  QStringList sequences() const { return sequences_; }
  QStringList RecentFiles() const;

 Q_SIGNALS:
  void SequencesListed(const QStringList& names);
  void RecentFilesChanged();

 private:
  void AddRecent(const QString& path);
  Session* session_;
  JobRunner* jobs_;
  QString root_;
  QStringList sequences_;
};

}  // namespace camloc::app
