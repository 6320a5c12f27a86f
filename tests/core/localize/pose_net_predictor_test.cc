#include "core/localize/pose_predictor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/perturb.h"
#include "core/localize/learned_localizer.h"
#include "core/localize/synthetic_room.h"

namespace camloc::localize {
namespace {

model::ModelConfig SmallConfig(model::Architecture arch) {
  model::ModelConfig c;
  c.arch = arch;
  c.input_width = 64;
  c.input_height = 48;
  c.base_channels = 8;
  c.hidden_units = 32;
  return c;
}

TEST(PoseNetPredictor, ForwardsThePoseNetsPredictionsAndShape) {
  auto net = model::PoseNet::Create(SmallConfig(model::Architecture::kEnforceNet));
  ASSERT_TRUE(net.ok()) << net.message();
  auto shared = std::make_shared<const model::PoseNet>(std::move(net).value());
  const PoseNetPredictor predictor(shared);
  EXPECT_EQ(predictor.input_width(), 64);
  EXPECT_EQ(predictor.input_height(), 48);
  EXPECT_TRUE(predictor.has_value());
  EXPECT_EQ(predictor.name(), "enforcenet");
  cv::Mat rgb(48, 64, CV_8UC3, cv::Scalar(100, 120, 140));
  std::vector<cv::Mat> depths{cv::Mat(48, 64, CV_32FC1, cv::Scalar(3.0f)), cv::Mat(48, 64, CV_32FC1, cv::Scalar(8.0f))};
  const auto direct = shared->Predict(rgb, depths);
  const auto via = predictor.Predict(rgb, depths, {}, {Pose(), Pose()});
  ASSERT_EQ(via.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(via[i].delta_t_m, direct[i].delta_t_m);
    EXPECT_EQ(via[i].delta_r_rad, direct[i].delta_r_rad);
    EXPECT_EQ(via[i].value, direct[i].value);
    EXPECT_TRUE(via[i].has_value);
  }
}

TEST(PoseNetPredictor, DrivesTheLearnedLocalizer) {
  // An untrained network gives arbitrary updates: this checks the plumbing (batching, sizes,
  // trace) of a real model, not accuracy.
  for (auto arch : {model::Architecture::kEnforceNet, model::Architecture::kPoseRegression}) {
    auto net = model::PoseNet::Create(SmallConfig(arch));
    ASSERT_TRUE(net.ok()) << net.message();
    auto predictor = std::make_shared<PoseNetPredictor>(std::make_shared<const model::PoseNet>(std::move(net).value()));
    auto renderer = std::make_shared<const render::DepthRenderer>(MakeSyntheticRoom());
    const LearnedLocalizer localizer(renderer, predictor);
    const Pose truth = RoomCamera({4, 3, 1.5}, 0.2);
    Frame frame;
    frame.camera = RoomCameraIntrinsics();
    frame.image = *RenderRoomImage(*renderer, frame.camera, truth);
    auto r = localizer.Localize(frame, PoseSampler(2).Perturb(truth, PerturbationRange::Paper()));
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_FALSE(r->iterations.empty());
    const size_t k = arch == model::Architecture::kEnforceNet ? 4u : 1u;
    EXPECT_EQ(r->iterations[0].candidates.size(), k);
    EXPECT_EQ(r->has_value(), arch == model::Architecture::kEnforceNet);
    EXPECT_TRUE(r->world_from_camera.IsFinite());
  }
}

TEST(PoseNetPredictor, IntensityModelGetsTheMapIntensity) {
  model::ModelConfig config = SmallConfig(model::Architecture::kEnforceNet);
  config.intensity_input = true;
  auto net = model::PoseNet::Create(config);
  ASSERT_TRUE(net.ok()) << net.message();
  auto predictor = std::make_shared<PoseNetPredictor>(std::make_shared<const model::PoseNet>(std::move(net).value()));
  EXPECT_TRUE(predictor->wants_intensity());
  const PointCloud room = MakeSyntheticRoom();
  auto renderer = std::make_shared<const render::DepthRenderer>(room);
  const Pose truth = RoomCamera({4, 3, 1.5}, 0.2);
  Frame frame;
  frame.camera = RoomCameraIntrinsics();
  frame.image = *RenderRoomImage(*renderer, frame.camera, truth);
  const Pose guess = PoseSampler(2).Perturb(truth, PerturbationRange::Paper());
  auto r = LearnedLocalizer(renderer, predictor).Localize(frame, guess);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_FALSE(r->iterations.empty());

  // The same room without intensity: a clear error, not a crash.
  PointCloud bare = room;
  bare.intensity.clear();
  auto no_intensity = LearnedLocalizer(std::make_shared<const render::DepthRenderer>(bare), predictor)
                          .Localize(frame, guess);
  ASSERT_FALSE(no_intensity.ok());
  EXPECT_THAT(no_intensity.message(), ::testing::HasSubstr("intensity"));
}

}  // namespace
}  // namespace camloc::localize
