// Session: the frame a sequence opens at (camloc --frame N).
#include "app/session.h"

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <memory>

namespace camloc::app {
namespace {

std::shared_ptr<const SequenceData> Sequence(int frames) {
  auto seq = std::make_shared<SequenceData>();
  seq->name = "T0_J0_K0";
  for (int i = 0; i < frames; ++i) {
    seq->gt.Add(i * 0.1, Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i, 0, 0)));
    seq->image_paths.push_back("/nonexistent/" + std::to_string(i) + ".png");
  }
  return seq;
}

TEST(SessionTest, TheNextSequenceOpensAtTheFrameAskedForOnce) {
  Session session;
  std::vector<int> shown;
  QStringList warnings;
  QObject::connect(&session, &Session::FrameChanged, [&shown](int f) { shown.push_back(f); });
  QObject::connect(&session, &Session::Log, [&warnings](int level, const QString& m) {
    if (level == 1) warnings << m;
  });
  session.ShowFrameWhenOpened(7);
  session.SetSequence(Sequence(10));
  EXPECT_EQ(session.frame(), 7);
  ASSERT_FALSE(shown.empty());
  EXPECT_EQ(shown.back(), 7);  // views follow the frame the sequence opened at
  EXPECT_TRUE(warnings.isEmpty());
  session.SetSequence(Sequence(10));  // once: the next sequence opens at its start
  EXPECT_EQ(session.frame(), 0);

  session.ShowFrameWhenOpened(25);  // past the end: the last frame, with a warning
  session.SetSequence(Sequence(10));
  EXPECT_EQ(session.frame(), 9);
  ASSERT_EQ(warnings.size(), 1);
  EXPECT_TRUE(warnings.front().contains("frame 25: the sequence has 10 frames")) << warnings.front().toStdString();
}

}  // namespace
}  // namespace camloc::app

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
