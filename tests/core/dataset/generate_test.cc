#include "core/dataset/generate.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/dataset/dataset.h"
#include "core/io/trajectory_io.h"
#include "tests/testing/testing.h"

namespace camloc::dataset {
namespace {
namespace fs = std::filesystem;

GenerateOptions Tiny(const std::string& out) {
  GenerateOptions o = *GenerateOptions::Preset("tiny");
  o.out_dir = out;
  return o;
}

std::map<std::string, std::string> ReadTree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    files[fs::relative(e.path(), root).string()] = s.str();
  }
  return files;
}

TEST(GenerateTest, TinyDataSetOpensAndPosesRoundTrip) {
  const std::string dir = testing::MakeTempDir("camloc-gen");
  auto r = GenerateDataset(Tiny(dir));
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->sequences_written, 4);
  auto ds = Dataset::Open(dir);
  ASSERT_TRUE(ds.ok()) << ds.message();
  ASSERT_EQ(ds->garages().size(), 1u);
  EXPECT_GT(ds->garages()[0].map_points, 1000u);
  ASSERT_EQ(ds->sequences().size(), 4u);
  EXPECT_EQ(ds->sequences()[0].name, "G0/T0_J0_K0");
  auto map = ds->LoadMap(0);
  ASSERT_TRUE(map.ok()) << map.message();
  EXPECT_EQ(map->size(), ds->garages()[0].map_points);
  EXPECT_TRUE(map->has_intensity());
  auto seq = ds->OpenSequence("G0/T1_J0_K1");
  ASSERT_TRUE(seq.ok()) << seq.message();
  ASSERT_EQ(seq->size(), 4);
  auto img = seq->LoadImage(3);
  ASSERT_TRUE(img.ok()) << img.message();
  EXPECT_EQ(img->cols, 80);
  EXPECT_FALSE(seq->LoadImage(4).ok());
  // Poses: the file holds world_from_camera = world_from_vehicle * vehicle_from_camera.
  auto garage = sim::BuildGarage(Tiny(dir).garage, GarageSeed(Tiny(dir).seed, 0), 0);
  ASSERT_TRUE(garage.ok());
  auto vehicle = sim::MakeVehicleTrajectory(**garage, 0, 1, 4, sim::TrajectoryOptions());
  ASSERT_TRUE(vehicle.ok());
  ASSERT_TRUE(seq->calibration().camera_from_vehicle.has_value());
  for (int f = 0; f < 4; ++f)
    EXPECT_THAT(seq->world_from_camera().poses[f] * *seq->calibration().camera_from_vehicle,
                testing::PoseNear(vehicle->poses[f], 1e-6, 1e-6));
  EXPECT_NEAR(seq->calibration().camera.fx, 62.5, 1e-9);
  // Re-writing the poses and reading them back gives the same numbers.
  ASSERT_TRUE(io::WriteTrajectory(dir + "/copy.tum", seq->world_from_camera()).ok());
  auto copy = io::ReadTrajectory(dir + "/copy.tum");
  ASSERT_TRUE(copy.ok());
  for (int f = 0; f < 4; ++f)
    EXPECT_THAT(copy->poses[f], testing::PoseNear(seq->world_from_camera().poses[f], 1e-9, 1e-12));
  // Splits name only sequences that exist; DPDT needs a second garage.
  EXPECT_FALSE(ds->splits().settings.at("DPDT").available);
  auto test = ds->SplitFrames(Setting::kSpdt, TrainingMode::kPure, Part::kTest);
  ASSERT_TRUE(test.ok()) << test.message();
  for (const auto& fr : *test) EXPECT_NE(ds->Find(fr.sequence), nullptr);
  // Images differ between collection times (same trajectory, same mounting).
  auto t0 = ds->OpenSequence("G0/T0_J0_K0");
  auto t1 = ds->OpenSequence("G0/T1_J0_K0");
  ASSERT_TRUE(t0.ok() && t1.ok());
  EXPECT_GT(cv::norm(*t0->LoadImage(0), *t1->LoadImage(0), cv::NORM_L1) / (80 * 60 * 3), 2.0);
  fs::remove_all(dir);
}

TEST(GenerateTest, SameSeedSameBytes) {
  const std::string a = testing::MakeTempDir("camloc-gen-a"), b = testing::MakeTempDir("camloc-gen-b");
  GenerateOptions oa = Tiny(a), ob = Tiny(b);
  oa.threads = 2;
  ob.threads = 1;
  ASSERT_TRUE(GenerateDataset(oa).ok());
  ASSERT_TRUE(GenerateDataset(ob).ok());
  const auto fa = ReadTree(a), fb = ReadTree(b);
  ASSERT_EQ(fa.size(), fb.size());
  ASSERT_GT(fa.size(), 20u);
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

// Cancels after `after` reports.
class CancelAfter : public Progress {
 public:
  explicit CancelAfter(int after) : after_(after) {}
  void Report(int64_t, int64_t, const std::string&) override { ++reports_; }
  bool Cancelled() const override { return reports_ >= after_; }

 private:
  int after_;
  int reports_ = 0;
};

TEST(GenerateTest, CancelledRunLeavesOnlyCompleteSequencesAndARerunFinishes) {
  const std::string dir = testing::MakeTempDir("camloc-gen-cancel");
  CancelAfter cancel(7);  // the survey, one whole sequence (4 frames) and part of the next
  auto r = GenerateDataset(Tiny(dir), &cancel);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("cancelled"), std::string::npos);
  int complete = 0;
  for (const auto& e : fs::directory_iterator(dir + "/G0")) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(name.rfind(".tmp-", 0), 0u) << "temporary folder left behind: " << name;
    if (!e.is_directory()) continue;
    EXPECT_TRUE(fs::exists(e.path() / "meta.json")) << name << " looks like a sequence but is incomplete";
    EXPECT_EQ(std::distance(fs::directory_iterator(e.path() / "images"), fs::directory_iterator()), 4) << name;
    ++complete;
  }
  EXPECT_GE(complete, 1);
  EXPECT_LT(complete, 4);
  auto ds = Dataset::Open(dir);
  ASSERT_TRUE(ds.ok());
  EXPECT_EQ(static_cast<int>(ds->sequences().size()), complete);
  auto rerun = GenerateDataset(Tiny(dir));
  ASSERT_TRUE(rerun.ok()) << rerun.message();
  EXPECT_EQ(rerun->sequences_skipped, complete);
  EXPECT_EQ(rerun->sequences_written, 4 - complete);
  EXPECT_EQ(rerun->garages_surveyed, 0);
  fs::remove_all(dir);
}

TEST(GenerateTest, BadOptionsGiveClearErrors) {
  GenerateOptions o = Tiny("/tmp/unused");
  o.frames = 0;
  EXPECT_NE(GenerateDataset(o).message().find("frames"), std::string::npos);
  o = Tiny("/tmp/unused");
  o.width = -640;
  EXPECT_NE(GenerateDataset(o).message().find("image size"), std::string::npos);
  o = Tiny("/tmp/unused");
  o.garage.min_width_m = -3;
  EXPECT_NE(GenerateDataset(o).message().find("width"), std::string::npos);
  // Unwritable output: a path below a regular file.
  const std::string dir = testing::MakeTempDir("camloc-gen-bad");
  { std::ofstream(dir + "/file") << "x"; }
  o = Tiny(dir + "/file/out");
  auto r = GenerateDataset(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("cannot create the output folder"), std::string::npos) << r.message();
  EXPECT_FALSE(GenerateOptions::Preset("huge").ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace camloc::dataset
