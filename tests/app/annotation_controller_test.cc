// The annotations dock driven as a user would (through the panel's signals and keys), with
// a real Session, Timeline and AnnotationController, checking what reaches annotations.json.
#include <gtest/gtest.h>

#include <QApplication>
#include <QTest>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/controllers/annotation_controller.h"
#include "app/session.h"
#include "core/annotate/annotation_json.h"
#include "tests/testing/testing.h"
#include "widgets/annotation_panel.h"
#include "widgets/timeline.h"

namespace fs = std::filesystem;

namespace camloc::app {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class AnnotationControllerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("camloc-ann-gui");
    panel_ = std::make_unique<widgets::AnnotationPanel>();
    timeline_ = std::make_unique<widgets::Timeline>();
    ctl_ = std::make_unique<AnnotationController>(&session_, panel_.get(), timeline_.get());
  }
  void TearDown() override {
    ctl_.reset();
    fs::remove_all(dir_);
  }
  // A 10-frame sequence in dir_ with ground truth along x (images need not exist here).
  void OpenSequence() {
    auto seq = std::make_shared<SequenceData>();
    seq->dir = dir_;
    seq->name = "T0_J0_K0";
    for (int i = 0; i < 10; ++i) {
      seq->gt.Add(i * 0.1, Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i, 0, 0)));
      seq->image_paths.push_back(dir_ + "/images/" + std::to_string(i) + ".png");
    }
    seq_ = seq;
    session_.SetSequence(seq);
  }
  std::string SidecarPath() const { return dir_ + "/" + annotate::kAnnotationsFileName; }
  annotate::AnnotationSet OnDisk() const {
    auto s = annotate::ReadAnnotationsFile(SidecarPath());
    EXPECT_TRUE(s.ok()) << s.message();
    return s.ok() ? *s : annotate::AnnotationSet();
  }

  std::string dir_;
  Session session_;
  std::shared_ptr<SequenceData> seq_;
  std::unique_ptr<widgets::AnnotationPanel> panel_;
  std::unique_ptr<widgets::Timeline> timeline_;
  std::unique_ptr<AnnotationController> ctl_;
};

TEST_F(AnnotationControllerTest, EditsAreSavedMarkedAndUndone) {
  OpenSequence();
  ASSERT_NE(ctl_->store(), nullptr);
  session_.SetFrame(3);
  Q_EMIT panel_->TagToggled("occlusion", true);
  Q_EMIT panel_->SeverityChanged(annotate::kSeverityHigh);
  session_.SetFrame(7);
  Q_EMIT panel_->BookmarkToggled(true);

  annotate::AnnotationSet disk = OnDisk();
  ASSERT_EQ(disk.size(), 2u);
  EXPECT_TRUE(disk.Get(3).HasTag("occlusion"));
  EXPECT_EQ(disk.Get(3).severity, annotate::kSeverityHigh);
  EXPECT_TRUE(disk.Get(7).bookmark);
  EXPECT_EQ(timeline_->marks(), (std::vector<int>{3, 7}));
  EXPECT_EQ(panel_->rows(), 2);

  // The tag filter narrows the list and the timeline's marks.
  Q_EMIT panel_->FilterChanged("occlusion");
  EXPECT_EQ(timeline_->marks(), (std::vector<int>{3}));
  EXPECT_EQ(panel_->rows(), 1);
  Q_EMIT panel_->FilterChanged("");

  ctl_->Undo();  // the bookmark
  EXPECT_FALSE(OnDisk().Get(7).bookmark);
  EXPECT_EQ(timeline_->marks(), (std::vector<int>{3}));
  ctl_->Redo();
  EXPECT_TRUE(OnDisk().Get(7).bookmark);

  // Selecting a row moves every view (the Session's cursor).
  Q_EMIT panel_->FrameActivated(3);
  EXPECT_EQ(session_.frame(), 3);
}

TEST_F(AnnotationControllerTest, NoteTypingIsSavedWhenTheFrameChanges) {
  OpenSequence();
  session_.SetFrame(2);
  Q_EMIT panel_->NoteEdited("pillar hides the exit sign");
  EXPECT_EQ(OnDisk().Get(2).note, "pillar hides the exit sign");
  Q_EMIT panel_->AddTagRequested("wet floor");
  EXPECT_TRUE(ctl_->store()->set().HasTagInVocabulary("wet floor"));
  Q_EMIT panel_->TagToggled("wet floor", true);
  EXPECT_TRUE(OnDisk().Get(2).HasTag("wet floor"));
}

TEST_F(AnnotationControllerTest, AnUnreadableFileIsReportedAndKeptUntilReplaced) {
  const std::string garbage = "{ \"version\": 1, \"frames\": [ {\"frame\": \"three\" ";
  std::ofstream(SidecarPath()) << garbage;
  OpenSequence();
  ASSERT_NE(ctl_->store(), nullptr);
  EXPECT_FALSE(panel_->banner().isEmpty());
  EXPECT_NE(panel_->banner().toStdString().find("annotations.json"), std::string::npos);
  session_.SetFrame(1);
  Q_EMIT panel_->BookmarkToggled(true);  // kept in memory only
  EXPECT_EQ(Slurp(SidecarPath()), garbage);
  EXPECT_TRUE(ctl_->store()->set().Get(1).bookmark);

  Q_EMIT panel_->OverwriteRequested();
  EXPECT_EQ(Slurp(SidecarPath() + ".rejected"), garbage);
  EXPECT_TRUE(OnDisk().Get(1).bookmark);
}

TEST_F(AnnotationControllerTest, SuggestionsAreReviewedOneKeyAtATime) {
  OpenSequence();
  // An estimate that is 0.5 m off at frames 4-5 (worst 5) and 1 m off at frame 8.
  Estimate est;
  est.name = "enforcenet";
  for (int i = 0; i < 10; ++i) {
    double off = (i == 4) ? 0.4 : (i == 5) ? 0.5 : (i == 8) ? 1.0 : 0.01;
    est.world_from_camera.push_back(Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i + off, 0, 0)));
    est.value.push_back(-off);
  }
  session_.SetEstimate(est);
  ASSERT_EQ(ctl_->Suggest(), 2);
  ASSERT_NE(ctl_->review(), nullptr);
  EXPECT_EQ(session_.frame(), 5);  // the views jump to the first suggestion's worst frame

  panel_->show();
  QApplication::setActiveWindow(panel_.get());
  QTest::keyClick(panel_.get(), Qt::Key_A);  // accept frame 5
  EXPECT_EQ(session_.frame(), 8);
  QTest::keyClick(panel_.get(), Qt::Key_D);  // dismiss frame 8
  EXPECT_TRUE(ctl_->review()->done());

  const annotate::AnnotationSet disk = OnDisk();
  EXPECT_TRUE(disk.Get(5).bookmark);
  EXPECT_GE(disk.Get(5).severity, annotate::kSeverityLow);
  EXPECT_FALSE(disk.Get(5).note.empty());
  EXPECT_TRUE(disk.Get(8).IsEmpty());
  EXPECT_EQ(disk.dismissed().count(8), 1u);
  // A second run skips the accepted and the dismissed frames.
  EXPECT_EQ(ctl_->Suggest(), 0);
}

TEST_F(AnnotationControllerTest, WithoutGroundTruthTheStartSpreadOfTheLatestEstimateIsUsed) {
  // A sequence without ground truth.
  auto seq = std::make_shared<SequenceData>();
  seq->dir = dir_;
  seq->name = "T0_J0_K0";
  for (int i = 0; i < 10; ++i) seq->image_paths.push_back(dir_ + "/images/" + std::to_string(i) + ".png");
  session_.SetSequence(seq);
  // An estimate from one start (values only; every value above the threshold) ...
  Estimate single;
  single.name = "a single start";
  for (int i = 0; i < 10; ++i) {
    single.world_from_camera.push_back(Pose());
    single.value.push_back(-0.5);
  }
  // ... and, set after it, one from three starts whose ends disagree at frames 3 and 7.
  Estimate multi = single;
  multi.name = "enforcenet";
  multi.start_spread_m.assign(10, 0.02);
  multi.start_spread_m[3] = 0.3;
  multi.start_spread_m[7] = 0.8;
  session_.SetEstimate(single);
  EXPECT_EQ(ctl_->Suggest(), 0);  // its values cross no threshold
  session_.SetEstimate(multi);
  ASSERT_EQ(ctl_->Suggest(), 2);  // the latest estimate's spreads, not the first by name
  EXPECT_EQ(session_.frame(), 3);
  EXPECT_NE(panel_->suggestion_text().indexOf("starts disagree by 0.300 m"), -1) << panel_->suggestion_text().toStdString();
}

TEST_F(AnnotationControllerTest, NothingOpenMeansNothingToEdit) {
  EXPECT_EQ(ctl_->store(), nullptr);
  Q_EMIT panel_->BookmarkToggled(true);  // ignored, no crash
  EXPECT_EQ(ctl_->Suggest(), 0);
  EXPECT_FALSE(fs::exists(SidecarPath()));
}

}  // namespace
}  // namespace camloc::app

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
