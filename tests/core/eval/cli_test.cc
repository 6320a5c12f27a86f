// Runs `camloc-cli eval` on small files written here and checks exit codes, messages and
// the JSON / CSV it writes against answers known from the construction of the files.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/io/trajectory_io.h"
#include "tests/testing/testing.h"

namespace camloc {
namespace {

namespace fs = std::filesystem;

class EvalCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("camloc-eval-cli");
    std::mt19937_64 rng(21);
    for (int i = 0; i < 30; ++i) gt_.Add(1000.0 + 0.1 * i, testing::RandomPose(rng, 15.0));
    Write(dir_ + "/gt.tum", gt_, io::TrajectoryFormat::kTum);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void Write(const std::string& path, const Trajectory& t, io::TrajectoryFormat f) {
    fs::create_directories(fs::path(path).parent_path());
    ASSERT_TRUE(io::WriteTrajectory(path, t, f).ok()) << path;
  }
  // Runs camloc-cli with `args`; returns the exit code, stdout and stderr in out/err.
  int Run(const std::string& args) {
    const std::string cmd = std::string(CAMLOC_CLI_PATH) + " eval " + args + " >" + dir_ + "/out.txt 2>" + dir_ +
                            "/err.txt";
    const int rc = testing::RunCommand(cmd);
    out_ = testing::ReadTextFile(dir_ + "/out.txt");
    err_ = testing::ReadTextFile(dir_ + "/err.txt");
    return rc;
  }
  nlohmann::json Json(const std::string& path) { return nlohmann::json::parse(testing::ReadTextFile(path)); }

  std::string dir_, out_, err_;
  Trajectory gt_;
};

TEST_F(EvalCliTest, ApeBeforeAndAfterAlignment) {
  // est = T * gt, 3 ms late, with two poses dropped. T moves every position by exactly
  // |t| = 0.5 m only when it has no rotation, so use a pure translation for the "before".
  Trajectory est;
  for (size_t i = 0; i < gt_.size(); ++i) {
    if (i == 4 || i == 5) continue;
    est.Add(gt_.stamps[i] + 0.003,
            Pose(gt_.poses[i].rotation(), gt_.poses[i].translation() + Eigen::Vector3d(0.3, 0.4, 0)));
  }
  Write(dir_ + "/est.tum", est, io::TrajectoryFormat::kTum);
  ASSERT_EQ(Run("--gt " + dir_ + "/gt.tum --est " + dir_ + "/est.tum --json " + dir_ + "/ape.json"), 0) << err_;
  EXPECT_NE(out_.find("APE w.r.t. translation part (m), not aligned"), std::string::npos) << out_;
  auto j = Json(dir_ + "/ape.json");
  EXPECT_EQ(j["num_pairs"], 28);
  EXPECT_NEAR(j["stats"]["rmse"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(j["stats"]["std"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["stats"]["sse"].get<double>(), 28 * 0.25, 1e-8);
  EXPECT_EQ(j["errors"].size(), 28u);

  ASSERT_EQ(Run("--gt " + dir_ + "/gt.tum --est " + dir_ + "/est.tum --align se3 --json " + dir_ + "/a.json"), 0)
      << err_;
  EXPECT_LT(Json(dir_ + "/a.json")["stats"]["max"].get<double>(), 1e-9);
  EXPECT_NEAR(Json(dir_ + "/a.json")["alignment_sim3"][0][3].get<double>(), -0.3, 1e-9);

  // Rotation angle and RPE of a rigidly moved copy: zero.
  ASSERT_EQ(Run("--gt " + dir_ + "/gt.tum --est " + dir_ + "/est.tum --metric rpe --relation rot-deg --json " +
                dir_ + "/r.json"),
            0)
      << err_;
  EXPECT_LT(Json(dir_ + "/r.json")["stats"]["max"].get<double>(), 1e-6);
  EXPECT_EQ(Json(dir_ + "/r.json")["unit"], "deg");

  // A tolerance below the 3 ms lag finds nothing.
  EXPECT_EQ(Run("--gt " + dir_ + "/gt.tum --est " + dir_ + "/est.tum --t-max-diff 0.002"), 1);
  EXPECT_NE(err_.find("no matching timestamps"), std::string::npos) << err_;
  // ... unless the lag is given as an offset.
  EXPECT_EQ(Run("--gt " + dir_ + "/gt.tum --est " + dir_ + "/est.tum --t-max-diff 0.002 --t-offset -0.003"), 0)
      << err_;
}

TEST_F(EvalCliTest, PerFrameErrorsInTheCameraFrame) {
  Trajectory est = gt_;
  for (Pose& p : est.poses) p = p * Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.2));
  Write(dir_ + "/est.tum", est, io::TrajectoryFormat::kTum);
  ASSERT_EQ(Run("--gt " + dir_ + "/gt.tum --est " + dir_ + "/est.tum --metric frame --json " + dir_ + "/f.json"), 0)
      << err_;
  auto j = Json(dir_ + "/f.json");
  EXPECT_NEAR(j["columns"]["abs_z_m"]["mean"].get<double>(), 0.2, 1e-9);
  EXPECT_NEAR(j["columns"]["abs_x_m"]["max"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["columns"]["trans_m"]["p95"].get<double>(), 0.2, 1e-9);
  EXPECT_NE(out_.find("|E_z| (m)"), std::string::npos) << out_;
}

TEST_F(EvalCliTest, KittiFilesPairByIndex) {
  Trajectory a = gt_, b = gt_;
  a.has_stamps = b.has_stamps = false;
  Write(dir_ + "/gt.kitti", a, io::TrajectoryFormat::kKitti);
  Write(dir_ + "/est.kitti", b, io::TrajectoryFormat::kKitti);
  ASSERT_EQ(Run("--gt " + dir_ + "/gt.kitti --est " + dir_ + "/est.kitti --format kitti --json " + dir_ + "/k.json"),
            0)
      << err_;
  EXPECT_EQ(Json(dir_ + "/k.json")["num_pairs"], 30);
  EXPECT_LT(Json(dir_ + "/k.json")["stats"]["max"].get<double>(), 1e-9);
  b.poses.pop_back();
  Write(dir_ + "/short.kitti", b, io::TrajectoryFormat::kKitti);
  EXPECT_EQ(Run("--gt " + dir_ + "/gt.kitti --est " + dir_ + "/short.kitti --format kitti"), 1);
  EXPECT_NE(err_.find("paired by index"), std::string::npos) << err_;
}

TEST_F(EvalCliTest, BadCommandLines) {
  EXPECT_EQ(Run("--gt " + dir_ + "/gt.tum"), 2);  // --gt needs --est
  EXPECT_EQ(Run("--gt " + dir_ + "/gt.tum --est " + dir_ + "/gt.tum --align umeyama"), 1);
  EXPECT_NE(err_.find("unknown alignment"), std::string::npos) << err_;
  EXPECT_EQ(Run("--gt " + dir_ + "/missing.tum --est " + dir_ + "/gt.tum"), 1);
  EXPECT_NE(err_.find("missing.tum"), std::string::npos) << err_;
  EXPECT_EQ(Run("--gt " + dir_ + "/gt.tum --est " + dir_ + "/gt.tum --metric rpe --delta 1.5"), 1);
  EXPECT_NE(err_.find("integer"), std::string::npos) << err_;
}

TEST_F(EvalCliTest, PaperTablesFromAResultsDirectory) {
  Write(dir_ + "/ds/G1/T1_J1_K1/poses.tum", gt_, io::TrajectoryFormat::kTum);
  Trajectory est = gt_;
  for (Pose& p : est.poses) p = p * Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1, 0, 0));
  Write(dir_ + "/res/SPDT/mix/enforcenet/G1/T1_J1_K1.tum", est, io::TrajectoryFormat::kTum);
  ASSERT_EQ(Run("--dataset " + dir_ + "/ds --results " + dir_ + "/res --cm"), 0) << err_;
  EXPECT_NE(out_.find("| SPDT | mix | enforcenet | 30 | 10.000 | 0.000 | 10.000 |"), std::string::npos) << out_;
  const std::string csv = testing::ReadTextFile(dir_ + "/res/tables/paper_table.csv");
  EXPECT_EQ(csv.substr(0, csv.find(',')), "Source");
  EXPECT_NE(csv.find("\nSPDT,mix,enforcenet,30,10,0,10,"), std::string::npos) << csv;
  EXPECT_EQ(Run("--dataset " + dir_ + "/nowhere --results " + dir_ + "/res"), 1);
}

}  // namespace
}  // namespace camloc
