// camloc: the inspection GUI.
//   camloc [PATH] [--sequence NAME] [--model MODEL] [--frame N]
//          [--localize] [--screenshot out.png [--pane all|rgb|depth|overlay|map]]
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QMessageBox>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>
#include <cstdio>

#include "app/controllers/frame_view_controller.h"
#include "app/controllers/localizer_controller.h"
#include "app/controllers/open_controller.h"
#include "app/job_runner.h"
#include "app/main_window.h"
#include "app/session.h"
#include "core/base/resources.h"
#include "tools/version.h"

using namespace camloc::app;

int main(int argc, char** argv) {
  // VTK's OpenGL surface format must be the default before QApplication exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication qapp(argc, argv);
  QApplication::setApplicationName("camloc");
  QApplication::setOrganizationName("camloc");
  QApplication::setApplicationVersion(camloc::kVersion);

  QCommandLineParser cli;
  cli.setApplicationDescription("camloc: localize a camera in a sparse LiDAR map, and inspect every step.");
  cli.addHelpOption();
  cli.addVersionOption();
  cli.addPositionalArgument("path", "A dataset root, garage, sequence folder, map or trajectory file.");
  QCommandLineOption seq_opt("sequence", "Sequence of a dataset root to open (e.g. G0/T0_J0_K0).", "name");
  QCommandLineOption model_opt("model", "Model file for the learned localizer.", "model");
  QCommandLineOption frame_opt("frame", "Frame to show first.", "n", "0");
  QCommandLineOption localize_opt("localize", "Localize the shown frame before the screenshot.");
  QCommandLineOption shot_opt("screenshot", "Render the window (or --pane) to a PNG and exit.", "png");
  QCommandLineOption pane_opt("pane", "all, rgb, depth, overlay or map.", "pane", "all");
  for (auto* o : {&seq_opt, &model_opt, &frame_opt, &localize_opt, &shot_opt, &pane_opt}) cli.addOption(*o);
  cli.process(qapp);

  Session session;
  JobRunner jobs;
  MainWindow window(&session, &jobs);
  window.show();

  const QStringList args = cli.positionalArguments();
  if (cli.isSet(model_opt)) {
    window.open_controller()->OpenModel(cli.value(model_opt));
  } else {
    // The bundled model, from the build tree or the installed share/camloc.
    const QString bundled = QString::fromStdString(camloc::ResourcePath("models/enforcenet.pt"));
    if (QFileInfo::exists(bundled)) window.open_controller()->OpenModel(bundled);
  }
  if (!args.isEmpty()) window.open_controller()->Open(args.front(), cli.value(seq_opt));

  const bool headless = cli.isSet(shot_opt);
  if (args.isEmpty() && !headless) {
    // Started with no data: offer the demo garage (generated once, then reused).
    const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/demo";
    if (QFileInfo::exists(dir + "/splits.json")) {
      window.open_controller()->Open(dir);
    } else {
      QTimer::singleShot(0, &window, [&window, dir] {
        if (QMessageBox::question(&window, "camloc",
                                  QObject::tr("Nothing is open. Generate the demo garage (about 2 minutes) into\n%1\nand open it?").arg(dir)) ==
            QMessageBox::Yes) {
          QDir().mkpath(dir);
          window.open_controller()->GenerateDemo(dir);
        }
      });
    }
  }
  if (headless) {
    // Load, go to the frame, render, capture, exit. Errors make the exit code non-zero.
    int errors = 0;
    QObject::connect(&session, &Session::Log, [&errors](int level, const QString& msg) {
      std::fprintf(stderr, "%s: %s\n", level >= 2 ? "error" : level == 1 ? "warning" : "info", qPrintable(msg));
      if (level >= 2) ++errors;
    });
    QObject::connect(&jobs, &JobRunner::JobFinished, [&errors](int, const QString& name, bool ok, const QString& msg) {
      if (!ok) {
        std::fprintf(stderr, "error: %s: %s\n", qPrintable(name), qPrintable(msg));
        ++errors;
      }
    });
    if (!jobs.WaitForIdle(600000)) return 3;
    session.SetFrame(cli.value(frame_opt).toInt());
    window.frame_view()->Refresh();
    if (!jobs.WaitForIdle(600000)) return 3;
    if (cli.isSet(localize_opt)) {
      window.localizer_controller()->Reset();
      window.localizer_controller()->Run();
      if (!jobs.WaitForIdle(600000)) return 3;
    }
    QApplication::processEvents();
    const bool ok = window.SaveScreenshot(cli.value(shot_opt), cli.value(pane_opt));
    return ok && errors == 0 ? 0 : 1;
  }
  return qapp.exec();
}
