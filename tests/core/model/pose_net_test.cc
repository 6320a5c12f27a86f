#include "core/model/pose_net.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/model/synthetic_pairs.h"
#include "tests/testing/testing.h"

namespace camloc::model {
namespace {

using ::testing::HasSubstr;

ModelConfig SmallConfig(Architecture arch) {
  ModelConfig c;
  c.arch = arch;
  c.input_width = 40;
  c.input_height = 30;
  c.base_channels = 4;
  c.hidden_units = 16;
  c.seed = 11;
  return c;
}

class PoseNetTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = camloc::testing::MakeTempDir("pose_net_test"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(PoseNetTest, OnePredictionPerDepthImageOfAnySize) {
  auto net = PoseNet::Create(SmallConfig(Architecture::kEnforceNet));
  ASSERT_TRUE(net.ok()) << net.message();
  const auto pairs = MakeSyntheticPairs(3, 1, {64, 48});
  cv::Mat big_depth;
  cv::resize(pairs[2].depth, big_depth, cv::Size(128, 96), 0, 0, cv::INTER_NEAREST);
  const auto preds = net->Predict(pairs[0].rgb, {pairs[0].depth, pairs[1].depth, big_depth});
  ASSERT_EQ(preds.size(), 3u);
  for (const auto& p : preds) {
    EXPECT_TRUE(p.has_value);
    EXPECT_TRUE(p.delta_t_m.allFinite() && p.delta_r_rad.allFinite() && std::isfinite(p.value));
  }
  // Different depth images give different predictions; the batch equals single calls.
  EXPECT_NE(preds[0].delta_t_m, preds[1].delta_t_m);
  const Prediction single = net->Predict(pairs[0].rgb, pairs[1].depth);
  EXPECT_NEAR((single.delta_t_m - preds[1].delta_t_m).norm(), 0.0, 1e-5);
  EXPECT_NEAR(single.value, preds[1].value, 1e-5);
  EXPECT_TRUE(net->Predict(pairs[0].rgb, std::vector<cv::Mat>{}).empty());
  EXPECT_GT(net->parameter_count(), 1000);
}

TEST_F(PoseNetTest, CorrelationModelsReuseColourFeaturesOnlyForTheSameImage) {
  ModelConfig config = SmallConfig(Architecture::kEnforceNet);
  config.trunk = Trunk::kCorrelation;
  config.correlation_radius = 1;
  auto net = PoseNet::Create(config);
  auto fresh = PoseNet::Create(config);  // same seed, same weights, nothing cached
  ASSERT_TRUE(net.ok() && fresh.ok());
  const auto pairs = MakeSyntheticPairs(2, 4, {40, 30});
  const std::vector<cv::Mat> depths = {pairs[0].depth, pairs[1].depth};
  auto same = [](const std::vector<Prediction>& x, const std::vector<Prediction>& y) {
    if (x.size() != y.size()) return false;
    for (size_t i = 0; i < x.size(); ++i)
      if (x[i].delta_t_m != y[i].delta_t_m || x[i].delta_r_rad != y[i].delta_r_rad || x[i].value != y[i].value)
        return false;
    return true;
  };
  cv::Mat rgb = pairs[0].rgb.clone();
  const auto a = net->Predict(rgb, depths);
  EXPECT_TRUE(same(net->Predict(rgb, depths), a));  // the cached features
  EXPECT_TRUE(same(fresh->Predict(rgb, depths), a));
  // The same buffer with another image in it: not the features of the first.
  pairs[1].rgb.copyTo(rgb);
  const auto b = net->Predict(rgb, depths);
  EXPECT_FALSE(same(b, a));
  EXPECT_TRUE(same(fresh->Predict(rgb, depths), b));  // new to `fresh` too
  // The first image again (a copy elsewhere in memory): its own features.
  EXPECT_TRUE(same(net->Predict(pairs[0].rgb.clone(), depths), a));
  // Depth views in a batch or one by one give the same predictions.
  const Prediction single = net->Predict(rgb, depths[1]);
  EXPECT_NEAR((single.delta_t_m - b[1].delta_t_m).norm(), 0.0, 1e-6 * (1 + b[1].delta_t_m.norm()));
  EXPECT_NEAR(single.value, b[1].value, 1e-6 * (1 + std::abs(b[1].value)));
}

TEST_F(PoseNetTest, PoseRegressionHasNoValue) {
  auto net = PoseNet::Create(SmallConfig(Architecture::kPoseRegression));
  ASSERT_TRUE(net.ok());
  const auto pairs = MakeSyntheticPairs(1, 2, {40, 30});
  EXPECT_FALSE(net->Predict(pairs[0].rgb, pairs[0].depth).has_value);
}

TEST_F(PoseNetTest, SaveAndLoadGiveIdenticalOutputs) {
  for (Architecture arch : {Architecture::kEnforceNet, Architecture::kPoseRegression}) {
    auto config = SmallConfig(arch);
    config.training_data = "synthetic rectangles";
    auto net = PoseNet::Create(config);
    ASSERT_TRUE(net.ok());
    const std::string path = dir_ + "/" + ArchitectureName(arch) + ".pt";
    ASSERT_TRUE(net->Save(path).ok());
    auto loaded = PoseNet::Load(path);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    EXPECT_TRUE(SameNetwork(net->config(), loaded->config()));
    EXPECT_EQ(loaded->config().training_data, "synthetic rectangles");
    const auto pairs = MakeSyntheticPairs(4, 3, {50, 40});
    std::vector<cv::Mat> depths;
    for (const auto& p : pairs) depths.push_back(p.depth);
    const auto a = net->Predict(pairs[0].rgb, depths);
    const auto b = loaded->Predict(pairs[0].rgb, depths);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].delta_t_m, b[i].delta_t_m);
      EXPECT_EQ(a[i].delta_r_rad, b[i].delta_r_rad);
      EXPECT_EQ(a[i].value, b[i].value);
    }
  }
}

TEST_F(PoseNetTest, BadFilesAreRejectedWithTheirName) {
  auto r = PoseNet::Load(dir_ + "/missing.pt");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("missing.pt: no such file"));

  std::ofstream(dir_ + "/empty.pt").close();
  r = PoseNet::Load(dir_ + "/empty.pt");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("empty.pt: not a camloc model file"));

  std::ofstream(dir_ + "/text.pt") << "{\"arch\": \"enforcenet\"}\n";
  r = PoseNet::Load(dir_ + "/text.pt");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("not a camloc model file"));

  // A real model file cut short.
  auto net = PoseNet::Create(SmallConfig(Architecture::kEnforceNet));
  ASSERT_TRUE(net->Save(dir_ + "/full.pt").ok());
  std::ifstream in(dir_ + "/full.pt", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir_ + "/cut.pt", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  r = PoseNet::Load(dir_ + "/cut.pt");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("cut.pt"));
}

TEST_F(PoseNetTest, CreateRejectsABadConfig) {
  auto c = SmallConfig(Architecture::kEnforceNet);
  c.base_channels = 0;
  auto r = PoseNet::Create(c);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("base_channels"));
}

TEST_F(PoseNetTest, WrongImageTypeBreaksThePrecondition) {
  auto net = PoseNet::Create(SmallConfig(Architecture::kEnforceNet));
  const auto pairs = MakeSyntheticPairs(1, 2, {40, 30});
  cv::Mat depth16;
  pairs[0].depth.convertTo(depth16, CV_16UC1);
  EXPECT_THROW(net->Predict(pairs[0].rgb, depth16), CheckError);
}

TEST(PredictionTest, DeltaComposesOntoTheDepthPose) {
  // P_i = P_d * dP with dP = P_d^-1 * P_i.
  std::mt19937_64 rng(4);
  const Pose world_from_depth = camloc::testing::RandomPose(rng, 5.0);
  const Pose world_from_image = camloc::testing::RandomPose(rng, 5.0);
  const Pose delta = world_from_depth.Inverse() * world_from_image;
  Prediction p;
  p.delta_t_m = delta.translation();
  p.delta_r_rad = delta.RotationVector();
  EXPECT_THAT(world_from_depth * p.delta(), camloc::testing::PoseNear(world_from_image, 1e-6, 1e-9));
}

}  // namespace
}  // namespace camloc::model
