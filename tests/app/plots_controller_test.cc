// The error plots' per-iteration chart with a real Session and PlotsController: the current
// frame's "initial guess" and "iteration <k>" poses against its ground truth, cleared when the
// frame changes, empty without ground truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <QApplication>
#include <QTest>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <cmath>
#include <memory>

#include "app/controllers/plots_controller.h"
#include "app/session.h"
#include "widgets/error_plots.h"

namespace camloc::app {
namespace {

using widgets::ErrorPlots;

// Ground truth of frame i: at (i, 0, 0), identity rotation.
std::shared_ptr<SequenceData> Sequence(bool with_gt) {
  auto seq = std::make_shared<SequenceData>();
  seq->dir = "/nonexistent";
  seq->name = "T0_J0_K0";
  for (int i = 0; i < 5; ++i) {
    if (with_gt) seq->gt.Add(i * 0.1, Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i, 0, 0)));
    seq->image_paths.push_back("/nonexistent/" + std::to_string(i) + ".png");
  }
  return seq;
}

Pose Off(int frame, double metres, double deg) {
  return Pose(Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitY())),
              Eigen::Vector3d(frame, metres, 0));
}

// A Session, the plots and their controller; a guess and two iterations of frame `frame`
// 0.5, 0.2 and 0.05 m and 4, 1 and 0.5 degrees off.
class PlotsControllerTest : public ::testing::Test {
 protected:
  PlotsControllerTest() : controller_(&session_, &plots_) {}
  void ThreePoses(int frame) {
    session_.SetFramePose("initial guess", Off(frame, 0.5, 4));
    session_.SetFramePose("iteration 1", Off(frame, 0.2, 1));
    session_.SetFramePose("iteration 2", Off(frame, 0.05, 0.5));
  }
  Session session_;
  ErrorPlots plots_;
  PlotsController controller_;
};

TEST_F(PlotsControllerTest, IterationsOfTheCurrentFrameAgainstItsGroundTruth) {
  Session& session = session_;
  ErrorPlots& plots = plots_;
  session.SetSequence(Sequence(true));
  session.SetFrame(2);
  EXPECT_TRUE(plots.iteration_values(0).empty());

  session.SetFramePose("ground truth", *session.GroundTruth(2));  // not an iteration
  ThreePoses(2);
  session.SetFramePose("candidate 0", Off(2, 3, 9));  // not an iteration either
  const std::vector<double> trans = plots.iteration_values(0), rot = plots.iteration_values(1);
  ASSERT_EQ(trans.size(), 3u);
  ASSERT_EQ(rot.size(), 3u);
  EXPECT_NEAR(trans[0], 0.5, 1e-9);
  EXPECT_NEAR(trans[1], 0.2, 1e-9);
  EXPECT_NEAR(trans[2], 0.05, 1e-9);
  EXPECT_NEAR(rot[0], 4, 1e-6);
  EXPECT_NEAR(rot[2], 0.5, 1e-6);
  // No sequence run is plotted, so the iterations' tab comes to the front.
  EXPECT_EQ(plots.current_chart(), ErrorPlots::kIterations);

  // Another frame: its poses are reset, and so is the chart.
  session.SetFrame(3);
  EXPECT_TRUE(plots.iteration_values(0).empty());
  // A sequence run's series stay where they were (ClearAll leaves the iterations alone).
  session.SetFramePose("initial guess", Off(3, 0.3, 2));
  Estimate est;
  est.name = "run";
  for (int i = 0; i < 5; ++i) est.world_from_camera.push_back(Off(i, 0.1, 0));
  session.SetEstimate(est);
  EXPECT_EQ(plots.series_count(ErrorPlots::kTranslation), 1);
  ASSERT_EQ(plots.iteration_values(0).size(), 1u);
  EXPECT_NEAR(plots.iteration_values(0)[0], 0.3, 1e-9);
}

// Clicking a point of the iterations tab names its iteration (the main window then selects it
// in the localizer's table).
TEST_F(PlotsControllerTest, ClickingAnIterationsPointNamesIt) {
  ErrorPlots& plots = plots_;
  session_.SetSequence(Sequence(true));
  ThreePoses(0);
  plots.resize(400, 300);
  plots.show();
  plots.ShowChart(ErrorPlots::kIterations);
  QApplication::processEvents();
  int clicked = -1;
  QObject::connect(&plots, &ErrorPlots::IterationClicked, [&clicked](int k) { clicked = k; });
  auto* view = plots.chart_view(ErrorPlots::kIterations);
  auto* series = view->chart()->series().at(0);  // E_trans, drawn in cm
  const QPoint at = view->mapFromScene(view->chart()->mapToPosition(QPointF(1, 20), series));
  QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, at);
  EXPECT_EQ(clicked, 1);
}

TEST_F(PlotsControllerTest, NoGroundTruthNoIterationErrors) {
  session_.SetSequence(Sequence(false));
  ThreePoses(0);
  EXPECT_TRUE(plots_.iteration_values(0).empty());
  EXPECT_EQ(plots_.series_count(ErrorPlots::kIterations), 0);
}

}  // namespace
}  // namespace camloc::app

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
