#include "core/dataset/layout.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/dataset/splits.h"
#include "tests/testing/testing.h"

namespace camloc::dataset {
namespace {

TEST(LayoutTest, NamesRoundTrip) {
  const SequenceId id{3, 1, 2, 1};
  EXPECT_EQ(SequenceName(id), "G3/T1_J2_K1");
  auto back = ParseSequenceName(SequenceName(id));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, id);
  EXPECT_EQ(ImageFileName(42), "000042.png");
  for (const char* bad : {"G3", "G3/T1_J2", "X3/T1_J2_K1", "G3/T1_J2_K1x", "G/T1_J2_K1", ".tmp-T0_J0_K0"})
    EXPECT_FALSE(ParseSequenceName(bad).ok()) << bad;
  EXPECT_FALSE(ParseSequenceDirName(".tmp-T0_J0_K0", 0).ok());
}

TEST(SplitsTest, FramesSplitSixtyThirtyTen) {
  const SequenceParts p = SplitFrames(100, 0.6, 0.3);
  EXPECT_EQ(p.train.begin, 0);
  EXPECT_EQ(p.train.end, 60);
  EXPECT_EQ(p.val.end, 90);
  EXPECT_EQ(p.test.end, 100);
  const SequenceParts q = SplitFrames(7, 0.6, 0.3);
  EXPECT_EQ(q.train.size() + q.val.size() + q.test.size(), 7);
}

std::map<std::string, int> Names(int garages, int times, int trajectories, int mountings) {
  std::map<std::string, int> m;
  for (int g = 0; g < garages; ++g)
    for (int t = 0; t < times; ++t)
      for (int j = 0; j < trajectories; ++j)
        for (int k = 0; k < mountings; ++k) m[SequenceName({g, t, j, k})] = 50;
  return m;
}

TEST(SplitsTest, SettingsFollowThePaper) {
  const Splits s = MakeSplits(Names(2, 2, 2, 2));
  const auto& spst = s.settings.at("SPST");
  EXPECT_TRUE(spst.available);
  EXPECT_EQ(spst.pure.train, (std::vector<std::string>{"G0/T0_J0_K0", "G0/T0_J1_K0"}));
  EXPECT_EQ(spst.pure.test, spst.pure.train);
  EXPECT_EQ(spst.mix.train.size(), 4u);  // every time, forward camera
  const auto& spdt = s.settings.at("SPDT");
  EXPECT_EQ(spdt.pure.test, (std::vector<std::string>{"G0/T1_J0_K0", "G0/T1_J1_K0"}));
  const auto& dc = s.settings.at("SPDTDC");
  EXPECT_EQ(dc.pure.test, (std::vector<std::string>{"G0/T1_J0_K1", "G0/T1_J1_K1"}));
  EXPECT_EQ(dc.mix.train.size(), 8u);
  const auto& dpdt = s.settings.at("DPDT");
  EXPECT_TRUE(dpdt.available);
  for (const auto& n : dpdt.pure.test) EXPECT_EQ(n.substr(0, 3), "G1/");
  for (const auto& n : dpdt.mix.train) EXPECT_EQ(n.substr(0, 3), "G0/");
  EXPECT_EQ(s.settings.at("ALL").mix.test.size(), 16u);
  // Frames: train parts of the train sequences, never a test frame of the same sequence.
  auto train = s.Frames(Setting::kSpst, TrainingMode::kPure, Part::kTrain);
  auto test = s.Frames(Setting::kSpst, TrainingMode::kPure, Part::kTest);
  ASSERT_TRUE(train.ok() && test.ok());
  EXPECT_EQ(train->size(), 2u * 30);
  EXPECT_EQ(test->size(), 2u * 5);
  for (const auto& a : *train)
    for (const auto& b : *test) EXPECT_FALSE(a.sequence == b.sequence && a.frame == b.frame);
  // One garage: DPDT cannot be evaluated.
  const Splits one = MakeSplits(Names(1, 2, 1, 2));
  EXPECT_FALSE(one.settings.at("DPDT").available);
  EXPECT_FALSE(one.Frames(Setting::kDpdt, TrainingMode::kPure, Part::kTest).ok());
}

TEST(SplitsTest, JsonRoundTrip) {
  const Splits s = MakeSplits(Names(2, 2, 1, 2));
  const std::string dir = testing::MakeTempDir("camloc-splits");
  ASSERT_TRUE(WriteSplitsJson(dir + "/splits.json", s).ok());
  auto back = ReadSplitsJson(dir + "/splits.json");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(SplitsToJson(*back), SplitsToJson(s));
  EXPECT_FALSE(ReadSplitsJson(dir + "/missing.json").ok());
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(ParseSetting("spdtdc").ok());
  EXPECT_FALSE(ParseSetting("XYZ").ok());
}

}  // namespace
}  // namespace camloc::dataset
