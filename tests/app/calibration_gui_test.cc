// The calibration debugger's window on the real KITTI frame 000001 (under Xvfb): open,
// nudge with the keys, undo, blink, sweep, auto-refine with cancel, save, and a rig whose
// image does not fit its calibration.
#include <gtest/gtest.h>

#include <QApplication>
#include <QKeyEvent>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "app/calibration_window.h"
#include "app/controllers/calibration_controller.h"
#include "app/job_runner.h"
#include "core/calib/calib_formats.h"
#include "core/io/image_io.h"
#include "tests/app/kitti_rig.h"
#include "tests/testing/testing.h"
#include "widgets/calibration_panel.h"
#include "widgets/image_pane.h"

namespace fs = std::filesystem;

namespace camloc::app {
namespace {

using testing::RealDataPath;

CalibRigPaths Kitti1() { return KittiRig1(); }

void Key(QWidget* w, int key, Qt::KeyboardModifiers mods = Qt::NoModifier, bool release = false) {
  QKeyEvent e(release ? QEvent::KeyRelease : QEvent::KeyPress, key, mods);
  QApplication::sendEvent(w, &e);
  QApplication::processEvents();
}

struct Fixture {
  JobRunner jobs;
  CalibrationWindow window{&jobs};
  std::vector<QString> errors, infos;
  Fixture() {
    window.show();
    QObject::connect(window.controller(), &CalibrationController::Log, [this](int level, const QString& m) {
      (level >= 2 ? errors : infos).push_back(m);
    });
  }
  CalibrationController* ctl() { return window.controller(); }
};

TEST(CalibrationGui, KeysEditUndoBlinkAndTheViewsFollow) {
  Fixture f;
  f.ctl()->Open(Kitti1());
  ASSERT_TRUE(f.jobs.WaitForIdle(60000));
  ASSERT_TRUE(f.errors.empty()) << f.errors.front().toStdString();
  ASSERT_TRUE(f.ctl()->session().is_open());
  const QImage first = f.window.overlay_pane()->image();
  ASSERT_FALSE(first.isNull());
  EXPECT_EQ(first.width(), 1242);
  EXPECT_EQ(first.height(), 375);
  EXPECT_EQ(f.window.panel()->save_format(), "kitti");  // the format it came in
  EXPECT_NE(f.window.panel()->scores_text().indexOf("NMI"), -1);

  // D: +1 cm in x; Shift+O: +1 deg yaw.
  Key(&f.window, Qt::Key_D);
  Key(&f.window, Qt::Key_O, Qt::ShiftModifier);
  EXPECT_NEAR(f.ctl()->session().correction()[calib::Axis::kX], 0.01, 1e-12);
  EXPECT_NEAR(f.ctl()->session().correction()[calib::Axis::kYaw], 1.0, 1e-9);
  EXPECT_NE(f.window.overlay_pane()->image(), first);
  EXPECT_EQ(f.window.panel()->score_history_points(), 3);

  // Hold B: the original is shown; release: the edit again.
  Key(&f.window, Qt::Key_B);
  EXPECT_TRUE(f.ctl()->session().blinking());
  EXPECT_EQ(f.window.overlay_pane()->image(), first);
  Key(&f.window, Qt::Key_B, Qt::NoModifier, /*release=*/true);
  EXPECT_FALSE(f.ctl()->session().blinking());
  EXPECT_NE(f.window.overlay_pane()->image(), first);

  // Ctrl+Z twice: back where it started, pixel for pixel.
  Key(&f.window, Qt::Key_Z, Qt::ControlModifier);
  Key(&f.window, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_FALSE(f.ctl()->session().editor().modified());
  EXPECT_EQ(f.window.overlay_pane()->image(), first);
  Key(&f.window, Qt::Key_Y, Qt::ControlModifier);
  EXPECT_NEAR(f.ctl()->session().correction()[calib::Axis::kX], 0.01, 1e-12);

  // A sweep draws its curve and says what the landscape looks like.
  f.ctl()->Sweep();
  EXPECT_TRUE(f.ctl()->busy());
  ASSERT_TRUE(f.jobs.WaitForIdle(120000));
  ASSERT_TRUE(f.errors.empty()) << f.errors.front().toStdString();
  EXPECT_EQ(f.window.panel()->sweep_curves(), 1);
  ASSERT_FALSE(f.infos.empty());
  EXPECT_NE(f.infos.back().indexOf("sweep yaw"), -1) << f.infos.back().toStdString();

  // Auto-refine, cancelled at once: the window stays usable and busy ends.
  f.ctl()->AutoRefine();
  EXPECT_TRUE(f.ctl()->busy());
  f.ctl()->Cancel();
  ASSERT_TRUE(f.jobs.WaitForIdle(120000));
  EXPECT_FALSE(f.ctl()->busy());
  EXPECT_TRUE(f.errors.empty());

  // Save in another format.
  const fs::path dir = testing::MakeTempDir("camloc-calib-gui");
  const QString out = QString::fromStdString((dir / "calib.yaml").string());
  ASSERT_TRUE(f.ctl()->SaveTo(out, "yaml"));
  auto back = calib::ReadRigCalibration(out.toStdString());
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_LT(calib::CompareExtrinsics(back->camera_from_lidar(), f.ctl()->session().edited()).rot_deg, 1e-6);
  EXPECT_TRUE(f.window.SaveScreenshot(QString::fromStdString((dir / "shot.png").string())));
  fs::remove_all(dir);
}

TEST(CalibrationGui, AutoRefineReportsTheChange) {
  Fixture f;
  f.ctl()->Open(Kitti1());
  ASSERT_TRUE(f.jobs.WaitForIdle(60000));
  f.ctl()->Nudge(calib::Axis::kPitch, 2, /*coarse=*/true);
  f.ctl()->AutoRefine();
  ASSERT_TRUE(f.jobs.WaitForIdle(300000));
  ASSERT_TRUE(f.errors.empty()) << f.errors.front().toStdString();
  bool reported = false;
  for (const QString& m : f.infos) reported |= m.startsWith("auto-refine:") && m.contains(QString::fromUtf8("Δpitch"));
  EXPECT_TRUE(reported);
  EXPECT_EQ(f.ctl()->session().editor().UndoLabel(), "auto-refine");
  // NMI (the refined score) is no worse than at the start. (On this frame the single-scan
  // NMI peaks a little away from the given calibration, so no claim about where it goes.)
  const auto& h = f.ctl()->session().score_history();
  ASSERT_GE(h.size(), 3u);
  EXPECT_GE(h.back().scores.nmi, h[h.size() - 2].scores.nmi);
  std::printf("[figure] GUI overlay update after auto-refine: %.1f ms\n", f.ctl()->last_update_ms());
}

TEST(CalibrationGui, AnImageOfTheWrongSizeIsReportedAndNothingOpens) {
  const fs::path dir = testing::MakeTempDir("camloc-calib-gui-bad");
  auto img = io::ReadColorImage(RealDataPath("kitti_object/image_2/000001.png"));
  ASSERT_TRUE(img.ok());
  cv::Mat half;
  cv::resize(*img, half, cv::Size(img->cols / 2, img->rows / 2));
  const std::string small = (dir / "small.png").string();
  ASSERT_TRUE(io::WriteImage(small, half).ok());
  Fixture f;
  CalibRigPaths p = Kitti1();
  p.image = small;
  f.ctl()->Open(p);
  ASSERT_TRUE(f.jobs.WaitForIdle(60000));
  ASSERT_FALSE(f.errors.empty());
  EXPECT_NE(f.errors.front().indexOf("small.png"), -1) << f.errors.front().toStdString();
  EXPECT_FALSE(f.ctl()->session().is_open());
  // An unreadable file too; then a good rig still opens.
  f.errors.clear();
  p = Kitti1();
  p.calib = (dir / "missing.txt").string();
  f.ctl()->Open(p);
  ASSERT_TRUE(f.jobs.WaitForIdle(60000));
  ASSERT_FALSE(f.errors.empty());
  EXPECT_NE(f.errors.front().indexOf("missing.txt"), -1) << f.errors.front().toStdString();
  f.errors.clear();
  f.ctl()->Open(Kitti1());
  ASSERT_TRUE(f.jobs.WaitForIdle(60000));
  EXPECT_TRUE(f.errors.empty());
  EXPECT_TRUE(f.ctl()->session().is_open());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace camloc::app

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName("camloc-test");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
