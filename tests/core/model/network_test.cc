// The LibTorch network, the loss and the model file checks, through the private header.
#include "core/model/internal/network.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/model/pose_net.h"
#include "core/model/synthetic_pairs.h"
#include "tests/testing/testing.h"

namespace camloc::model {
namespace {

using internal::ComputeLoss;
using internal::NetOutput;

ModelConfig SmallConfig(Architecture arch) {
  ModelConfig c;
  c.arch = arch;
  c.input_width = 40;
  c.input_height = 30;
  c.base_channels = 4;
  c.hidden_units = 16;
  return c;
}

TEST(NetworkTest, OutputShapesOfBothArchitectures) {
  for (Architecture arch : {Architecture::kEnforceNet, Architecture::kPoseRegression}) {
    auto net = internal::MakeNetwork(SmallConfig(arch));
    const auto out = net->forward(torch::randn({3, 4, 30, 40}));
    EXPECT_EQ(out.pose.sizes(), (std::vector<int64_t>{3, 6}));
    if (arch == Architecture::kEnforceNet) {
      ASSERT_TRUE(out.value.defined());
      EXPECT_EQ(out.value.sizes(), (std::vector<int64_t>{3, 1}));
    } else {
      EXPECT_FALSE(out.value.defined());
      for (const auto& p : net->named_parameters()) EXPECT_EQ(p.key().find("value"), std::string::npos);
    }
  }
}

TEST(NetworkTest, InputPlanesFollowTheNormalisation) {
  ModelConfig c = SmallConfig(Architecture::kEnforceNet);
  const cv::Mat rgb(60, 80, CV_8UC3, cv::Scalar(255, 0, 51));  // B, G, R
  cv::Mat depth(60, 80, CV_32FC1, cv::Scalar(0));
  depth(cv::Rect(0, 0, 40, 60)).setTo(2.0f);  // left half 2 m, right half no return
  const auto x = internal::InputFromImages(rgb, {depth, depth}, c);
  ASSERT_EQ(x.sizes(), (std::vector<int64_t>{2, 4, 30, 40}));
  const auto& n = c.normalization;
  EXPECT_NEAR(x[1][0][5][5].item<float>(), (1.0 - n.bgr_mean[0]) / n.bgr_std[0], 1e-5);
  EXPECT_NEAR(x[1][1][5][5].item<float>(), (0.0 - n.bgr_mean[1]) / n.bgr_std[1], 1e-5);
  EXPECT_NEAR(x[1][2][5][5].item<float>(), (0.2 - n.bgr_mean[2]) / n.bgr_std[2], 1e-5);
  EXPECT_NEAR(x[0][3][5][5].item<float>(), n.depth_near_m / 2.0, 1e-6);
  EXPECT_EQ(x[0][3][5][35].item<float>(), 0.0f);
}

TEST(NetworkTest, CorrelationPeaksAtTheShift) {
  torch::manual_seed(2);
  const int r = 2;
  const auto a = torch::randn({1, 8, 6, 7});
  // b[y, x + 1] = a[y, x]: a's match lies one cell to the right, channel (dy, dx) = (r, r + 1).
  auto b = torch::zeros_like(a);
  b.slice(3, 1, 7).copy_(a.slice(3, 0, 6));
  const auto c = internal::Correlation(a, b, r);
  ASSERT_EQ(c.sizes(), (std::vector<int64_t>{1, 25, 6, 7}));
  const auto interior = c.slice(2, 2, 4).slice(3, 2, 5).mean({0, 2, 3});  // away from the padding
  EXPECT_EQ(interior.argmax().item<int64_t>(), r * 5 + r + 1);
  // By hand: ones against ones give 1 where the displaced cell lies inside, 0 outside.
  const auto ones = torch::ones({1, 3, 4, 4});
  const auto k = internal::Correlation(ones, ones, 1);
  EXPECT_FLOAT_EQ(k[0][4][0][0].item<float>(), 1.0f);  // no displacement
  EXPECT_FLOAT_EQ(k[0][0][0][0].item<float>(), 0.0f);  // (-1, -1) from the corner: outside
  EXPECT_FLOAT_EQ(k[0][0][1][1].item<float>(), 1.0f);
}

TEST(NetworkTest, CorrelationMatchesItsDefinition) {
  torch::manual_seed(3);
  const int r = 2, side = 2 * r + 1;
  const auto a = torch::randn({2, 5, 4, 6});
  const auto b = torch::randn({2, 5, 4, 6});
  const auto c = internal::Correlation(a, b, r);
  ASSERT_EQ(c.sizes(), (std::vector<int64_t>{2, side * side, 4, 6}));
  const auto pa = a.accessor<float, 4>(), pb = b.accessor<float, 4>();
  const auto pc = c.accessor<float, 4>();
  for (int n = 0; n < 2; ++n)
    for (int dy = 0; dy < side; ++dy)
      for (int dx = 0; dx < side; ++dx)
        for (int y = 0; y < 4; ++y)
          for (int x = 0; x < 6; ++x) {
            const int yy = y + dy - r, xx = x + dx - r;
            double sum = 0;
            if (yy >= 0 && yy < 4 && xx >= 0 && xx < 6)
              for (int ch = 0; ch < 5; ++ch) sum += pa[n][ch][y][x] * pb[n][ch][yy][xx];
            ASSERT_NEAR(pc[n][dy * side + dx][y][x], sum / 5, 1e-5) << n << " " << dy << " " << dx << " " << y << " " << x;
          }
}

TEST(NetworkTest, CorrelationGradientsMatchASliceByShiftReference) {
  torch::manual_seed(4);
  const int r = 2;
  auto reference = [r](const torch::Tensor& a, const torch::Tensor& b) {
    const int64_t h = a.size(2), w = a.size(3);
    const auto padded = torch::constant_pad_nd(b, {r, r, r, r}, 0.0);
    std::vector<torch::Tensor> out;
    for (int dy = 0; dy <= 2 * r; ++dy)
      for (int dx = 0; dx <= 2 * r; ++dx)
        out.push_back((a * padded.slice(2, dy, dy + h).slice(3, dx, dx + w)).mean(1, true));
    return torch::cat(out, 1);
  };
  const auto a0 = torch::randn({2, 6, 5, 7}), b0 = torch::randn({2, 6, 5, 7});
  const auto g = torch::randn({2, 25, 5, 7});
  auto grads = [&](bool fast) {
    auto a = a0.clone().requires_grad_(true), b = b0.clone().requires_grad_(true);
    const auto c = fast ? internal::Correlation(a, b, r) : reference(a, b);
    (c * g).sum().backward();
    return std::make_tuple(c.detach(), a.grad(), b.grad());
  };
  const auto [c, ga, gb] = grads(true);
  const auto [rc, ra, rb] = grads(false);
  EXPECT_LT((c - rc).abs().max().item<float>(), 1e-5);
  EXPECT_LT((ga - ra).abs().max().item<float>(), 1e-5);
  EXPECT_LT((gb - rb).abs().max().item<float>(), 1e-5);
  EXPECT_GT(ga.abs().max().item<float>(), 0.1f);
}

TEST(NetworkTest, CorrelationTrunkShapesAndFiles) {
  const std::string dir = camloc::testing::MakeTempDir("corr_test");
  for (bool intensity : {false, true}) {
    for (Architecture arch : {Architecture::kEnforceNet, Architecture::kPoseRegression}) {
      ModelConfig c = SmallConfig(arch);
      c.trunk = Trunk::kCorrelation;
      c.correlation_radius = 2;
      c.intensity_input = intensity;
      auto net = internal::MakeNetwork(c);
      EXPECT_EQ(net->d1->conv->weight.size(1), intensity ? 2 : 1);
      EXPECT_EQ(net->r1->conv->weight.size(1), 3);
      EXPECT_EQ(net->l6->conv->weight.size(1), 25 + 4 * c.base_channels);
      EXPECT_FALSE(net->l1);  // the stacked trunk's first layers do not exist
      net->eval();
      torch::NoGradGuard no_grad;
      const auto x = torch::randn({3, c.input_channels(), 30, 40});
      const auto out = net->forward(x);
      EXPECT_EQ(out.pose.sizes(), (std::vector<int64_t>{3, 6}));
      EXPECT_EQ(out.value.defined(), arch == Architecture::kEnforceNet);
      const std::string path = dir + "/corr.pt";
      ASSERT_TRUE(internal::SaveModel(net, c, path).ok());
      ModelConfig back;
      auto loaded = internal::LoadModel(path, &back);
      ASSERT_TRUE(loaded.ok()) << loaded.message();
      EXPECT_EQ(back.trunk, Trunk::kCorrelation);
      EXPECT_LT(((*loaded)->forward(x).pose - out.pose).abs().max().item<float>(), 1e-6);
    }
  }
  // A correlation model cannot initialise a stacked one.
  ModelConfig stacked = SmallConfig(Architecture::kPoseRegression);
  auto s = internal::MakeNetwork(stacked);
  const Status st = internal::InitFromModel(dir + "/corr.pt", stacked, s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("trunk"), std::string::npos) << st.message();
  std::filesystem::remove_all(dir);
}

TEST(NetworkTest, SharedColourFeaturesGiveTheSameOutputs) {
  ModelConfig c = SmallConfig(Architecture::kEnforceNet);
  c.trunk = Trunk::kCorrelation;
  c.correlation_radius = 2;
  auto net = internal::MakeNetwork(c);
  net->eval();
  torch::NoGradGuard no_grad;
  // Moved running statistics, so that eval-mode batch norm is not the identity.
  for (auto& b : net->named_buffers()) {
    if (b.key().find("running_var") != std::string::npos) b.value().uniform_(0.5, 1.5);
    if (b.key().find("running_mean") != std::string::npos) b.value().normal_(0.0, 0.1);
  }
  net->pose_head->weight.normal_();  // outputs of order 1, not 0.01
  net->value_head->weight.normal_();
  auto x = torch::randn({4, 4, 30, 40});
  x.slice(1, 0, 3).copy_(x.slice(0, 0, 1).slice(1, 0, 3).expand({4, -1, -1, -1}));
  const auto full = net->forward(x);
  const auto shared = net->forward_with_colour(x, net->encode_colour(x.slice(0, 0, 1).slice(1, 0, 3)));
  EXPECT_LT((full.pose - shared.pose).abs().max().item<float>(), 1e-6);
  EXPECT_LT((full.value - shared.value).abs().max().item<float>(), 1e-6);
  // Different depth views still give different outputs.
  EXPECT_GT((shared.pose[0] - shared.pose[1]).abs().max().item<float>(), 1e-4);
  // Features of the wrong shape, a stacked trunk, or shared features in training: refused.
  EXPECT_THROW(net->forward_with_colour(x, torch::zeros({1, 3, 4, 5})), std::exception);
  net->train();
  EXPECT_THROW(net->forward_with_colour(x, net->encode_colour(x.slice(0, 0, 1).slice(1, 0, 3))), std::exception);
  auto stacked = internal::MakeNetwork(SmallConfig(Architecture::kEnforceNet));
  EXPECT_THROW(stacked->encode_colour(x.slice(1, 0, 3)), std::exception);
}

TEST(NetworkTest, IntensityModelsTakeAFifthPlane) {
  ModelConfig c = SmallConfig(Architecture::kEnforceNet);
  c.intensity_input = true;
  auto net = internal::MakeNetwork(c);
  EXPECT_EQ(net->l1->conv->weight.size(1), 5);
  const cv::Mat rgb(60, 80, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat depth(60, 80, CV_32FC1, cv::Scalar(0));
  depth(cv::Rect(0, 0, 40, 60)).setTo(2.0f);
  const cv::Mat intensity(60, 80, CV_32FC1, cv::Scalar(51.0f));
  const auto x = internal::InputFromImages(rgb, {depth}, c, {intensity});
  ASSERT_EQ(x.sizes(), (std::vector<int64_t>{1, 5, 30, 40}));
  EXPECT_NEAR(x[0][4][5][5].item<float>(), 51.0 / 255.0, 1e-6);
  EXPECT_EQ(x[0][4][5][35].item<float>(), 0.0f);  // no return, no intensity
  EXPECT_EQ(net->forward(x).pose.sizes(), (std::vector<int64_t>{1, 6}));
  EXPECT_THROW(internal::InputFromImages(rgb, {depth}, c), CheckError);  // intensity missing
  EXPECT_THROW(internal::InputFromImages(rgb, {depth}, c, {cv::Mat(3, 3, CV_32FC1)}), CheckError);
  TrainingPair p;
  p.rgb = rgb;
  p.depth = depth;
  EXPECT_THROW(internal::InputFromPairs({p}, c), CheckError);
  p.intensity = intensity;
  EXPECT_EQ(internal::InputFromPairs({p}, c).size(1), 5);
}

// Widening a 4-plane model copies its weights and gives the intensity plane zero weights:
// the outputs are the stored model's exactly, whatever the intensity.
TEST(NetworkTest, InitFromModelWidensToTheIntensityPlane) {
  const std::string dir = camloc::testing::MakeTempDir("widen_test");
  ModelConfig four = SmallConfig(Architecture::kEnforceNet);
  four.seed = 3;
  auto base = internal::MakeNetwork(four);
  {
    // Non-trivial batch-norm statistics, so that buffers must be copied too.
    torch::NoGradGuard no_grad;
    base->train();
    base->forward(torch::randn({4, 4, 30, 40}) * 2 + 1);
  }
  base->eval();
  const std::string path = dir + "/four.pt";
  ASSERT_TRUE(internal::SaveModel(base, four, path).ok());

  ModelConfig five = four;
  five.intensity_input = true;
  five.depth_splat_px = 1;  // fine-tuning to another rendering is allowed
  five.seed = 4;
  auto wide = internal::MakeNetwork(five);
  ASSERT_TRUE(internal::InitFromModel(path, five, wide).ok());
  wide->eval();
  torch::NoGradGuard no_grad;
  const auto x4 = torch::randn({2, 4, 30, 40});
  const auto x5 = torch::cat({x4, torch::rand({2, 1, 30, 40})}, 1);
  const auto a = base->forward(x4), b = wide->forward(x5);
  EXPECT_LT((a.pose - b.pose).abs().max().item<float>(), 1e-5);
  EXPECT_LT((a.value - b.value).abs().max().item<float>(), 1e-5);
  EXPECT_EQ(wide->l1->conv->weight.slice(1, 4, 5).abs().max().item<float>(), 0.0f);

  // Anything else that differs is refused, naming the field.
  ModelConfig other = five;
  other.hidden_units = 8;
  auto o = internal::MakeNetwork(other);
  const Status s = internal::InitFromModel(path, other, o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("hidden_units"), std::string::npos) << s.message();
  std::filesystem::remove_all(dir);
}

// Two samples whose errors are worked out by hand (a1 = 100, a2 = 1, a3 = 0.1):
//   sample 0: t^ - t = (-3, -4, 0) -> 5;  r^ - r = (0.01, 0, 0) -> 0.01;  L = 1 + 5 = 6
//   sample 1: t^ - t = 0;                 r^ - r = (0, 0.03, 0.04) -> 0.05; L = 5
//   L_pose = (6 + 5) / 2 = 5.5
//   V = (-5, -1), S = (-6, -5): |S - V| = (1, 4); L_value = 0.1 * 2.5 = 0.25
TEST(LossTest, HandComputedValues) {
  NetOutput out;
  out.pose = torch::tensor({{0.0, 0.0, 0.0, 0.01, 0.0, 0.0}, {1.0, 1.0, 1.0, 0.0, 0.03, 0.04}},
                           torch::kFloat64);
  out.value = torch::tensor({{-5.0}, {-1.0}}, torch::kFloat64);
  const auto target = torch::tensor({{3.0, 4.0, 0.0, 0.0, 0.0, 0.0}, {1.0, 1.0, 1.0, 0.0, 0.0, 0.0}},
                                    torch::kFloat64);
  const auto terms = ComputeLoss(out, target, /*with_value=*/true, LossWeights{});
  EXPECT_NEAR(terms.pose_per_sample[0].item<double>(), 6.0, 1e-9);
  EXPECT_NEAR(terms.pose_per_sample[1].item<double>(), 5.0, 1e-9);
  EXPECT_NEAR(terms.pose.item<double>(), 5.5, 1e-9);
  EXPECT_NEAR(terms.value.item<double>(), 0.25, 1e-9);
  EXPECT_NEAR(terms.total.item<double>(), 5.75, 1e-9);
  // Without the value head's loss (stage 1, PoseRegression) the total is the pose loss.
  const auto stage1 = ComputeLoss(out, target, /*with_value=*/false, LossWeights{});
  EXPECT_NEAR(stage1.total.item<double>(), 5.5, 1e-9);
  EXPECT_EQ(stage1.value.item<double>(), 0.0);
  // Other weights scale their terms.
  const auto w = ComputeLoss(out, target, true, LossWeights{10.0, 2.0, 1.0});
  EXPECT_NEAR(w.pose.item<double>(), ((0.1 + 10) + (0.5 + 0)) / 2, 1e-9);
}

TEST(LossTest, ValueLabelIsMinusPoseLossAndCarriesNoGradient) {
  torch::manual_seed(3);
  NetOutput out;
  out.pose = torch::randn({5, 6}, torch::kFloat64).requires_grad_(true);
  out.value = torch::randn({5, 1}, torch::kFloat64).requires_grad_(true);
  const auto target = torch::randn({5, 6}, torch::kFloat64);
  const auto terms = ComputeLoss(out, target, true, LossWeights{});
  // S = -L_pose: never positive, and not part of the graph.
  EXPECT_FALSE(terms.value_label.requires_grad());
  EXPECT_TRUE(torch::allclose(terms.value_label, -terms.pose_per_sample.detach()));
  EXPECT_LE(terms.value_label.max().item<double>(), 0.0);
  // The value loss alone moves V but not the pose output: no gradient flows through S.
  terms.value.backward();
  ASSERT_TRUE(out.value.grad().defined());
  EXPECT_GT(out.value.grad().abs().sum().item<double>(), 0.0);
  EXPECT_TRUE(!out.pose.grad().defined() || out.pose.grad().abs().sum().item<double>() == 0.0);
}

TEST(LossTest, ZeroErrorGivesFiniteZeroGradient) {
  NetOutput out;
  out.pose = torch::zeros({2, 6}, torch::kFloat64).requires_grad_(true);
  const auto terms = ComputeLoss(out, torch::zeros({2, 6}, torch::kFloat64), false, LossWeights{});
  EXPECT_EQ(terms.total.item<double>(), 0.0);
  terms.total.backward();
  EXPECT_TRUE(torch::isfinite(out.pose.grad()).all().item<bool>());
  EXPECT_EQ(out.pose.grad().abs().sum().item<double>(), 0.0);
}

TEST(NetworkTest, StageOneLeavesTheValueHeadWithoutGradient) {
  auto net = internal::MakeNetwork(SmallConfig(Architecture::kEnforceNet));
  const auto pairs = MakeSyntheticPairs(4, 5, {40, 30});
  const auto out = net->forward(internal::InputFromPairs(pairs, net->config));
  ComputeLoss(out, internal::TargetFromPairs(pairs), false, LossWeights{}).total.backward();
  EXPECT_FALSE(net->value_head->weight.grad().defined());
  EXPECT_GT(net->pose_head->weight.grad().abs().sum().item<double>(), 0.0);
}

// --- model files -----------------------------------------------------------------------

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = camloc::testing::MakeTempDir("model_file_test"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // Writes weights built from `weights_config` under the header of `header_config`.
  std::string Write(const ModelConfig& weights_config, const ModelConfig& header_config,
                    const std::string& kind, const std::string& name) {
    auto net = internal::MakeNetwork(weights_config);
    torch::serialize::OutputArchive archive;
    internal::WriteHeader(archive, kind, header_config);
    internal::WriteNetwork(archive, net);
    const std::string path = dir_ + "/" + name;
    EXPECT_TRUE(internal::SaveArchive(archive, path).ok());
    return path;
  }
  std::string dir_;
};

TEST_F(ModelFileTest, ConsistentFileLoads) {
  const auto c = SmallConfig(Architecture::kEnforceNet);
  auto loaded = PoseNet::Load(Write(c, c, internal::kModelKind, "ok.pt"));
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_EQ(loaded->config().base_channels, 4);
}

TEST_F(ModelFileTest, ConfigWithOtherChannelsIsRejected) {
  auto header = SmallConfig(Architecture::kEnforceNet);
  header.base_channels = 8;
  auto loaded = PoseNet::Load(Write(SmallConfig(Architecture::kEnforceNet), header,
                                    internal::kModelKind, "channels.pt"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.message(), ::testing::HasSubstr("has shape"));
  EXPECT_THAT(loaded.message(), ::testing::HasSubstr("does not match"));
}

TEST_F(ModelFileTest, ConfigOfOtherArchitectureIsRejected) {
  // EnforceNet weights under a PoseRegression header: the value head is unexpected.
  auto loaded = PoseNet::Load(Write(SmallConfig(Architecture::kEnforceNet),
                                    SmallConfig(Architecture::kPoseRegression),
                                    internal::kModelKind, "arch1.pt"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.message(), ::testing::HasSubstr("unexpected tensor 'value_head"));
  // PoseRegression weights under an EnforceNet header: the value head is missing.
  loaded = PoseNet::Load(Write(SmallConfig(Architecture::kPoseRegression),
                               SmallConfig(Architecture::kEnforceNet), internal::kModelKind,
                               "arch2.pt"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.message(), ::testing::HasSubstr("missing"));
}

TEST_F(ModelFileTest, WrongKindAndVersionAreRejected) {
  const auto c = SmallConfig(Architecture::kEnforceNet);
  auto loaded = PoseNet::Load(Write(c, c, internal::kCheckpointKind, "ckpt.pt"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.message(), ::testing::HasSubstr("camloc-checkpoint, expected a camloc-model"));

  // A torch archive that is not ours.
  torch::serialize::OutputArchive other;
  other.write("weights", torch::ones({3}));
  ASSERT_TRUE(internal::SaveArchive(other, dir_ + "/other.pt").ok());
  loaded = PoseNet::Load(dir_ + "/other.pt");
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.message(), ::testing::HasSubstr("camloc_kind"));

  // A future format version.
  auto net = internal::MakeNetwork(c);
  torch::serialize::OutputArchive future;
  future.write("camloc_kind", c10::IValue(std::string(internal::kModelKind)));
  future.write("camloc_format", c10::IValue(static_cast<int64_t>(kModelFormatVersion + 1)));
  future.write("camloc_config", c10::IValue(ModelConfigToJson(c)));
  internal::WriteNetwork(future, net);
  ASSERT_TRUE(internal::SaveArchive(future, dir_ + "/future.pt").ok());
  loaded = PoseNet::Load(dir_ + "/future.pt");
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.message(), ::testing::HasSubstr("version"));
}

}  // namespace
}  // namespace camloc::model
