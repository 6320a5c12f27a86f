// The main window's views on a small generated data set (under Xvfb): picking and
// hovering in 3-D and in the images, the annotations dock, the error plots, and a bad file
// that leaves the window usable. (The localizer's stages: gui_smoke_test.cc.)
#include <gtest/gtest.h>

#include <QApplication>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QTest>
#include <QUrl>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "app/controllers/annotation_controller.h"
#include "app/controllers/frame_view_controller.h"
#include "app/controllers/open_controller.h"
#include "app/controllers/pick_controller.h"
#include "app/job_runner.h"
#include "app/main_window.h"
#include "app/picking.h"
#include "app/session.h"
#include "tests/app/gui_smoke_data.h"
#include "tests/app/main_window_harness.h"
#include "tests/testing/testing.h"
#include "widgets/annotation_panel.h"
#include "widgets/error_plots.h"
#include "widgets/image_pane.h"
#include "widgets/map_view.h"
#include "widgets/view_options.h"

namespace fs = std::filesystem;

namespace camloc::app {
namespace {

using smoke::MakeDataset;

class GuiViewsTest : public smoke::MainWindowTest {};

TEST_F(GuiViewsTest, PickingHoverAnnotationsAndErrorPlots) {
  const std::string root = MakeDataset();
  window.open_controller()->Open(QString::fromStdString(root));
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  ASSERT_TRUE(session.map());
  ASSERT_TRUE(session.sequence());
  window.frame_view()->Refresh();
  ASSERT_TRUE(jobs.WaitForIdle(60000));

  // Picking: the map point picked in 3-D is marked in the image panes where it projects,
  // seen from the ground truth.
  window.view_options()->SelectPose("ground truth");
  ASSERT_TRUE(jobs.WaitForIdle(30000));
  PickController* pick = window.pick_controller();
  auto nearest = [&](const Eigen::Vector3d& q) {
    int64_t best = -1;
    double bd = 1e9;
    for (size_t i = 0; i < session.map()->size(); ++i) {
      const double d = (session.map()->xyz[i].cast<double>() - q).norm();
      if (d < bd) bd = d, best = static_cast<int64_t>(i);
    }
    return best;
  };
  const int64_t ia = nearest({20, 6, 1.5}), ib = nearest({20, 9, 1.5});
  pick->PickMapPoint(ia);
  ASSERT_EQ(window.rgb_pane()->markers().size(), 1u);
  EXPECT_TRUE(window.map_view()->Has("pick/a"));
  {
    ASSERT_TRUE(pick->ViewedPose().has_value());
    PickedPoint expected;
    expected.world = session.map()->xyz[ia].cast<double>();
    ProjectPick(session.sequence()->calib.camera, *pick->ViewedPose(), &expected);
    ASSERT_TRUE(expected.pixel.has_value());
    const QPointF at = window.rgb_pane()->markers()[0].xy;
    EXPECT_NEAR(at.x(), expected.pixel->x(), 1e-6);
    EXPECT_NEAR(at.y(), expected.pixel->y(), 1e-6);
  }
  pick->PickMapPoint(ib);
  ASSERT_TRUE(pick->measurement().distance_m().has_value());
  EXPECT_NEAR(*pick->measurement().distance_m(),
              (session.map()->xyz[ia] - session.map()->xyz[ib]).cast<double>().norm(), 1e-9);
  EXPECT_NE(pick->info().indexOf("A-B"), -1) << pick->info().toStdString();
  // Hovering over the image centre finds the wall 16 m ahead and marks it in 3-D.
  pick->HoverPixel(80, 60);
  ASSERT_TRUE(pick->hovered().has_value());
  EXPECT_NEAR(pick->hovered()->world.x(), 20.0, 0.3);
  EXPECT_TRUE(window.map_view()->Has("pick/hover"));
  pick->HoverPixel(-1, -1);
  EXPECT_FALSE(window.map_view()->Has("pick/hover"));
  // Hover looks up the frame view's own rendering (made off the GUI thread): on a new frame
  // a hover finds nothing until that rendering arrives, and is answered then.
  {
    const int before = window.frame_view()->renders_done();
    session.SetFrame(session.frame() == 0 ? 1 : 0);
    pick->HoverPixel(80, 60);
    EXPECT_FALSE(pick->hovered().has_value());
    ASSERT_TRUE(jobs.WaitForIdle(30000));
    EXPECT_GT(window.frame_view()->renders_done(), before);
    ASSERT_TRUE(pick->hovered().has_value());
    EXPECT_NEAR(pick->hovered()->world.x(), 20.0, 0.3);
    pick->HoverPixel(-1, -1);
  }
  pick->ClearPicks();
  EXPECT_TRUE(window.rgb_pane()->markers().empty());

  // The annotations dock writes the sidecar beside the open sequence.
  ASSERT_NE(window.annotation_controller()->store(), nullptr);
  Q_EMIT window.annotation_panel()->TagToggled("low texture", true);
  EXPECT_TRUE(fs::exists(session.sequence()->dir + "/annotations.json"));
  EXPECT_TRUE(window.annotation_controller()->store()->set().Get(session.frame()).HasTag("low texture"));

  // The error plots: an estimate appears as a series, and clicking its point of frame 3
  // moves every view to frame 3.
  {
    Estimate est;
    est.name = "test-estimate";
    for (size_t i = 0; i < session.sequence()->gt.size(); ++i)
      est.world_from_camera.push_back(session.sequence()->gt.poses[i] *
                                      Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.05 * (i + 1), 0, 0)));
    session.SetEstimate(est);
    QApplication::processEvents();
    ASSERT_GE(window.plots()->series_count(widgets::ErrorPlots::kTranslation), 1);
    window.plots()->ShowChart(widgets::ErrorPlots::kTranslation);
    QApplication::processEvents();
    auto* view = window.plots()->chart_view(widgets::ErrorPlots::kTranslation);
    QtCharts::QAbstractSeries* series = nullptr;
    for (auto* sr : view->chart()->series())
      if (sr->name() == "test-estimate") series = sr;
    ASSERT_NE(series, nullptr);
    const QPoint at = view->mapFromScene(view->chart()->mapToPosition(QPointF(3, 0.05 * 4), series));
    session.SetFrame(0);
    QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, at);
    EXPECT_EQ(session.frame(), 3);
  }
  EXPECT_TRUE(errors.empty()) << errors.front().toStdString();
  fs::remove_all(root);
}

TEST_F(GuiViewsTest, BadFileIsReportedAndTheWindowStaysUsable) {
  const fs::path dir = testing::MakeTempDir("camloc-gui-bad");
  const std::string bad = (dir / "broken.pcd").string();
  FILE* f = std::fopen(bad.c_str(), "w");
  std::fputs("this is not a pcd file\n", f);
  std::fclose(f);
  int failures = 0;
  QString failure;
  QObject::connect(&jobs, &JobRunner::JobFinished, [&](int, const QString&, bool ok, const QString& msg) {
    if (!ok) ++failures, failure = msg;
  });
  window.open_controller()->Open(QString::fromStdString(bad));
  ASSERT_TRUE(jobs.WaitForIdle(30000));
  EXPECT_EQ(failures, 1);
  EXPECT_FALSE(session.map());
  EXPECT_NE(failure.indexOf("broken.pcd"), -1) << failure.toStdString();  // the message names the file
  // Still usable: a good dataset opens afterwards, dropped on the window as from a file
  // manager.
  const std::string root = MakeDataset();
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(QString::fromStdString(root))});
  QDragEnterEvent enter(QPoint(300, 300), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&window, &enter);
  EXPECT_TRUE(enter.isAccepted());
  QDropEvent drop(QPointF(300, 300), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&window, &drop);
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  QApplication::processEvents();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  EXPECT_TRUE(session.map());
  ASSERT_TRUE(session.sequence());
  EXPECT_EQ(session.sequence()->size(), 5u);
  EXPECT_TRUE(errors.empty()) << errors.front().toStdString();
  fs::remove_all(root);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace camloc::app
