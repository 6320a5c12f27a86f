#include "app/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPainter>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QSplitter>
#include <QStatusBar>
#include <algorithm>

#include <QGuiApplication>
#include <QScreen>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>

#include "app/controllers/annotation_controller.h"
#include "app/calibration_window.h"
#include "app/controllers/frame_view_controller.h"
#include "app/controllers/localizer_controller.h"
#include "app/controllers/map_view_controller.h"
#include "app/controllers/open_controller.h"
#include "app/controllers/pick_controller.h"
#include "app/controllers/plots_controller.h"
#include "app/controllers/timeline_controller.h"
#include "app/job_runner.h"
#include "core/localize/bundled_chain.h"
#include "app/session.h"
#include "widgets/annotation_panel.h"
#include "widgets/error_plots.h"
#include "widgets/image_pane.h"
#include "widgets/localizer_panel.h"
#include "widgets/map_view.h"
#include "widgets/timeline.h"
#include "widgets/view_options.h"

namespace camloc::app {

MainWindow::MainWindow(Session* session, JobRunner* jobs, QWidget* parent)
    : QMainWindow(parent), session_(session), jobs_(jobs) {
  setWindowTitle("camloc");
  setAcceptDrops(true);

  // Centre: RGB | depth | overlay above the 3-D view.
  auto* central = new QSplitter(Qt::Vertical, this);
  auto* top = new QWidget(central);
  auto* top_layout = new QVBoxLayout(top);
  top_layout->setContentsMargins(0, 0, 0, 0);
  view_options_ = new widgets::ViewOptions(top);
  top_layout->addWidget(view_options_);
  auto* panes = new QSplitter(Qt::Horizontal, top);
  rgb_ = new widgets::ImagePane(tr("RGB"), panes);
  depth_ = new widgets::ImagePane(tr("Rendered depth"), panes);
  overlay_ = new widgets::ImagePane(tr("Overlay"), panes);
  top_layout->addWidget(panes, 1);
  map_view_ = new widgets::MapView(central);
  central->addWidget(top);
  central->addWidget(map_view_);
  central->setStretchFactor(0, 2);
  central->setStretchFactor(1, 3);
  central->setSizes({380, 560});
  setCentralWidget(central);

  // Timeline along the bottom.
  timeline_ = new widgets::Timeline(this);
  auto* tl_bar = new QToolBar(tr("Timeline"), this);
  tl_bar->setObjectName("timeline");
  tl_bar->setMovable(false);
  tl_bar->addWidget(timeline_);
  addToolBar(Qt::BottomToolBarArea, tl_bar);

  // Docks.
  sequences_ = new QListWidget(this);
  auto* seq_dock = new QDockWidget(tr("Sequences"), this);
  seq_dock->setObjectName("sequences");
  seq_dock->setWidget(sequences_);
  addDockWidget(Qt::LeftDockWidgetArea, seq_dock);

  auto* loc_panel = localizer_panel_ = new widgets::LocalizerPanel(this);
  UseFarChain("far");
  auto* loc_dock = new QDockWidget(tr("Localizer"), this);
  loc_dock->setObjectName("localizer");
  loc_dock->setWidget(loc_panel);
  addDockWidget(Qt::LeftDockWidgetArea, loc_dock);

  plots_ = new widgets::ErrorPlots(this);
  auto* plot_dock = new QDockWidget(tr("Errors"), this);
  plot_dock->setObjectName("plots");
  plot_dock->setWidget(plots_);
  addDockWidget(Qt::RightDockWidgetArea, plot_dock);

  annotation_panel_ = new widgets::AnnotationPanel(this);
  auto* ann_dock = new QDockWidget(tr("Annotations"), this);
  ann_dock->setObjectName("annotations");
  ann_dock->setWidget(annotation_panel_);
  addDockWidget(Qt::LeftDockWidgetArea, ann_dock);
  tabifyDockWidget(loc_dock, ann_dock);
  loc_dock->raise();

  log_ = new QPlainTextEdit(this);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  auto* log_dock = new QDockWidget(tr("Log"), this);
  log_dock->setObjectName("log");
  log_dock->setWidget(log_);
  addDockWidget(Qt::RightDockWidgetArea, log_dock);
  // The right-hand docks wide enough for the error plots' axes and a log line of a model path.
  plots_->setMinimumWidth(280);

  // Status bar: files, frame and pose, job progress with cancel.
  status_files_ = new QLabel(this);
  status_frame_ = new QLabel(this);
  job_progress_ = new QProgressBar(this);
  job_progress_->setMaximumWidth(220);
  job_progress_->setVisible(false);
  job_cancel_ = new QToolButton(this);
  job_cancel_->setText(tr("Cancel"));
  job_cancel_->setVisible(false);
  statusBar()->addWidget(status_files_, 1);
  statusBar()->addWidget(status_frame_, 1);
  status_pick_ = new QLabel(this);
  status_pick_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  statusBar()->addWidget(status_pick_, 2);
  statusBar()->addPermanentWidget(job_progress_);
  statusBar()->addPermanentWidget(job_cancel_);

  // Controllers.
  open_ = new OpenController(session_, jobs_, this);
  frame_view_ = new FrameViewController(session_, jobs_, view_options_, rgb_, depth_, overlay_, this);
  map_ctl_ = new MapViewController(session_, map_view_, this);
  timeline_ctl_ = new TimelineController(session_, timeline_, this);
  plots_ctl_ = new PlotsController(session_, plots_, this);
  localizer_ctl_ = new LocalizerController(session_, jobs_, loc_panel, view_options_, this);
  connect(plots_, &widgets::ErrorPlots::IterationClicked, localizer_ctl_,
          [this](int k) { localizer_ctl_->SelectIteration(k - 1); });
  annotation_ctl_ = new AnnotationController(session_, annotation_panel_, timeline_, this);
  pick_ctl_ = new PickController(session_, view_options_, map_view_, {rgb_, depth_, overlay_}, this);
  connect(frame_view_, &FrameViewController::DepthRendered, pick_ctl_, &PickController::SetDepth);
  connect(pick_ctl_, &PickController::InfoChanged, status_pick_, &QLabel::setText);

  connect(session_, &Session::Log, this, &MainWindow::AppendLog);
  connect(session_, &Session::FrameChanged, this, &MainWindow::UpdateStatus);
  connect(session_, &Session::MapChanged, this, &MainWindow::UpdateStatus);
  connect(session_, &Session::SequenceChanged, this, &MainWindow::UpdateStatus);
  connect(open_, &OpenController::SequencesListed, this, [this](const QStringList& names) {
    sequences_->clear();
    sequences_->addItems(names);
  });
  connect(sequences_, &QListWidget::itemActivated, this, [this](QListWidgetItem* item) {
    open_->OpenSequence(QDir(session_->dataset_root()).filePath(item->text()));
  });
  connect(jobs_, &JobRunner::JobStarted, this, [this](int, const QString& name) {
    if (name.startsWith("render frame")) return;
    job_progress_->setFormat(name + " %p%");
    job_progress_->setRange(0, 0);
    job_progress_->setVisible(true);
    job_cancel_->setVisible(true);
  });
  connect(jobs_, &JobRunner::JobProgress, this, [this](int, const QString& what, qint64 done, qint64 total) {
    if (total > 0) {
      job_progress_->setRange(0, 1000);
      job_progress_->setValue(static_cast<int>(1000 * done / total));
    }
    if (!what.isEmpty()) job_progress_->setFormat(what + " %p%");
  });
  connect(jobs_, &JobRunner::JobFinished, this, [this](int, const QString& name, bool ok, const QString& msg) {
    if (!ok) {
      AppendLog(2, name + ": " + msg);
      if (!name.startsWith("render frame")) statusBar()->showMessage(tr("%1 failed: %2").arg(name, msg), 8000);
    } else if (!name.startsWith("render frame")) {
      AppendLog(0, name + (msg.isEmpty() ? tr(": done") : ": " + msg));
    }
    if (!jobs_->busy()) {
      job_progress_->setVisible(false);
      job_cancel_->setVisible(false);
    }
  });
  connect(job_cancel_, &QToolButton::clicked, jobs_, &JobRunner::CancelAll);

  BuildMenus();
  UpdateStatus();
  // As large as the screen allows, up to 1800 x 1000, the localizer dock and the error plots
  // given room beside the views once the window is laid out.
  const QRect screen = QGuiApplication::primaryScreen()->availableGeometry();
  resize(std::min(1800, screen.width()), std::min(1000, screen.height()));
  QTimer::singleShot(0, this, [this, loc_dock, plot_dock] {
    resizeDocks({loc_dock, plot_dock}, {640, 280}, Qt::Horizontal);
  });
}

void MainWindow::BuildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open dataset or sequence..."), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Open dataset root or sequence folder"));
    if (!dir.isEmpty()) open_->Open(dir);
  }, QKeySequence::Open);
  file->addAction(tr("Open &map..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open map"), {}, tr("Point clouds (*.pcd *.ply *.bin)"));
    if (!f.isEmpty()) open_->OpenMap(f);
  });
  file->addAction(tr("Open &trajectory (estimate)..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open trajectory"), {},
                                                   tr("Trajectories (*.tum *.txt *.csv *.kitti)"));
    if (!f.isEmpty()) open_->OpenEstimate(f);
  });
  file->addAction(tr("Open mo&del..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open model"), {}, tr("Models (*.pt)"));
    if (!f.isEmpty()) open_->OpenModel(f);
  });
  file->addAction(tr("Open &refine model..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open refine model"), {}, tr("Models (*.pt)"));
    if (!f.isEmpty()) open_->OpenRefineModel(f);
  });
  file->addAction(tr("Add refine &stage..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Add refine stage"), {}, tr("Models (*.pt)"));
    if (!f.isEmpty()) open_->AddRefineModel(f);
  });
  file->addAction(tr("Open tra&nslation model..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open translation model"), {}, tr("Models (*.pt)"));
    if (!f.isEmpty()) localizer_controller()->OpenTranslationModel(f);
  });
  file->addAction(tr("Add translation sta&ge..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Add translation stage"), {}, tr("Models (*.pt)"));
    if (!f.isEmpty()) localizer_controller()->AddTranslationModel(f);
  });
  file->addAction(tr("Open &forward model..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open forward model"), {}, tr("Models (*.pt)"));
    if (!f.isEmpty()) localizer_controller()->OpenForwardModels({f});
  });
  file->addAction(tr("No forward stage"), this, [this] {
    localizer_controller()->CloseForwardModels();
    Q_EMIT session_->Log(0, tr("no forward stage: the translation stages end the chain"));
  });
  file->addAction(tr("Open &wide model (far guesses)..."), this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open wide model"), {}, tr("Models (*.pt)"));
    if (!f.isEmpty()) localizer_controller()->OpenWideModel(f);
  });
  recent_menu_ = file->addMenu(tr("Recent"));
  connect(open_, &OpenController::RecentFilesChanged, this, &MainWindow::UpdateRecentMenu);
  UpdateRecentMenu();
  file->addSeparator();
  file->addAction(tr("&Export view as PNG..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export view"), "camloc.png", tr("PNG (*.png)"));
    if (!f.isEmpty()) SaveScreenshot(f, "all");
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), this, &QWidget::close, QKeySequence::Quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(tr("&Undo annotation edit"), annotation_ctl_, &AnnotationController::Undo, QKeySequence::Undo);
  edit->addAction(tr("&Redo annotation edit"), annotation_ctl_, &AnnotationController::Redo, QKeySequence::Redo);
  edit->addAction(tr("&Suggest failure frames"), annotation_ctl_, [this] { annotation_ctl_->Suggest(); });

  QMenu* view = menuBar()->addMenu(tr("&View"));
  auto* color_group = new QActionGroup(this);
  const char* modes[] = {"Colour by &height", "Colour by &intensity", "Colour by &distance to camera"};
  for (int i = 0; i < 3; ++i) {
    QAction* a = view->addAction(tr(modes[i]));
    a->setCheckable(true);
    a->setChecked(i == 0);
    color_group->addAction(a);
    connect(a, &QAction::triggered, this,
            [this, i] { map_view_->SetColorMode(static_cast<widgets::MapView::ColorMode>(i)); });
  }
  view->addSeparator();
  QMenu* size = view->addMenu(tr("Point size"));
  for (int s : {1, 2, 3, 5}) size->addAction(QString::number(s), this, [this, s] { map_view_->SetPointSize(s); });
  QAction* ceiling = view->addAction(tr("Hide the &ceiling"));
  ceiling->setCheckable(true);
  ceiling->setChecked(true);
  ceiling->setToolTip(tr("Hide map points in the top 30 % of the map's height range"));
  map_view_->SetHeightClip(0.7);
  connect(ceiling, &QAction::toggled, this, [this](bool on) { map_view_->SetHeightClip(on ? 0.7 : 1.0); });
  QAction* grid = view->addAction(tr("&Grid"));
  grid->setCheckable(true);
  connect(grid, &QAction::toggled, this, [this](bool on) { map_view_->SetGridVisible(on); map_view_->Render(); });
  QAction* axes = view->addAction(tr("&Axes"));
  axes->setCheckable(true);
  axes->setChecked(true);
  connect(axes, &QAction::toggled, this, [this](bool on) { map_view_->SetAxesVisible(on); map_view_->Render(); });
  QAction* follow = view->addAction(tr("&Follow the camera"));
  follow->setCheckable(true);
  connect(follow, &QAction::toggled, this, [this](bool on) {
    map_view_->SetFollowCamera(on);
    if (on) if (auto gt = session_->GroundTruth(session_->frame())) map_view_->LookFrom(*gt);
    map_view_->Render();
  });
  view->addAction(tr("&Reset view"), this, [this] { map_view_->ResetView(); }, QKeySequence(Qt::Key_R));

  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  tools->addAction(tr("&Calibration debugger..."), this, [this] { CalibrationWindow::OpenWithDialogs(jobs_, this); });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Keys"), this, [this] {
    QMessageBox::information(this, tr("Keys"),
                             tr("Space: play / pause\nLeft / Right: previous / next frame\n"
                                "R: reset the 3-D view\nCtrl+O: open\n\nAnnotations:\n"
                                "1-9: toggle the first nine tags of the current frame\nM: bookmark\n"
                                "A / D / S: accept / dismiss / skip the suggestion under review\n"
                                "Ctrl+Z / Ctrl+Shift+Z: undo / redo\n\nPicking:\n"
                                "double-click a map point in 3-D: pick it (A, then B: their distance)\n"
                                "hover over an image: the map point drawn there is marked in 3-D\n"
                                "Esc: clear the picks"));
  });
}

void MainWindow::UpdateRecentMenu() {
  recent_menu_->clear();
  for (const QString& f : open_->RecentFiles()) recent_menu_->addAction(f, this, [this, f] { open_->Open(f); });
  recent_menu_->setEnabled(!recent_menu_->isEmpty());
}

void MainWindow::AppendLog(int level, const QString& message) {
  static const char* names[] = {"info", "warning", "error"};
  const QString line = QStringLiteral("%1 [%2] %3")
                           .arg(QDateTime::currentDateTime().toString("HH:mm:ss"), names[std::clamp(level, 0, 2)], message);
  log_->appendPlainText(line);
  if (level >= 2) statusBar()->showMessage(message, 8000);
}

void MainWindow::UpdateStatus() {
  QString files;
  if (!session_->map_path().isEmpty())
    files += tr("map: %1 (%2 pts)").arg(QFileInfo(session_->map_path()).fileName()).arg(session_->map() ? session_->map()->size() : 0);
  if (auto seq = session_->sequence()) files += tr("   sequence: %1 (%2 frames)").arg(QString::fromStdString(seq->name)).arg(seq->size());
  status_files_->setText(files.isEmpty() ? tr("nothing open: File > Open, or drop a folder here") : files);
  QString frame;
  if (session_->frame_count() > 0) {
    frame = tr("frame %1/%2").arg(session_->frame()).arg(session_->frame_count());
    if (auto gt = session_->GroundTruth(session_->frame())) {
      const auto& t = gt->translation();
      const Eigen::Vector3d rpy = RollPitchYawFromQuaternion(gt->rotation()) * (180.0 / M_PI);
      frame += tr("   gt x %1 y %2 z %3 m, r %4 p %5 y %6 deg")
                   .arg(t.x(), 0, 'f', 2).arg(t.y(), 0, 'f', 2).arg(t.z(), 0, 'f', 2)
                   .arg(rpy[0], 0, 'f', 1).arg(rpy[1], 0, 'f', 1).arg(rpy[2], 0, 'f', 1);
    }
  }
  status_frame_->setText(frame);
}

bool MainWindow::UseFarChain(const std::string& name) {
  // Its refine stages all take the same number of iterations; the dock has one box for them.
  const auto far = localize::BundledChainNamed(name);
  if (!far.ok() || !far->far_chain.empty() || far->refine_iterations.empty()) return false;  // not a far chain
  localizer_panel_->SetWideSettings(far->candidates, far->refine_iterations.front());
  return true;
}

bool MainWindow::SaveScreenshot(const QString& path, const QString& pane) {
  QImage img;
  if (pane == "all") {
    img = grab().toImage();
    // The GL view is captured separately and painted over its place.
    const QImage map = map_view_->Grab();
    if (!map.isNull()) {
      QPainter p(&img);
      const QPoint at = map_view_->mapTo(this, QPoint(0, 0));
      p.drawImage(QRect(at, map_view_->size()), map);
    }
  } else if (pane == "rgb") {
    img = rgb_->grab().toImage();
  } else if (pane == "depth") {
    img = depth_->grab().toImage();
  } else if (pane == "overlay") {
    img = overlay_->grab().toImage();
  } else if (pane == "map") {
    img = map_view_->Grab();
  } else {
    AppendLog(2, tr("unknown pane '%1' (all, rgb, depth, overlay, map)").arg(pane));
    return false;
  }
  if (img.isNull() || !img.save(path)) {
    AppendLog(2, tr("could not write screenshot %1").arg(path));
    return false;
  }
  AppendLog(0, tr("screenshot written to %1").arg(path));
  return true;
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  if (e->mimeData()->hasUrls()) e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
  for (const QUrl& url : e->mimeData()->urls())
    if (url.isLocalFile()) open_->Open(url.toLocalFile());
}

void MainWindow::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_Space: timeline_ctl_->TogglePlay(); return;
    case Qt::Key_Left: timeline_ctl_->Step(-1); return;
    case Qt::Key_Right: timeline_ctl_->Step(1); return;
    case Qt::Key_Escape: pick_ctl_->ClearPicks(); return;
    default: QMainWindow::keyPressEvent(e);
  }
}

void MainWindow::closeEvent(QCloseEvent* e) {
  jobs_->CancelAll();
  jobs_->WaitForIdle(5000);
  e->accept();
}

}  // namespace camloc::app
