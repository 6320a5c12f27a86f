#include "core/eval/results.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/io/trajectory_io.h"
#include "tests/testing/testing.h"

namespace camloc::eval {
namespace {

namespace fs = std::filesystem;

class ResultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("camloc-eval-results");
    root_ = dir_ + "/dataset";
    results_ = dir_ + "/results";
    // Ground truth: 10 poses, 0.1 s apart, along x.
    for (int i = 0; i < 10; ++i)
      gt_.Add(100.0 + 0.1 * i, Pose::FromRollPitchYaw(0, 0, 0.05 * i, Eigen::Vector3d(i, 0.2 * i, 1.5)));
    Write(root_ + "/G1/T1_J1_K1/poses.tum", gt_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void Write(const std::string& path, const Trajectory& t) {
    fs::create_directories(fs::path(path).parent_path());
    ASSERT_TRUE(io::WriteTrajectory(path, t, io::TrajectoryFormat::kTum).ok()) << path;
  }
  // The ground truth moved by `delta` in each camera frame.
  Trajectory Offset(const Pose& delta) {
    Trajectory t = gt_;
    for (Pose& p : t.poses) p = p * delta;
    return t;
  }

  std::string dir_, root_, results_;
  Trajectory gt_;
};

TEST_F(ResultsTest, EvaluatesTheConventionIntoTables) {
  const std::string m = results_ + "/SPST/-/enforcenet/G1/";
  Write(m + "T1_J1_K1.tum", Offset(Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.03, 0, 0))));
  Write(m + "T1_J1_K1.iter1.tum", Offset(Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.3, 0, 0))));
  Write(m + "T1_J1_K1.iter2.tum", Offset(Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.03, 0, 0))));
  {
    std::ofstream v(m + "T1_J1_K1.values.txt");
    v << "# t value\n";
    for (int i = 0; i < 10; ++i) v << 100.0 + 0.1 * i << " " << (i < 5 ? 0.9 : 0.1) << "\n";
  }
  Trajectory nmi = Offset(Pose::FromRollPitchYaw(0, 0, DegToRad(2.0), Eigen::Vector3d(0, 0, 0.1)));
  nmi.stamps.resize(6);  // a shorter estimate: 6 frames evaluated
  nmi.poses.resize(6);
  Write(results_ + "/SPST/-/nmi/G1/T1_J1_K1.tum", nmi);
  std::ofstream(results_ + "/README.txt") << "not a result\n";

  auto r = LoadResults(root_, results_);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->size(), 2u);
  const SequenceResult& e = (*r)[0];
  EXPECT_EQ(e.method, "enforcenet");
  EXPECT_EQ(e.sequence, "G1/T1_J1_K1");
  EXPECT_EQ(e.errors.size(), 10u);
  EXPECT_EQ(e.iterations.size(), 2u);
  EXPECT_EQ(e.values.size(), 10u);
  EXPECT_NEAR(e.errors[3].trans_xyz.x(), 0.03, 1e-9);
  EXPECT_EQ((*r)[1].errors.size(), 6u);

  const auto rows = BuildPaperTable(ToTableEntries(*r));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(rows[0].trans, 0.03, 1e-9);
  EXPECT_NEAR(rows[0].x, 0.03, 1e-9);
  EXPECT_EQ(rows[1].method, "nmi");
  EXPECT_NEAR(rows[1].yaw, 2.0, 1e-6);
  EXPECT_NEAR(rows[1].z, 0.1, 1e-9);

  const std::string out = dir_ + "/tables";
  // By default no threshold: nothing is flagged, the rates that need one are left empty.
  const auto default_heads = AnalyzeValueHeads(*r);
  ASSERT_EQ(default_heads.size(), 1u);  // only the enforcenet results have values
  EXPECT_EQ(default_heads[0].report.num_flagged, 0u);
  EXPECT_TRUE(std::isnan(default_heads[0].report.false_alarm_rate));
  // A cost-like value and a threshold, as chosen on the command line.
  ValueHeadOptions cost;
  cost.value_threshold = 0.5;
  cost.higher_value_means_worse = true;
  auto written = WriteTables(out, *r, {}, cost);
  ASSERT_TRUE(written.ok()) << written.message();
  EXPECT_EQ(written->size(), 5u);  // md + csv, iterations md + csv, value_head.csv
  std::ifstream csv(out + "/iterations.csv");
  std::string header, line1, line2;
  std::getline(csv, header);
  std::getline(csv, line1);
  std::getline(csv, line2);
  EXPECT_EQ(line1, "SPST,-,enforcenet,1,0.3,0");
  EXPECT_EQ(line2, "SPST,-,enforcenet,2,0.03,0");
  // The values do not track the (constant) error, and with every frame good (3 cm) there is
  // no failure to detect: half the frames are false alarms.
  std::ifstream heads(out + "/value_head.csv");
  std::getline(heads, header);
  std::getline(heads, line1);
  // frames, failures, flagged, detected, false alarms; then spearman, detection rate (none),
  // false-alarm rate, precision, AUC (none).
  EXPECT_EQ(line1.rfind("SPST,-,enforcenet,10,0,5,0,5,", 0), 0u) << line1;
  EXPECT_EQ(line1.substr(line1.size() - 8), ",,0.5,0,") << line1;
}

TEST_F(ResultsTest, StartSpreadsAreAnalysedAsAScoreThatGrowsWithTheError) {
  // Frames 0-6 are 5 cm off, frames 7-9 are 60 cm off (failures); the start spread is small
  // for the good frames but one (0.15 m: a false alarm at 0.1 m) and large for two failures.
  const std::string m = results_ + "/SPDT/mix/enforcenet/G1/";
  Trajectory est = gt_;
  for (int i = 0; i < 10; ++i)
    est.poses[i] = gt_.poses[i] * Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i < 7 ? 0.05 : 0.6, 0, 0));
  Write(m + "T1_J1_K1.tum", est);
  const double spread[10] = {0.01, 0.02, 0.0, 0.15, 0.03, 0.01, 0.02, 0.5, 0.08, 0.9};
  {
    std::ofstream v(m + "T1_J1_K1.spread.txt");
    v << "# stamp start_spread_m\n";
    for (int i = 0; i < 10; ++i) v << 100.0 + 0.1 * i << " " << spread[i] << "\n";
  }
  auto r = LoadResults(root_, results_);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ((*r)[0].spreads.size(), 10u);
  EXPECT_TRUE((*r)[0].values.empty());
  const auto rows = AnalyzeStartSpreads(*r);
  ASSERT_EQ(rows.size(), 1u);
  const ValueHeadReport& a = rows[0].report;
  EXPECT_EQ(a.num_failures, 3u);
  EXPECT_EQ(a.num_flagged, 3u);  // 0.15, 0.5, 0.9
  EXPECT_EQ(a.num_detected, 2u);
  EXPECT_EQ(a.num_false_alarms, 1u);
  // ROC area: of 3 x 7 (failure, good) pairs the failure's spread is larger in all but
  // (0.08 against 0.15): 20 / 21.
  EXPECT_NEAR(a.auc, 20.0 / 21.0, 1e-12);
  EXPECT_GT(a.spearman, 0.5);
  auto written = WriteTables(dir_ + "/tables", *r);
  ASSERT_TRUE(written.ok()) << written.message();
  ASSERT_EQ(written->size(), 3u);  // md + csv, start_agreement.csv
  EXPECT_EQ(fs::path(written->back()).filename(), "start_agreement.csv");
  std::ifstream csv(written->back());
  std::string header, line;
  std::getline(csv, header);
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("SPDT,mix,enforcenet,10,3,3,2,1,", 0), 0u) << line;
  // A malformed line names the file and the line.
  std::ofstream(m + "T1_J1_K1.spread.txt", std::ios::app) << "100.5 wide\n";
  r = LoadResults(root_, results_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("T1_J1_K1.spread.txt:12"), std::string::npos) << r.message();
}

TEST_F(ResultsTest, ErrorsNameTheFile) {
  Write(results_ + "/SPST/-/enforcenet/G2/T1_J1_K1.tum", gt_);  // no G2 in the dataset
  auto r = LoadResults(root_, results_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("G2/T1_J1_K1/poses.tum"), std::string::npos) << r.message();

  fs::remove_all(results_);
  Trajectory late = gt_;
  for (double& t : late.stamps) t += 50;
  Write(results_ + "/SPST/-/enforcenet/G1/T1_J1_K1.tum", late);
  r = LoadResults(root_, results_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("no matching timestamps"), std::string::npos) << r.message();
  EXPECT_NE(r.message().find("enforcenet/G1/T1_J1_K1.tum"), std::string::npos) << r.message();

  EXPECT_FALSE(LoadResults(root_, dir_ + "/nothing").ok());
  fs::remove_all(results_);
  fs::create_directories(results_);
  r = LoadResults(root_, results_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("no estimates found"), std::string::npos) << r.message();
}

}  // namespace
}  // namespace camloc::eval
