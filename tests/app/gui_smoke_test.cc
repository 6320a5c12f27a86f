// Opens a small dataset in the real main window (under Xvfb), moves the timeline and checks
// that every view updated, then runs the localizer's methods and stages as camloc-cli does.
// (Picking, annotations, the error plots and a bad file: gui_views_test.cc.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <QApplication>
#include "widgets/error_plots.h"
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "app/controllers/frame_view_controller.h"
#include "app/controllers/localizer_controller.h"
#include "widgets/localizer_panel.h"
#include "app/controllers/open_controller.h"
#include "app/controllers/timeline_controller.h"
#include "app/job_runner.h"
#include "app/loaders.h"
#include "app/main_window.h"
#include "app/session.h"
#include "core/io/calibration_io.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"
#include "core/localize/bundled_chain.h"
#include "tests/app/gui_smoke_data.h"
#include "tests/app/main_window_harness.h"
#include "tests/testing/testing.h"
#include "widgets/image_pane.h"
#include "widgets/map_view.h"
#include "widgets/view_options.h"

namespace fs = std::filesystem;

namespace camloc::app {
namespace {

#ifdef CAMLOC_CLI_PATH
using smoke::ExpectCliGives;
#endif
using smoke::ImageStdDev;
using smoke::MakeDataset;

class GuiSmokeTest : public smoke::MainWindowTest {};

TEST_F(GuiSmokeTest, OpensDatasetMovesTimelineAndEveryViewUpdates) {
  const std::string root = MakeDataset();
  // Steps make a Run's iterations one at a time: the same stages and poses, then, past the
  // end, the last stage again.
  const auto expect_steps_give_the_run = [&] {
    warnings.clear();
    window.localizer_controller()->Run();
    ASSERT_TRUE(jobs.WaitForIdle(60000));
    const std::vector<localize::IterationTrace> run = window.localizer_controller()->iterations();
    ASSERT_FALSE(run.empty());
    window.localizer_controller()->Reset();
    for (size_t k = 0; k <= run.size(); ++k) {
      window.localizer_controller()->Step();
      ASSERT_TRUE(jobs.WaitForIdle(60000));
      const auto& its = window.localizer_controller()->iterations();
      ASSERT_EQ(its.size(), k + 1);
      const localize::IterationTrace& want = k < run.size() ? run[k] : run.back();
      EXPECT_EQ(its[k].stage, want.stage) << k;
      if (k == run.size()) break;
      EXPECT_EQ(its[k].candidates.size(), want.candidates.size()) << k;
      EXPECT_LT((its[k].pose_after.translation() - want.pose_after.translation()).norm(), 1e-9) << k;
      EXPECT_LT(its[k].pose_after.rotation().angularDistance(want.pose_after.rotation()), 1e-9) << k;
    }
    EXPECT_TRUE(warnings.empty()) << warnings.front().toStdString();
    ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  };
#ifdef CAMLOC_CLI_PATH
  // resources/models/NAME.
  const auto model = [](const std::string& name) {
    return std::string(CAMLOC_SOURCE_DIR) + "/resources/models/" + name;
  };
  // Run sequence, then camloc-cli localize with `args` into ROOT/OUT/est.tum: the same
  // estimates (ExpectCliGives).
  const auto sequence_gives_cli = [&](const std::string& args, const std::string& out) {
    window.localizer_controller()->RunSequence();
    EXPECT_TRUE(jobs.WaitForIdle(120000));
    if (!errors.empty()) {
      ADD_FAILURE() << errors.front().toStdString();
      return;
    }
    ExpectCliGives(root, args, root + "/" + out + "/est.tum", session.estimates().at("enforcenet").world_from_camera);
  };
#endif
  window.open_controller()->Open(QString::fromStdString(root));
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();

  ASSERT_TRUE(session.map());
  ASSERT_TRUE(session.sequence());
  // The map's Manhattan axes were found when it was loaded (the garage is built along x, y).
  ASSERT_TRUE(session.manhattan_yaw_rad().has_value()) << session.manhattan_error().toStdString();
  EXPECT_LT(std::abs(*session.manhattan_yaw_rad()), 0.3 * M_PI / 180);
  EXPECT_EQ(session.frame_count(), 5);
  // The ceiling is hidden by default: some but not all points are shown.
  EXPECT_GT(window.map_view()->map_points_shown(), 0);
  EXPECT_LT(window.map_view()->map_points_shown(), static_cast<int64_t>(session.map()->size()));
  window.map_view()->SetHeightClip(1.0);
  EXPECT_EQ(window.map_view()->map_points_shown(), static_cast<int64_t>(session.map()->size()));
  EXPECT_TRUE(window.map_view()->Has("trajectory/ground truth"));
  EXPECT_TRUE(window.map_view()->Has("frustum/ground truth"));

  window.frame_view()->Refresh();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  EXPECT_FALSE(window.rgb_pane()->image().isNull());
  EXPECT_FALSE(window.depth_pane()->image().isNull());
  EXPECT_FALSE(window.overlay_pane()->image().isNull());
  EXPECT_GT(ImageStdDev(window.depth_pane()->image()), 5.0);
  const QImage first_rgb = window.rgb_pane()->image();

  // Step the timeline: every view follows.
  const int renders = window.frame_view()->renders_done();
  window.timeline_controller()->Step(2);
  EXPECT_EQ(session.frame(), 2);
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  EXPECT_GT(window.frame_view()->renders_done(), renders);
  EXPECT_NE(window.rgb_pane()->image(), first_rgb);

  // One localizer step (NMI needs no model): an iteration appears in the table, in the
  // frame poses and in the 3-D view, and the depth pane shows it.
  window.localizer_panel()->SetMethod("nmi");
  window.localizer_panel()->SetNmiChannel("depth-edges");
  EXPECT_EQ(window.localizer_panel()->values().nmi_channel, "depth-edges");
  const int before_step = window.frame_view()->renders_done();
  window.localizer_controller()->Step();
  ASSERT_TRUE(jobs.WaitForIdle(120000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  ASSERT_EQ(window.localizer_controller()->iterations().size(), 1u);
  EXPECT_TRUE(session.FramePose("initial guess").has_value());
  EXPECT_TRUE(session.FramePose("iteration 1").has_value());
  EXPECT_EQ(window.localizer_panel()->iteration_rows(), 2);  // initial guess + 1
  EXPECT_TRUE(window.map_view()->Has("frustum/iteration 1"));
  EXPECT_TRUE(window.map_view()->Has("frustum/initial guess"));
  EXPECT_GT(window.frame_view()->renders_done(), before_step);
  // The candidate settings of the learned methods read back as set.
  window.localizer_panel()->SetCandidates(8, "mean");
  EXPECT_EQ(window.localizer_panel()->values().candidates, 8);
  EXPECT_EQ(window.localizer_panel()->values().fusion, "mean");
  // Without a model the learned method says what is missing and nothing breaks.
  window.localizer_panel()->SetMethod("enforcenet");
  window.localizer_controller()->Step();
  ASSERT_TRUE(jobs.WaitForIdle(30000));
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors.back().indexOf("needs a model"), -1) << errors.back().toStdString();
  errors.clear();
  // With the bundled model, a step with 3 candidates and mean fusion moves to the mean of
  // the three corrected poses.
  session.SetModelPath(QString(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet.pt");
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(window.localizer_controller()->model_loaded());
  window.localizer_controller()->Reset();
  window.localizer_controller()->Step();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  ASSERT_EQ(window.localizer_controller()->iterations().size(), 1u);
  {
    const auto& it = window.localizer_controller()->iterations()[0];
    ASSERT_EQ(it.candidates.size(), 8u);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& c : it.candidates) mean += c.corrected.translation() / 8.0;
    EXPECT_LT((it.pose_after.translation() - mean).norm(), 1e-9);
  }
  // The Manhattan stage is on by default, with its wide search ("up to 6°"); off until its
  // own checks below.
  EXPECT_TRUE(window.localizer_panel()->values().manhattan);
  EXPECT_TRUE(window.localizer_panel()->values().manhattan_wider);
  window.localizer_panel()->SetManhattan(false);
  // Run stops after the panel's iteration count (3 by default).
  window.localizer_panel()->SetMaxIterations(1);
  EXPECT_EQ(window.localizer_panel()->values().max_iterations, 1);
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  EXPECT_EQ(window.localizer_controller()->iterations().size(), 1u);
  // Run sequence localizes every frame into an estimate named after the method. A frame
  // whose image cannot be read stops it; the frames before are kept and the log says why.
  window.localizer_controller()->RunSequence();
  ASSERT_TRUE(jobs.WaitForIdle(120000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  ASSERT_EQ(session.estimates().count("enforcenet"), 1u);
  for (const auto& p : session.estimates().at("enforcenet").world_from_camera) EXPECT_TRUE(p.has_value());
  EXPECT_EQ(session.estimates().at("enforcenet").world_from_camera.size(), 5u);
#ifdef CAMLOC_CLI_PATH
  // The GUI's Run sequence gives what camloc-cli localize gives with the same settings and
  // seed (frames several at once, each on one thread, in both), and a Reset's guess is the
  // CLI's gt-noise guess of that frame.
  {
    const Trajectory cli = ExpectCliGives(root, "--model " + model("enforcenet.pt") + " --candidates 8 --fusion mean "
                                          "--iterations 1 --seed 1", root + "/cli/est.tum",
                                          session.estimates().at("enforcenet").world_from_camera);
    ASSERT_EQ(cli.size(), 5u);
    auto cli_init = io::ReadTrajectory(root + "/cli/est.init.txt");
    ASSERT_TRUE(cli_init.ok()) << cli_init.message();
    window.localizer_controller()->Reset();
    ASSERT_TRUE(window.localizer_controller()->initial().has_value());
    const PoseError e = ComputePoseError(*window.localizer_controller()->initial(),
                                         cli_init->poses[static_cast<size_t>(session.frame())]);
    EXPECT_LT(e.trans_m, 1e-9);
    EXPECT_LT(e.rot_deg(), 1e-5);
    // A Run of this frame ends where the CLI's ended (on one thread, as the CLI computes a
    // frame); the views below expect the run's iterations anyway.
    window.localizer_controller()->Run();
    ASSERT_TRUE(jobs.WaitForIdle(60000));
    ASSERT_FALSE(window.localizer_controller()->iterations().empty());
    const PoseError run = ComputePoseError(window.localizer_controller()->iterations().back().pose_after,
                                           cli.poses[static_cast<size_t>(session.frame())]);
    EXPECT_LT(run.trans_m, 1e-9);
    EXPECT_LT(run.rot_deg(), 1e-5);
    // Run sequence from three starts a frame gives camloc-cli localize --starts 3's
    // estimates, and the estimate keeps every frame's start spread.
    window.localizer_panel()->SetStarts(3, 0.3, 3.0);
    sequence_gives_cli("--model " + model("enforcenet.pt") + " --candidates 8 --fusion mean --iterations 1 --seed 1 "
                       "--starts 3 --start-spread 0.3,3", "cli-starts");
    const Estimate& multi = session.estimates().at("enforcenet");
    ASSERT_EQ(multi.start_spread_m.size(), 5u);
    for (double v : multi.start_spread_m) EXPECT_TRUE(std::isfinite(v) && v >= 0) << v;
    EXPECT_EQ(window.plots()->series_count(widgets::ErrorPlots::kSpread), 1);  // plotted too
    // A Run of one frame uses the starts too: it ends on the CLI's multi-start estimate of
    // that frame, and the status says how many starts agreed.
    window.localizer_controller()->Run();
    ASSERT_TRUE(jobs.WaitForIdle(60000));
    ASSERT_FALSE(window.localizer_controller()->iterations().empty());
    const auto& multi_pose = multi.world_from_camera.at(static_cast<size_t>(session.frame()));
    ASSERT_TRUE(multi_pose.has_value());
    const PoseError multi_run = ComputePoseError(window.localizer_controller()->iterations().back().pose_after, *multi_pose);
    EXPECT_LT(multi_run.trans_m, 1e-9);
    EXPECT_LT(multi_run.rot_deg(), 1e-5);
    EXPECT_NE(window.localizer_panel()->status().indexOf("of 3 starts agree"), -1)
        << window.localizer_panel()->status().toStdString();
    // "mean": one more row after the chosen run's, from its end to the mean of the ends
    // that agree with it (within 10 cm of it), as camloc-cli localize --start-fusion mean.
    const auto chosen_run = window.localizer_controller()->iterations();
    window.localizer_panel()->SetStartMean(true);
    window.localizer_controller()->Run();
    ASSERT_TRUE(jobs.WaitForIdle(60000));
    const auto mean_run = window.localizer_controller()->iterations();
    ASSERT_EQ(mean_run.size(), chosen_run.size() + 1);
    EXPECT_EQ(mean_run.back().stage, -1);
    EXPECT_EQ(window.localizer_panel()->iteration_step_text(static_cast<int>(mean_run.size())).section(':', 0, 0),
              "starts mean");
    EXPECT_LT((mean_run.back().pose_before.translation() - chosen_run.back().pose_after.translation()).norm(), 1e-9);
    EXPECT_LT((mean_run.back().pose_after.translation() - chosen_run.back().pose_after.translation()).norm(), 0.1);
    EXPECT_EQ(mean_run.back().candidates.size() > 1,
              (mean_run.back().pose_after.translation() - mean_run.back().pose_before.translation()).norm() > 0);
    window.localizer_panel()->SetStartMean(false);
    window.localizer_panel()->SetStarts(1, 0.25, 2.5);
  }
#endif
  {
    const std::string image3 = session.sequence()->image_paths[3];
    fs::rename(image3, image3 + ".away");
    window.localizer_controller()->RunSequence();
    ASSERT_TRUE(jobs.WaitForIdle(120000));
    fs::rename(image3 + ".away", image3);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors[0].indexOf("localization stopped"), -1) << errors[0].toStdString();
    EXPECT_NE(errors[0].indexOf(QString::fromStdString(image3)), -1) << errors[0].toStdString();
    // The whole estimate of the run before is kept; the stopped run's is added beside it.
    EXPECT_NE(errors[0].indexOf("'enforcenet' is kept"), -1) << errors[0].toStdString();
    for (const auto& p : session.estimates().at("enforcenet").world_from_camera) EXPECT_TRUE(p.has_value());
    ASSERT_EQ(session.estimates().count("enforcenet (stopped)"), 1u);
    // Frames run several at once, so frame 4 may have been under way when frame 3 failed.
    const auto& kept = session.estimates().at("enforcenet (stopped)").world_from_camera;
    ASSERT_EQ(kept.size(), 5u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(kept[static_cast<size_t>(i)].has_value(), i < 3) << i;
    const int kept_count = 3 + (kept[4].has_value() ? 1 : 0);
    // Save trajectory writes the estimate asked for, not another one.
    ASSERT_TRUE(window.localizer_controller()->SaveEstimate("enforcenet (stopped)",
                                                            QString::fromStdString(root + "/stopped.tum")));
    auto saved = io::ReadTrajectory(root + "/stopped.tum");
    ASSERT_TRUE(saved.ok()) << saved.message();
    ASSERT_EQ(saved->size(), static_cast<size_t>(kept_count));
    EXPECT_LT((saved->poses[0].translation() - kept[0]->translation()).norm(), 1e-9);
    EXPECT_FALSE(window.localizer_controller()->SaveEstimate("no such estimate", QString::fromStdString(root + "/x.tum")));
    ASSERT_EQ(errors.size(), 2u);
    EXPECT_NE(errors[1].indexOf("no estimate 'no such estimate'"), -1) << errors[1].toStdString();
    EXPECT_NE(errors[0].indexOf(QStringLiteral("%1 of 5 frames").arg(kept_count)), -1) << errors[0].toStdString();
    errors.clear();
  }
  // A refine model (here the same file) chains its iterations after the first model's;
  // a Step past the first model's iterations is a refine step; 0 refine iterations: off.
  ASSERT_FALSE(window.localizer_controller()->refine_model_loaded());
  window.open_controller()->OpenRefineModel(QString(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet.pt");
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(window.localizer_controller()->refine_model_loaded());
  window.localizer_panel()->SetRefineIterations(2);
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  {
    const auto& its = window.localizer_controller()->iterations();
    ASSERT_GE(its.size(), 2u);
    ASSERT_LE(its.size(), 3u);
    EXPECT_EQ(its.front().stage, 0);
    EXPECT_EQ(its.front().candidates.size(), 8u);
    EXPECT_EQ(its.back().stage, 1);
    EXPECT_EQ(its.back().candidates.size(), 1u);  // plain regression
    EXPECT_EQ(its[1].pose_before.translation(), its[0].pose_after.translation());
  }
  const size_t after_run = window.localizer_controller()->iterations().size();
  window.localizer_controller()->Step();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_EQ(window.localizer_controller()->iterations().size(), after_run + 1);
  EXPECT_EQ(window.localizer_controller()->iterations().back().stage, 1);
  EXPECT_EQ(window.localizer_panel()->iteration_rows(), static_cast<int>(after_run) + 2);
  window.localizer_panel()->SetRefineIterations(0);
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  EXPECT_EQ(window.localizer_controller()->iterations().size(), 1u);
  // A missing refine model is reported and the loaded one kept.
  window.open_controller()->OpenRefineModel("/nonexistent/refine.pt");
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors.back().indexOf("does not exist"), -1) << errors.back().toStdString();
  EXPECT_TRUE(window.localizer_controller()->refine_model_loaded());
  errors.clear();
  // A second refine stage (File > Add refine stage): Run chains both, one iteration each;
  // Steps past the first model's go into the first refine stage, then the second.
  const model::PoseNet* first_refine = window.localizer_controller()->refine_net(0);
  window.open_controller()->AddRefineModel(QString(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet.pt");
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_EQ(window.localizer_controller()->refine_stage_count(), 2);
  EXPECT_EQ(window.localizer_controller()->refine_net(0), first_refine);  // reused, not read again
  window.localizer_panel()->SetRefineIterations(1);
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  {
    const auto& its = window.localizer_controller()->iterations();
    ASSERT_EQ(its.size(), 3u);  // 1 + 1 + 1
    EXPECT_EQ(its[0].stage, 0);
    EXPECT_EQ(its[1].stage, 1);
    EXPECT_EQ(its[2].stage, 2);
    EXPECT_EQ(its[2].pose_before.translation(), its[1].pose_after.translation());
  }
  // Steps through the stages, three first-stage iterations of eight candidates each, are
  // the Run's iterations (they drew other candidates, so a Step was not a Run).
  window.localizer_panel()->SetMaxIterations(3);
  window.localizer_panel()->SetCandidates(8, "best");
  expect_steps_give_the_run();
  {
    // A setting changed inside a stage: the step is the new settings' and the log says so.
    warnings.clear();
    window.localizer_controller()->Reset();
    window.localizer_controller()->Step();
    ASSERT_TRUE(jobs.WaitForIdle(60000));
    window.localizer_panel()->SetCandidates(8, "mean");
    window.localizer_controller()->Step();
    ASSERT_TRUE(jobs.WaitForIdle(60000));
    ASSERT_EQ(window.localizer_controller()->iterations().size(), 2u);
    EXPECT_EQ(window.localizer_controller()->iterations()[1].stage, 0);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].indexOf("current settings"), -1) << warnings[0].toStdString();
    warnings.clear();
  }
  window.localizer_panel()->SetCandidates(8, "mean");
  window.localizer_panel()->SetMaxIterations(1);
  expect_steps_give_the_run();
  // The Manhattan stage runs last: its levels after the learned iterations (two with "up
  // to 6°" unticked, the narrow search alone), turning the estimate and keeping its
  // position; Steps past the learned ones run its levels.
  window.localizer_panel()->SetManhattan(true);
  window.localizer_panel()->SetManhattanWider(false);
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  {
    const auto& its = window.localizer_controller()->iterations();
    ASSERT_EQ(its.size(), 5u);  // 1 + 1 + 1 + two levels
    EXPECT_EQ(its[3].stage, 3);
    EXPECT_EQ(its[4].stage, 3);
    EXPECT_EQ(its[3].pose_before.translation(), its[2].pose_after.translation());
    EXPECT_EQ(its[4].pose_after.translation(), its[2].pose_after.translation());
    EXPECT_EQ(window.localizer_panel()->iteration_rows(), 6);
  }
  expect_steps_give_the_run();
  // A translation model: one more stage after the Manhattan stage, which moves the estimate
  // and keeps the Manhattan stage's rotation; a Step past the Manhattan levels runs it.
  ASSERT_FALSE(window.localizer_controller()->translation_model_loaded());
  window.localizer_controller()->OpenTranslationModel(QString(CAMLOC_SOURCE_DIR) +
                                                      "/resources/models/enforcenet-translate320.pt");
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(window.localizer_controller()->translation_model_loaded());
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  {
    const auto& its = window.localizer_controller()->iterations();
    ASSERT_EQ(its.size(), 6u);
    // After a Run the last iteration's row is selected (row 0 is the guess).
    EXPECT_EQ(window.localizer_panel()->selected_row(), 6);
    EXPECT_EQ(its[5].stage, 4);
    EXPECT_EQ(its[5].candidates.size(), 1u);
    EXPECT_LT(its[5].pose_after.rotation().angularDistance(its[4].pose_after.rotation()), 1e-9);
    EXPECT_GT((its[5].pose_after.translation() - its[4].pose_after.translation()).norm(), 0.0);
  }
  // Each row is named by the stage that made it, as it was when it ran: turning the refine
  // stages off before the next Step renames none of the rows before it.
  const auto row_stage = [&](int row) { return window.localizer_panel()->iteration_step_text(row).section(':', 0, 0); };
  EXPECT_EQ(row_stage(2), "refine");
  EXPECT_EQ(row_stage(3), "refine 2");
  EXPECT_EQ(row_stage(4), "manhattan");
  EXPECT_EQ(row_stage(5), "manhattan");
  EXPECT_EQ(row_stage(6), "translation");
  window.localizer_panel()->SetRefineIterations(0);
  window.localizer_controller()->Step();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_EQ(window.localizer_panel()->iteration_rows(), 8);
  EXPECT_EQ(row_stage(2), "refine");
  EXPECT_EQ(row_stage(3), "refine 2");
  EXPECT_EQ(row_stage(7), "translation");
  window.localizer_panel()->SetRefineIterations(1);
  expect_steps_give_the_run();
  window.localizer_panel()->SetManhattanWider(true);  // the default again from here on
  // Far guesses: with "wide stage first" checked the wide model takes the model's place,
  // with the far-guess chain's settings (1 candidate, 3 refine iterations; the translation
  // stages as they are: here the bundled three), and its rows are named; unchecked, the
  // earlier settings come back.
  ASSERT_FALSE(window.localizer_controller()->wide_model_loaded());
  const QString models = QString(CAMLOC_SOURCE_DIR) + "/resources/models/";
  window.localizer_controller()->OpenWideModel(models + "enforcenet-wide.pt");
  // The bundled translation stages as the GUI opens them without --model: the finer one and
  // the 480x360 one three times each (each file read once, shared by its three stages).
  QStringList bundled;
  std::string bundled_cli;  // the same as camloc-cli localize options
  const localize::BundledChain chain = *localize::BundledChainNamed("default");
  for (const std::string& name : chain.translation) {
    bundled << QString(CAMLOC_SOURCE_DIR) + "/resources/" + QString::fromStdString(name);
    bundled_cli += " --translation-model " + bundled.back().toStdString();
  }
  window.localizer_controller()->OpenTranslationModels(bundled);
  // And the bundled forward stage after them.
  const QString forward = QString(CAMLOC_SOURCE_DIR) + "/resources/" + QString::fromStdString(chain.forward.front());
  bundled_cli += " --forward-model " + forward.toStdString();
  window.localizer_controller()->OpenForwardModels({forward});
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(window.localizer_controller()->wide_model_loaded());
  ASSERT_EQ(window.localizer_controller()->translation_model_count(), 8);
  ASSERT_EQ(window.localizer_controller()->forward_model_count(), 1);
  // The dock names it.
  EXPECT_EQ(window.localizer_panel()->forward_model_text(), "enforcenet-forward640.pt");
  EXPECT_EQ(window.localizer_controller()->translation_network_count(), 4);
  // The log names each stage's file and the input size it runs at.
  const auto logged = [&](const QString& text) {
    return std::any_of(infos.begin(), infos.end(), [&](const QString& m) { return m.contains(text); });
  };
  EXPECT_TRUE(logged("enforcenet-translate480.pt: enforcenet, 687079 parameters, input 480x360"));
  EXPECT_TRUE(logged("enforcenet-translate320-finer.pt: enforcenet, 687079 parameters, input 320x240"));
  EXPECT_TRUE(logged("forward model " + forward + ": enforcenet, 687079 parameters, input 640x480"));
  window.localizer_panel()->SetMaxIterations(2);
  // "wide stage first" takes its settings from a far chain alone (main() names the opened
  // chain's: side-far beside --chain side).
  {
    auto* panel = window.localizer_panel();
    panel->SetWideSettings(7, 5);
    EXPECT_FALSE(window.UseFarChain("default"));  // a near chain
    EXPECT_FALSE(window.UseFarChain("nope"));
    panel->SetWide(true);
    EXPECT_EQ(panel->values().candidates, 7);
    EXPECT_EQ(panel->values().refine_iterations, 5);
    panel->SetWide(false);
    panel->SetWideSettings(7, 5);
    EXPECT_TRUE(window.UseFarChain("side-far"));
    panel->SetWide(true);
    const localize::BundledChain side_far = *localize::BundledChainNamed("side-far");
    EXPECT_EQ(panel->values().candidates, side_far.candidates);
    EXPECT_EQ(panel->values().refine_iterations, side_far.refine_iterations.front());
    panel->SetWide(false);
    panel->SetWideSettings(7, 5);
    EXPECT_TRUE(window.UseFarChain("far"));
  }
  window.localizer_panel()->SetWide(true);
  // What the bundled far chain runs (camloc-cli localize --chain far).
  const localize::BundledChain far = *localize::BundledChainNamed("far");
  EXPECT_EQ(window.localizer_panel()->values().candidates, far.candidates);
  EXPECT_EQ(window.localizer_panel()->values().refine_iterations, far.refine_iterations.front());
  EXPECT_EQ(far.candidates, 1);
  EXPECT_EQ(far.refine_iterations, std::vector<int>({3, 3}));
  EXPECT_EQ(window.localizer_panel()->values().translation_iterations, 8);
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_TRUE(errors.empty()) << errors.front().toStdString();
  {
    const auto& its = window.localizer_controller()->iterations();
    ASSERT_GE(its.size(), 7u);
    EXPECT_EQ(its.front().stage, 0);
    EXPECT_EQ(its.front().candidates.size(), 1u);
    EXPECT_EQ(row_stage(1), "wide");
    EXPECT_EQ(its.back().stage, 12);  // wide, refine, refine 2, manhattan, translation to 8, forward
    EXPECT_EQ(row_stage(static_cast<int>(its.size())), "forward");
    EXPECT_EQ(row_stage(static_cast<int>(its.size()) - 1), "translation 8");
    // The forward stage moves the camera along its optical axis alone.
    const Eigen::Vector3d moved = its.back().pose_before.rotation().conjugate() *
                                  (its.back().pose_after.translation() - its.back().pose_before.translation());
    EXPECT_GT(std::abs(moved.z()), 0.0);
    EXPECT_LT(moved.head<2>().norm(), 1e-9);
    for (size_t k = 1; k < its.size(); ++k) {
      EXPECT_GE(its[k].stage, its[k - 1].stage);
      EXPECT_EQ(its[k].pose_before.translation(), its[k - 1].pose_after.translation());
    }
  }
  // "vertical too": the forward stage applies its prediction's vertical part as well, and
  // still no sideways part (camloc-cli localize --forward-vertical).
  window.localizer_panel()->SetForwardVertical(true);
  EXPECT_TRUE(window.localizer_panel()->values().forward_vertical);
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  {
    const auto& last = window.localizer_controller()->iterations().back();
    EXPECT_EQ(last.stage, 12);
    ASSERT_EQ(last.candidates.size(), 1u);
    const Eigen::Vector3d moved =
        last.pose_before.rotation().conjugate() * (last.pose_after.translation() - last.pose_before.translation());
    const Eigen::Vector3d predicted = last.candidates[0].delta.translation();
    EXPECT_LT(std::abs(moved.x()), 1e-9);
    EXPECT_GT(std::abs(moved.y()), 0.0);
    EXPECT_NEAR(moved.y(), predicted.y(), 1e-9);
    EXPECT_NEAR(moved.z(), predicted.z(), 1e-9);
  }
  window.localizer_panel()->SetForwardVertical(false);
  expect_steps_give_the_run();
#ifdef CAMLOC_CLI_PATH
  // Run sequence with the whole chain gives what camloc-cli localize gives for the same
  // chain (the far-guess chain's shape, with the test's refine stages).
  sequence_gives_cli("--model " + model("enforcenet-wide.pt") + " --candidates 1 --fusion mean --iterations 2 " +
                         "--refine-model " + model("enforcenet.pt") + " --refine-model " + model("enforcenet.pt") +
                         " --refine-iterations 3 3 --refine-candidates 1 1 --manhattan" + bundled_cli + " --seed 1",
                     "cli-wide");
#endif
  window.localizer_panel()->SetWide(false);
  window.localizer_controller()->CloseForwardModels();
  EXPECT_EQ(window.localizer_controller()->forward_model_count(), 0);
  EXPECT_EQ(window.localizer_panel()->forward_model_text(), "no forward model");
  EXPECT_EQ(window.localizer_panel()->values().candidates, 8);
  EXPECT_EQ(window.localizer_panel()->values().refine_iterations, 1);
  EXPECT_EQ(window.localizer_panel()->values().translation_iterations, 8);
  // More translation models than the count box held (12): it grows to hold them all.
  window.localizer_controller()->OpenTranslationModels(QVector<QString>(13, bundled.back()).toList());
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_EQ(window.localizer_controller()->translation_model_count(), 13);
  EXPECT_EQ(window.localizer_panel()->values().translation_iterations, 13);
  window.localizer_controller()->OpenTranslationModel(models + "enforcenet-translate320.pt");
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  EXPECT_EQ(window.localizer_panel()->values().translation_iterations, 1);
  window.localizer_panel()->SetMaxIterations(1);
  // File > Add translation stage: a second translation model after the first, the count
  // set to both; Run, Steps and Run sequence run them in order, as camloc-cli localize given
  // --translation-model twice does.
  window.localizer_controller()->AddTranslationModel(models + "enforcenet-translate320-fine.pt");
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_EQ(window.localizer_controller()->translation_model_count(), 2);
  EXPECT_EQ(window.localizer_panel()->values().translation_iterations, 2);
  expect_steps_give_the_run();
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  {
    const auto& its = window.localizer_controller()->iterations();
    ASSERT_GE(its.size(), 2u);
    EXPECT_EQ(its[its.size() - 2].stage + 1, its.back().stage);
    EXPECT_EQ(row_stage(static_cast<int>(its.size())), "translation 2");
  }
#ifdef CAMLOC_CLI_PATH
  // The chain open now, as camloc-cli localize options.
  const std::string two_translation_stages =
      "--model " + model("enforcenet.pt") + " --candidates 8 --fusion mean --iterations 1 " + "--refine-model " +
      model("enforcenet.pt") + " --refine-model " + model("enforcenet.pt") + " --refine-iterations 1 --manhattan" +
      " --translation-model " + model("enforcenet-translate320.pt") + " --translation-model " +
      model("enforcenet-translate320-fine.pt") + " --seed 1";
  sequence_gives_cli(two_translation_stages, "cli-two");
#endif
  // "up to 6°" (ticked, the default): the Manhattan stage's three levels, each with its
  // start, the wide and the narrow search's ends; Steps give the Run, and "cli-two" above
  // showed that Run sequence gives camloc-cli localize's defaults (limit 6, sigma 4 2 0.5).
  // Unticked, Run sequence gives --manhattan-max-correction 1.5 --manhattan-sigma 2 0.5.
  window.localizer_controller()->Run();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  {
    const auto& its = window.localizer_controller()->iterations();
    int levels = 0;
    for (int row = 1; row <= static_cast<int>(its.size()); ++row) {
      if (row_stage(row) != "manhattan") continue;
      ++levels;
      EXPECT_EQ(its[static_cast<size_t>(row - 1)].candidates.size(), 3u) << row;
    }
    EXPECT_EQ(levels, 3);
  }
  expect_steps_give_the_run();
  window.localizer_panel()->SetManhattanWider(false);
#ifdef CAMLOC_CLI_PATH
  sequence_gives_cli(two_translation_stages + " --manhattan-max-correction 1.5 --manhattan-sigma 2 0.5", "cli-narrow");
#endif
  // A bad file is logged; the stages open stay.
  window.localizer_controller()->OpenTranslationModel("/nonexistent/translate.pt");
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(window.localizer_controller()->translation_model_count(), 2);
  errors.clear();
  window.localizer_panel()->SetManhattan(false);
  // A cascade with a missing file opens nothing (the stages stay); Open refine model
  // replaces the stages with one.
  window.open_controller()->OpenRefineModels({QString(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-refine.pt",
                                              "/nonexistent/refine2.pt"});
  ASSERT_FALSE(errors.empty());
  errors.clear();
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  EXPECT_EQ(window.localizer_controller()->refine_stage_count(), 2);
  window.open_controller()->OpenRefineModel(QString(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-refine.pt");
  ASSERT_TRUE(jobs.WaitForIdle(60000));
  EXPECT_EQ(window.localizer_controller()->refine_stage_count(), 1);

  // The 3-D view is not blank.
  EXPECT_GT(ImageStdDev(window.map_view()->Grab()), 3.0);
  // A screenshot of the window is written.
  const std::string shot = root + "/shot.png";
  EXPECT_TRUE(window.SaveScreenshot(QString::fromStdString(shot), "all"));
  EXPECT_TRUE(fs::exists(shot));
  fs::remove_all(root);
}

}  // namespace
}  // namespace camloc::app
