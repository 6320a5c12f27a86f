// camloc: the inspection GUI.
//   camloc [PATH] [--sequence NAME] [--model MODEL] [--refine-model MODEL]...
//          [--translation-model MODEL]... [--forward-model MODEL]... [--wide-model MODEL] [--frame N]
//          [--localize] [--screenshot out.png [--pane all|rgb|depth|overlay|map]]
//   camloc --calibrate --calib-image IMG --calib-scan SCAN --calib CALIB [--calib-extrinsic JSON]
//          [--kitti-camera N] [--calib-perturb "dx dy dz dr dp dy"] [--calib-sweep AXIS[,AXIS]]
//          [--screenshot out.png]   (the calibration debugger)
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
#include <cstdlib>
#include <string>

#include "app/calibration_window.h"
#include "app/controllers/calibration_controller.h"
#include "app/controllers/frame_view_controller.h"
#include "app/controllers/localizer_controller.h"
#include "app/controllers/open_controller.h"
#include "app/job_runner.h"
#include "app/loaders.h"
#include "app/main_window.h"
#include "app/session.h"
#include "widgets/calibration_panel.h"
#include "core/base/openmp_wait.h"
#include "core/base/resources.h"
#include "core/localize/bundled_chain.h"
#include "tools/version.h"

using namespace camloc::app;

namespace {
// The calibration debugger alone: open the rig; with --screenshot, wait for it, capture, exit.
struct CalibStart {
  QString perturb;  // "dx dy dz droll dpitch dyaw": start from the calibration corrected by this
  QString sweep;    // "yaw" or "yaw,pitch": run this sweep once open (±2 deg / ±0.2 m)
};

int RunCalibrationDebugger(QApplication& qapp, const CalibRigPaths& paths, const QString& screenshot,
                           const CalibStart& start) {
  JobRunner jobs;
  CalibrationWindow window(&jobs);
  window.show();
  int errors = 0;
  const bool headless = !screenshot.isEmpty();
  QObject::connect(window.controller(), &CalibrationController::Log, [&errors, headless](int level, const QString& msg) {
    if (headless || level >= 2)
      std::fprintf(stderr, "%s: %s\n", level >= 2 ? "error" : level == 1 ? "warning" : "info", qPrintable(msg));
    if (level >= 2) ++errors;
  });
  // Parsed before anything is opened, so a typo fails at once.
  camloc::calib::Correction perturb;
  if (!start.perturb.isEmpty()) {
    const QStringList v = start.perturb.split(' ', Qt::SkipEmptyParts);
    bool ok = v.size() == 6;
    for (int i = 0; ok && i < 6; ++i) perturb.values(i) = v[i].toDouble(&ok);
    if (!ok) {
      std::fprintf(stderr, "error: --calib-perturb: expected six numbers \"dx dy dz droll dpitch dyaw\" (m, deg), got '%s'\n",
                   qPrintable(start.perturb));
      return 2;
    }
  }
  camloc::widgets::CalibSweepSettings sweep;
  if (!start.sweep.isEmpty()) {
    const QStringList axes = start.sweep.split(',');
    camloc::calib::Axis a, b;
    if (axes.size() > 2 || !camloc::calib::ParseAxis(axes[0].toStdString(), &a) ||
        (axes.size() == 2 && !camloc::calib::ParseAxis(axes[1].toStdString(), &b))) {
      std::fprintf(stderr, "error: --calib-sweep: expected one or two of x, y, z, roll, pitch, yaw (e.g. yaw or yaw,pitch), got '%s'\n",
                   qPrintable(start.sweep));
      return 2;
    }
    sweep.axis_a = static_cast<int>(a);
    sweep.half_range_a = camloc::calib::IsRotation(a) ? 2.0 : 0.2;
    if (axes.size() == 2) {
      sweep.axis_b = static_cast<int>(b);
      sweep.half_range_b = camloc::calib::IsRotation(b) ? 2.0 : 0.2;
      sweep.steps = 21;
    }
    window.panel()->SetSweepSettings(sweep);
  }
  QObject::connect(window.controller(), &CalibrationController::Opened, window.controller(), [&] {
    if (!start.perturb.isEmpty()) window.controller()->SetCorrection(perturb, "--calib-perturb");
    if (!start.sweep.isEmpty()) window.controller()->Sweep();
  });
  window.controller()->Open(paths);
  if (!headless) return qapp.exec();
  if (!jobs.WaitForIdle(600000)) return 3;
  QApplication::processEvents();
  if (!jobs.WaitForIdle(600000)) return 3;
  QApplication::processEvents();
  if (!window.controller()->session().is_open()) return 1;
  return window.SaveScreenshot(screenshot) && errors == 0 ? 0 : 1;
}

// The variable's value, or nullptr when it is unset or empty.
const char* NonEmptyEnv(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : nullptr;
}

// --help and --version need no display: answered offscreen unless a platform is chosen
// (QT_QPA_PLATFORM, -platform).
void AnswerHelpOffscreen(int argc, char** argv) {
  if (NonEmptyEnv("QT_QPA_PLATFORM")) return;
  bool asks_help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-platform" || a == "--platform") return;
    if (a == "-h" || a == "--help" || a == "--help-all" || a == "-v" || a == "--version" || a == "-?")
      asks_help = true;
  }
  if (asks_help) qputenv("QT_QPA_PLATFORM", "offscreen");
}

// Without a display (none named, or one named that cannot be reached) Qt reports a fatal
// message while QApplication starts and then aborts with a core dump. This handler,
// installed for that start alone, turns it into a message that says what to do, exit 2.
QtMessageHandler previous_handler = nullptr;
void StartupMessageHandler(QtMsgType type, const QMessageLogContext& context, const QString& message) {
  if (type == QtFatalMsg && message.contains("platform plugin")) {
    const char* display = NonEmptyEnv("DISPLAY");
    if (!display) display = NonEmptyEnv("WAYLAND_DISPLAY");
    if (display)
      std::fprintf(stderr, "camloc: cannot open a window on the display %s (Qt's reasons above). ", display);
    else
      std::fprintf(stderr, "camloc: no display to open a window on (DISPLAY and WAYLAND_DISPLAY are not set). ");
    std::fprintf(stderr,
                 "Run it in a desktop session or under xvfb-run (scripts/demo does that); camloc-cli does every "
                 "job without a window.\n");
    std::fflush(stderr);
    std::_Exit(2);
  }
  if (previous_handler) previous_handler(type, context, message);
}
}  // namespace

int main(int argc, char** argv) {
  AnswerHelpOffscreen(argc, argv);
  camloc::RestartWithShortOpenMpSpin(argv);  // before any thread; returns when the environment sets the spin
  // VTK's OpenGL surface format must be the default before QApplication exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  previous_handler = qInstallMessageHandler(StartupMessageHandler);
  QApplication qapp(argc, argv);
  qInstallMessageHandler(previous_handler);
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
  QCommandLineOption refine_opt("refine-model",
                                "Second model, run after the first from its estimate (refine stage); repeat it "
                                "for more stages, each from the estimate of the one before.",
                                "model");
  QCommandLineOption translation_opt("translation-model",
                                     "Model of a translation-only stage after the Manhattan stage (repeat the option for more stages, in order).", "model");
  QCommandLineOption forward_opt("forward-model",
                                 "Model of a forward stage after the translation stages, its forward translation alone "
                                 "applied (repeat the option for more stages, in order).", "model");
  QCommandLineOption wide_opt("wide-model",
                              "First stage for far guesses, in the model's place when Far guesses: wide stage first is checked.",
                              "model");
  QCommandLineOption chain_opt("chain",
                               "Bundled chain whose files open when --model is not given: default (a forward camera) "
                               "or side (a side-mounted camera; its networks also trained on side views). Its far "
                               "chain's first stage (far, or side-far) opens as the wide model.",
                               "name", "default");
  QCommandLineOption frame_opt("frame", "Frame to show first.", "n", "0");
  QCommandLineOption localize_opt("localize", "Localize the shown frame before the screenshot.");
  QCommandLineOption shot_opt("screenshot", "Render the window (or --pane) to a PNG and exit.", "png");
  QCommandLineOption pane_opt("pane", "all, rgb, depth, overlay or map.", "pane", "all");
  QCommandLineOption calibrate_opt("calibrate", "Open the calibration debugger (camera-LiDAR extrinsic) on one rig.");
  QCommandLineOption calib_image_opt("calib-image", "Calibration debugger: the camera image.", "image");
  QCommandLineOption calib_scan_opt("calib-scan", "Calibration debugger: the LiDAR scan (.bin, .pcd, .ply; LiDAR frame).", "scan");
  QCommandLineOption calib_opt("calib", "Calibration debugger: calib.yaml, KITTI calib.txt or OpenCalib *-intrinsic.json.", "calib");
  QCommandLineOption calib_ext_opt("calib-extrinsic", "Calibration debugger: OpenCalib extrinsic JSON (default: found beside --calib).", "json");
  QCommandLineOption kitti_cam_opt("kitti-camera", "Calibration debugger: KITTI camera P0..P3.", "n", "2");
  QCommandLineOption calib_perturb_opt("calib-perturb", "Calibration debugger: start from the calibration corrected by "
                                       "\"dx dy dz droll dpitch dyaw\" (m, deg, camera frame); Blink shows the given one.", "six numbers");
  QCommandLineOption calib_sweep_opt("calib-sweep", "Calibration debugger: sweep this axis (or two, \"yaw,pitch\") once open.", "axes");
  for (auto* o : {&seq_opt, &model_opt, &refine_opt, &translation_opt, &forward_opt, &wide_opt, &chain_opt, &frame_opt, &localize_opt, &shot_opt, &pane_opt, &calibrate_opt, &calib_image_opt,
                  &calib_scan_opt, &calib_opt, &calib_ext_opt, &kitti_cam_opt, &calib_perturb_opt, &calib_sweep_opt})
    cli.addOption(*o);
  cli.process(qapp);

  if (cli.isSet(calibrate_opt)) {
    CalibRigPaths paths;
    paths.image = cli.value(calib_image_opt).toStdString();
    paths.scan = cli.value(calib_scan_opt).toStdString();
    paths.calib = cli.value(calib_opt).toStdString();
    paths.extrinsic = cli.value(calib_ext_opt).toStdString();
    paths.kitti_camera = cli.value(kitti_cam_opt).toInt();
    const CalibStart start{cli.value(calib_perturb_opt), cli.value(calib_sweep_opt)};
    return RunCalibrationDebugger(qapp, paths, cli.isSet(shot_opt) ? cli.value(shot_opt) : QString(), start);
  }

  // The chains to open are those that name a far chain; the far chains are not: their
  // first stage is the wide model, which "wide stage first" runs in the opened chain's place.
  const QString chain_name = cli.value(chain_opt);
  {
    QStringList openable;
    for (const std::string& n : camloc::localize::BundledChainNames())
      if (!camloc::localize::BundledChainNamed(n)->far_chain.empty()) openable << QString::fromStdString(n);
    if (!openable.contains(chain_name)) {
      std::fprintf(stderr, "camloc: --chain %s: not a chain to open (%s)\n", qPrintable(chain_name),
                   qPrintable(openable.join(" or ")));
      return 2;
    }
  }
  bool frame_ok = false;
  const int first_frame = cli.value(frame_opt).toInt(&frame_ok);
  if (!frame_ok || first_frame < 0) {
    std::fprintf(stderr, "camloc: --frame %s: expected a frame number (0 or more)\n", qPrintable(cli.value(frame_opt)));
    return 2;
  }
  if (cli.isSet(chain_opt) && cli.isSet(model_opt)) {
    std::fprintf(stderr, "camloc: --chain opens the bundled files; it does not go with --model\n");
    return 2;
  }

  Session session;
  JobRunner jobs;
  MainWindow window(&session, &jobs);
  window.show();

  const QStringList args = cli.positionalArguments();
  // Without --model the GUI opens the bundled chains' files (camloc-cli localize --chain
  // default, or --chain side; its far chain's first stage as the wide model), from the build
  // tree or the installed share/camloc: those of each list that are present, in order, and
  // says in the log which file each list stopped at.
  const bool bundled = !cli.isSet(model_opt);
  const camloc::localize::PresentChain chain = camloc::localize::PresentBundledChain(chain_name.toStdString());
  // The far chain that goes with it (far, or side-far beside the side chain) gives the wide model.
  const camloc::localize::PresentChain far = camloc::localize::PresentBundledChain(chain.chain.far_chain);
  window.UseFarChain(chain.chain.far_chain);
  const auto paths = [](const std::vector<std::string>& files) {
    QStringList list;
    for (const std::string& f : files) list << QString::fromStdString(f);
    return list;
  };
  if (!bundled) {
    window.open_controller()->OpenModel(cli.value(model_opt));
  } else if (!chain.chain.first.empty()) {
    window.open_controller()->OpenModel(QString::fromStdString(chain.chain.first));  // the bundled model
  }
  if (cli.isSet(refine_opt)) {
    window.open_controller()->OpenRefineModels(cli.values(refine_opt));
  } else if (bundled) {
    window.open_controller()->OpenRefineModels(paths(chain.chain.refine));
  }
  if (cli.isSet(translation_opt)) {
    window.localizer_controller()->OpenTranslationModels(cli.values(translation_opt));
  } else if (bundled) {
    window.localizer_controller()->OpenTranslationModels(paths(chain.chain.translation));
  }
  if (cli.isSet(forward_opt)) {
    window.localizer_controller()->OpenForwardModels(cli.values(forward_opt));
  } else if (bundled && !chain.chain.forward.empty()) {
    window.localizer_controller()->OpenForwardModels(paths(chain.chain.forward));
  }
  if (cli.isSet(wide_opt)) {
    window.localizer_controller()->OpenWideModel(cli.value(wide_opt));
  } else if (bundled && !far.chain.first.empty()) {
    // Open but not checked: it harms guesses within 0.5 m / 5 deg.
    window.localizer_controller()->OpenWideModel(QString::fromStdString(far.chain.first));
  }
  if (bundled) {
    // A partial install: the chain runs the stages whose files are there.
    QStringList missing = paths(chain.missing);
    if (far.chain.first.empty() && !far.missing.empty() && !missing.contains(QString::fromStdString(far.missing.front())))
      missing << QString::fromStdString(far.missing.front());
    if (!missing.isEmpty()) {
      const QString message =
          QObject::tr("the bundled localizer chain is incomplete (missing: %1); the stages of each list before its "
                      "missing file are open (File > Open model... adds others)")
              .arg(missing.join(", "));
      Q_EMIT session.Log(1, message);
      std::fprintf(stderr, "warning: %s\n", qPrintable(message));
    }
  }
  if (cli.isSet(frame_opt)) session.ShowFrameWhenOpened(first_frame);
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
