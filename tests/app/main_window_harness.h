// The main window as the GUI tests open it: a fixture with a session, a job runner, the
// window shown at 1200 x 900, and the session's log collected by level.
#pragma once

#include <gtest/gtest.h>

#include <QObject>
#include <QString>
#include <vector>

#include "app/job_runner.h"
#include "app/main_window.h"
#include "app/session.h"

namespace camloc::app::smoke {

class MainWindowTest : public ::testing::Test {
 protected:
  MainWindowTest() {
    window.resize(1200, 900);
    window.show();
    QObject::connect(&session, &Session::Log, [this](int level, const QString& m) {
      (level >= 2 ? errors : level == 1 ? warnings : infos).push_back(m);
    });
  }

  Session session;
  JobRunner jobs;
  MainWindow window{&session, &jobs};
  std::vector<QString> errors, warnings, infos;  // levels >= 2, 1 and 0
};

}  // namespace camloc::app::smoke
