#include "core/localize/nmi_localizer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/perturb.h"
#include "core/localize/synthetic_room.h"
#include "tests/testing/testing.h"

namespace camloc::localize {
namespace {

using camloc::testing::PoseNear;

class NmiLocalizerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    renderer_ = std::make_shared<const render::DepthRenderer>(MakeSyntheticRoom());
  }
  static void TearDownTestSuite() { renderer_.reset(); }
  static Frame MakeFrame(const Pose& truth) {
    Frame f;
    f.camera = RoomCameraIntrinsics();
    auto image = RenderRoomImage(*renderer_, f.camera, truth);
    EXPECT_TRUE(image.ok()) << image.message();
    f.image = *image;
    return f;
  }
  static std::shared_ptr<const render::DepthRenderer> renderer_;
};
std::shared_ptr<const render::DepthRenderer> NmiLocalizerTest::renderer_;

TEST_F(NmiLocalizerTest, ScoreIsHighestAtTheTruePose) {
  const Pose truth = RoomCamera({4, 3, 1.5}, 0.3);
  const Frame frame = MakeFrame(truth);
  const NmiLocalizer localizer(renderer_);
  EXPECT_EQ(localizer.channel(), NmiChannel::kIntensity);
  auto at_truth = localizer.Score(frame, truth);
  ASSERT_TRUE(at_truth.ok()) << at_truth.message();
  EXPECT_GT(*at_truth, 1.2);
  EXPECT_LE(*at_truth, 2.0);
  for (const Pose& delta : {Pose::FromRollPitchYaw(0, 0, 0, {0.2, 0, 0}), Pose::FromRollPitchYaw(0, 0, 0, {0, 0.2, 0}),
                            Pose::FromRollPitchYaw(0, DegToRad(2), 0, {0, 0, 0}),
                            Pose::FromRollPitchYaw(DegToRad(2), 0, 0, {0, 0, 0})}) {
    auto off = localizer.Score(frame, truth * delta);
    ASSERT_TRUE(off.ok()) << off.message();
    EXPECT_LT(*off, *at_truth);
  }
}

TEST_F(NmiLocalizerTest, ImprovesAPerturbedPose) {
  // Smaller than the defaults, to keep the test fast: 160 px wide, 3 x 100 evaluations.
  NmiLocalizerOptions o;
  o.compare_width = 160;
  o.max_evaluations_per_level = 100;
  const NmiLocalizer localizer(renderer_, o);
  PoseSampler sampler(21);
  double rot0 = 0, rot1 = 0;
  for (int i = 0; i < 3; ++i) {
    const Pose truth = RoomCamera({3.5 + 0.5 * i, 2.8, 1.5}, -0.4 + 0.9 * i);
    const Frame frame = MakeFrame(truth);
    const Pose initial = sampler.Perturb(truth, PerturbationRange::Symmetric(0.2, 3.0));
    auto r = localizer.Localize(frame, initial);
    ASSERT_TRUE(r.ok()) << r.message();
    const PoseError e0 = ComputePoseError(initial, truth), e1 = ComputePoseError(r->world_from_camera, truth);
    EXPECT_LT(e1.trans_m, 0.5 * e0.trans_m) << "frame " << i;
    EXPECT_GT(r->value, *localizer.Score(frame, initial)) << "frame " << i;
    rot0 += e0.rot_deg();
    rot1 += e1.rot_deg();
  }
  EXPECT_LT(rot1, 0.6 * rot0);
}

TEST_F(NmiLocalizerTest, TraceIsConsistentWithTheResult) {
  const Pose truth = RoomCamera({4, 3, 1.5}, 1.0);
  const Frame frame = MakeFrame(truth);
  const Pose initial = PoseSampler(4).Perturb(truth, PerturbationRange::Symmetric(0.2, 2.0));
  NmiLocalizerOptions o;
  o.levels = 2;
  o.max_evaluations_per_level = 60;
  const NmiLocalizer localizer(renderer_, o);
  auto r = localizer.Localize(frame, initial);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_FALSE(r->iterations.empty());
  EXPECT_EQ(r->method, "nmi");
  EXPECT_LE(r->evaluations, 2 * 60);
  EXPECT_EQ(r->iterations.back().pose_after.translation(), r->world_from_camera.translation());
  EXPECT_EQ(r->iterations.back().pose_after.rotation().coeffs(), r->world_from_camera.rotation().coeffs());
  EXPECT_THAT(r->iterations.front().pose_before, PoseNear(initial, 0, 0));
  double last = -1;
  for (size_t i = 0; i < r->iterations.size(); ++i) {
    const auto& it = r->iterations[i];
    if (i > 0) EXPECT_THAT(it.pose_before, PoseNear(r->iterations[i - 1].pose_after, 1e-9, 1e-12));
    ASSERT_FALSE(it.candidates.empty());
    EXPECT_EQ(it.chosen, 0);
    for (size_t j = 1; j < it.candidates.size(); ++j) EXPECT_GE(it.candidates[0].value, it.candidates[j].value);
    EXPECT_GE(it.value, last);  // the best score never drops
    last = it.value;
  }
  // The reported value is the score of the estimate.
  EXPECT_NEAR(r->value, *localizer.Score(frame, r->world_from_camera), 1e-12);
}

TEST_F(NmiLocalizerTest, DepthEdgesWorkOnAMapWithoutIntensity) {
  PointCloud plain = MakeSyntheticRoom();
  plain.intensity.clear();
  auto plain_renderer = std::make_shared<const render::DepthRenderer>(plain);
  const NmiLocalizer localizer(plain_renderer);
  EXPECT_EQ(localizer.channel(), NmiChannel::kDepthEdges);
  const Pose truth = RoomCamera({4, 3, 1.5}, 0.5);
  const Frame frame = MakeFrame(truth);  // the photo still has texture
  auto s = localizer.Score(frame, truth);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_GE(*s, 1.0);
  NmiLocalizerOptions o;
  o.channel = NmiChannel::kIntensity;
  const NmiLocalizer wrong(plain_renderer, o);
  auto r = wrong.Localize(frame, truth);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("intensity"), std::string::npos) << r.message();
}

TEST_F(NmiLocalizerTest, MismatchedInputsGiveClearErrors) {
  const NmiLocalizer localizer(renderer_);
  const Pose truth = RoomCamera({4, 3, 1.5}, 0);
  Frame frame = MakeFrame(truth);
  Frame bad = frame;
  bad.camera.width = 640;
  auto r = localizer.Localize(bad, truth);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("640x240"), std::string::npos) << r.message();
  Pose nan_pose;
  nan_pose.set_translation(Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0));
  EXPECT_FALSE(localizer.Localize(frame, nan_pose).ok());
  const NmiLocalizer empty(std::make_shared<const render::DepthRenderer>(PointCloud{}));
  r = empty.Localize(frame, truth);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("empty"), std::string::npos) << r.message();
}

TEST(NmiLocalizerOptions, CheckAndChannelNames) {
  NmiLocalizerOptions o;
  EXPECT_TRUE(o.Check().ok());
  o.levels = 0;
  EXPECT_NE(o.Check().message().find("levels"), std::string::npos);
  for (NmiChannel c : {NmiChannel::kAuto, NmiChannel::kIntensity, NmiChannel::kDepthEdges, NmiChannel::kBoth})
    EXPECT_EQ(*ParseNmiChannel(ToString(c)), c);
  EXPECT_FALSE(ParseNmiChannel("colour").ok());
}

}  // namespace
}  // namespace camloc::localize
