#include "core/localize/pose_predictor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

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
  const auto via = predictor.Predict(rgb, depths, {}, {Pose(), Pose()}, PinholeCamera(50, 50, 31.5, 23.5, 64, 48));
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

namespace camloc::localize {
namespace {

// Reads its "prediction" off the image: the bright pixels' offset (cx, cy) from the
// camera's principal point
// gives t = (cx, cy, brightness) and r = (0.1 cy, 0.1 cx, 0.2 cx), which is what a view
// of the mirrored world would give mirrored (x -> -x: t.x, r.y and r.z change sign), plus
// a constant bias that is not. Records the depths and guesses of each call.
class ImageReader : public PosePredictor {
 public:
  int input_width() const override { return 40; }
  int input_height() const override { return 30; }
  bool has_value() const override { return true; }
  std::string name() const override { return "image-reader"; }
  std::vector<Prediction> Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                  const std::vector<cv::Mat>&, const std::vector<Pose>& guesses,
                                  const PinholeCamera& camera) const override {
    cv::Mat grey;
    cv::extractChannel(rgb, grey, 0);
    cv::Mat bright = grey > 128;  // the background must not weigh in
    const cv::Moments mo = cv::moments(bright, true);
    const double cx = mo.m10 / mo.m00 - camera.cx, cy = mo.m01 / mo.m00 - camera.cy;
    depths_seen.push_back(depths.front().clone());
    images_seen.push_back(rgb.clone());
    guesses_seen.push_back(guesses.front());
    std::vector<Prediction> out(depths.size());
    for (auto& p : out) {
      p.delta_t_m = Eigen::Vector3d(cx, cy, cv::mean(grey)[0] / 100) + bias_t;
      p.delta_r_rad = Eigen::Vector3d(0.1 * cy, 0.1 * cx, 0.2 * cx) + bias_r;
      p.value = -cx * cx - calls;  // differs between the two calls
      p.has_value = true;
    }
    ++calls;
    return out;
  }
  Eigen::Vector3d bias_t{0, 0, 0}, bias_r{0, 0, 0};
  mutable int calls = 0;
  mutable std::vector<cv::Mat> depths_seen, images_seen;
  mutable std::vector<Pose> guesses_seen;
};

PinholeCamera ReaderCamera(double cx) { return PinholeCamera(30, 30, cx, 14.5, 40, 30); }

TEST(MirrorAveragingPredictor, KeepsWhatTheMirrorAgreesWithAndCancelsWhatItDoesNot) {
  cv::Mat rgb(30, 40, CV_8UC3, cv::Scalar(10, 10, 10));
  cv::rectangle(rgb, cv::Rect(28, 4, 6, 9), cv::Scalar(250, 250, 250), cv::FILLED);  // right and up
  cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(5.0f));
  depth(cv::Rect(0, 0, 10, 30)) = 2.0f;  // near on the left
  const Pose guess = Pose::FromRotationVector(Eigen::Vector3d(0.01, -0.02, 0.03), Eigen::Vector3d(1, 2, 3));

  auto reader = std::make_shared<ImageReader>();
  const PinholeCamera camera = ReaderCamera(19.5);  // centred: the mirror is the flip
  const auto plain = reader->Predict(rgb, {depth}, {}, {guess}, camera).front();
  ASSERT_GT(plain.delta_t_m.x(), 5.0);
  reader->calls = 0;
  reader->depths_seen.clear();
  reader->guesses_seen.clear();
  const MirrorAveragingPredictor mirrored(reader);
  EXPECT_EQ(mirrored.input_width(), 40);
  EXPECT_TRUE(mirrored.has_value());
  const auto both = mirrored.Predict(rgb, {depth}, {}, {guess}, camera).front();
  ASSERT_EQ(reader->calls, 2);
  // A view-consistent prediction survives the averaging unchanged.
  EXPECT_LT((both.delta_t_m - plain.delta_t_m).norm(), 1e-9);
  EXPECT_LT((both.delta_r_rad - plain.delta_r_rad).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(both.value, plain.value - 0.5);  // the mean of the two calls' values
  // The second call saw the flipped depth and the guess in the mirrored world.
  cv::Mat flipped;
  cv::flip(depth, flipped, 1);
  EXPECT_EQ(cv::norm(reader->depths_seen[1], flipped, cv::NORM_INF), 0.0);
  EXPECT_LT((reader->guesses_seen[1].translation() - Eigen::Vector3d(-1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((reader->guesses_seen[1].RotationVector() - Eigen::Vector3d(0.01, 0.02, -0.03)).norm(), 1e-12);

  // A bias of the network's own: its mirror-odd part (t.x, r.y, r.z) cancels, the rest stays.
  reader->bias_t = Eigen::Vector3d(0.1, 0.2, 0.3);
  reader->bias_r = Eigen::Vector3d(0.01, 0.02, 0.03);
  const auto biased = mirrored.Predict(rgb, {depth}, {}, {guess}, camera).front();
  EXPECT_LT((biased.delta_t_m - plain.delta_t_m - Eigen::Vector3d(0, 0.2, 0.3)).norm(), 1e-9);
  EXPECT_LT((biased.delta_r_rad - plain.delta_r_rad - Eigen::Vector3d(0.01, 0, 0)).norm(), 1e-9);
}

TEST(MirrorAveragingPredictor, MirrorsAboutAnOffCentrePrincipalPoint) {
  cv::Mat rgb(30, 40, CV_8UC3, cv::Scalar(10, 20, 30));
  rgb.col(39).setTo(cv::Scalar(1, 2, 3));  // the right edge column, to find it in the mirror
  cv::rectangle(rgb, cv::Rect(28, 4, 6, 9), cv::Scalar(250, 250, 250), cv::FILLED);
  cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(5.0f));
  depth(cv::Rect(0, 0, 10, 30)) = 2.0f;
  for (const double cx : {22.0, 17.0}) {  // 2 cx - 39 = +5 and -5 pixels
    SCOPED_TRACE(cx);
    const PinholeCamera camera = ReaderCamera(cx);
    auto reader = std::make_shared<ImageReader>();
    const auto plain = reader->Predict(rgb, {depth}, {}, {Pose()}, camera).front();
    const MirrorAveragingPredictor mirrored(reader);
    const auto both = mirrored.Predict(rgb, {depth}, {}, {Pose()}, camera).front();
    ASSERT_EQ(reader->calls, 3);
    // Mirrored about cx, the bright block's offset from it changes sign exactly (the
    // shift is a whole number of pixels here); a plain flip would leave t.x off by
    // (2 cx - 39) / 2 after the averaging.
    EXPECT_NEAR(both.delta_t_m.x(), plain.delta_t_m.x(), 1e-9);
    EXPECT_NEAR(both.delta_r_rad.y(), plain.delta_r_rad.y(), 1e-9);
    // What the second call saw: the flip moved by the shift, depth filled with no return,
    // colour with the edge next to the band.
    const int shift = static_cast<int>(std::lround(2 * cx - 39));
    const int n = std::abs(shift);
    cv::Mat flipped;
    cv::flip(depth, flipped, 1);
    const cv::Mat& seen = reader->depths_seen[2];
    const cv::Mat& seen_rgb = reader->images_seen[2];
    for (int u = 0; u < 40; ++u) {
      const int from = u - shift;  // column of the flip that lands on u
      if (from >= 0 && from < 40) {
        EXPECT_EQ(cv::norm(seen.col(u), flipped.col(from), cv::NORM_INF), 0.0) << "column " << u;
      } else {
        EXPECT_EQ(cv::countNonZero(seen.col(u)), 0) << "column " << u;
        const int edge = shift > 0 ? n : 39 - n;
        EXPECT_EQ(cv::norm(seen_rgb.col(u), seen_rgb.col(edge), cv::NORM_INF), 0.0) << "column " << u;
      }
    }
    // The original right edge column (flipped to column 0) sits at the shift, if in view.
    if (shift > 0) EXPECT_EQ(seen_rgb.at<cv::Vec3b>(0, shift), cv::Vec3b(1, 2, 3));
  }
}

TEST(MirrorAveragingPredictor, RefusesAPrincipalPointOutsideTheInput) {
  const MirrorAveragingPredictor mirrored(std::make_shared<ImageReader>());
  cv::Mat rgb(30, 40, CV_8UC3, cv::Scalar(250, 250, 250));
  cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(5.0f));
  EXPECT_THROW(mirrored.Predict(rgb, {depth}, {}, {Pose()}, ReaderCamera(80.0)), CheckError);
}

// Reads the cameras' turn off the image: a bright block drawn at `home` (its top-left
// pixel) in the unmoved image, found again wherever the shift put it. From its offset it
// knows the turn R of the cameras (as ShiftAveragingPredictor defines it) and predicts the
// fixed pose difference as it reads in the turned frames: R t, R r. Records the guesses.
class TurnReader : public PosePredictor {
 public:
  int input_width() const override { return 40; }
  int input_height() const override { return 30; }
  bool has_value() const override { return true; }
  std::string name() const override { return "turn-reader"; }
  std::vector<Prediction> Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths, const std::vector<cv::Mat>&,
                                  const std::vector<Pose>& guesses, const PinholeCamera& camera) const override {
    cv::Mat grey;
    cv::extractChannel(rgb, grey, 0);
    const cv::Rect found = cv::boundingRect(grey > 128);
    const double dx = found.x - home.x, dy = found.y - home.y;
    const Eigen::Matrix3d r =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(dx / camera.fx, dy / camera.fy, 1))
            .toRotationMatrix();
    shifts_seen.emplace_back(static_cast<int>(dx), static_cast<int>(dy));
    guesses_seen.push_back(guesses.front());
    depths_seen.push_back(depths.front().clone());
    std::vector<Prediction> out(depths.size());
    for (auto& p : out) {
      p.delta_t_m = r * t;
      p.delta_r_rad = r * rv;
      p.value = dx + 10 * dy;  // the mean over a symmetric pattern is 0
      p.has_value = true;
    }
    return out;
  }
  cv::Point home{18, 12};
  Eigen::Vector3d t{0.3, -0.1, 0.5}, rv{0.02, -0.03, 0.01};
  mutable std::vector<cv::Point> shifts_seen;
  mutable std::vector<Pose> guesses_seen;
  mutable std::vector<cv::Mat> depths_seen;
};

TEST(ShiftAveragingPredictor, TurnsEachPredictionBackBeforeTheMean) {
  auto reader = std::make_shared<TurnReader>();
  cv::Mat rgb(30, 40, CV_8UC3, cv::Scalar(10, 10, 10));
  rgb(cv::Rect(reader->home, cv::Size(4, 3))).setTo(cv::Scalar(250, 250, 250));
  cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(5.0f));
  const Pose guess = Pose::FromRotationVector(Eigen::Vector3d(0.01, -0.02, 0.03), Eigen::Vector3d(1, 2, 3));
  const PinholeCamera camera = ReaderCamera(19.5);  // f = 30 px: 6 px is a turn of 11 deg
  auto shifts = ShiftPattern("hv", 6);
  ASSERT_TRUE(shifts.ok()) << shifts.message();
  const ShiftAveragingPredictor averaged(reader, *shifts);
  EXPECT_EQ(averaged.input_width(), 40);
  const auto p = averaged.Predict(rgb, {depth}, {}, {guess}, camera).front();
  // Every call saw the block where its shift put it, the five of the pattern.
  const std::vector<cv::Point> expected = {{0, 0}, {6, 0}, {-6, 0}, {0, 6}, {0, -6}};
  EXPECT_EQ(reader->shifts_seen, expected);
  // Turned back, each call's prediction is the pose difference itself: so is the mean.
  EXPECT_LT((p.delta_t_m - reader->t).norm(), 1e-12);
  EXPECT_LT((p.delta_r_rad - reader->rv).norm(), 1e-12);
  EXPECT_NEAR(p.value, 0.0, 1e-12);
  // Without turning back, the 11-degree turns would leave the mean off by millimetres (their
  // first order cancels over the symmetric pattern, the second does not).
  Eigen::Vector3d naive = Eigen::Vector3d::Zero();
  for (const cv::Point& s : expected)
    naive += Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(s.x / 30.0, s.y / 30.0, 1))
                 .toRotationMatrix() * reader->t;
  EXPECT_GT((naive / 5 - reader->t).norm(), 0.005);
  // The guess handed on for the shift right is the guess turned with its camera; the depth
  // moved right, no return in the band it left.
  const Eigen::Matrix3d r =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.2, 0, 1)).toRotationMatrix();
  EXPECT_LT((reader->guesses_seen[1].rotation().toRotationMatrix() -
             guess.rotation().toRotationMatrix() * r.transpose()).norm(), 1e-12);
  EXPECT_LT((reader->guesses_seen[1].translation() - guess.translation()).norm(), 1e-12);
  EXPECT_EQ(cv::countNonZero(reader->depths_seen[1].colRange(0, 6)), 0);
  EXPECT_EQ(cv::countNonZero(reader->depths_seen[1].colRange(6, 40)), 34 * 30);
}

TEST(ShiftAveragingPredictor, MovedImagesAreWhatTheTurnedCameraSees) {
  // The claim the averaging rests on, checked with the renderer: the depth rendered at a
  // pose and moved by (dx, dy) is, nearly, the depth rendered with the camera turned
  // by R (world_from_camera R^T); turned the other way it is not.
  auto renderer = std::make_shared<const render::DepthRenderer>(MakeSyntheticRoom());
  const PinholeCamera camera = RoomCameraIntrinsics();
  const Pose pose = RoomCamera({4, 3, 1.5}, 0.4);
  const auto at = [&](const Pose& world_from_camera) {
    auto r = renderer->Render(camera, world_from_camera.Inverse());
    EXPECT_TRUE(r.ok()) << r.message();
    return r->depth;
  };
  const cv::Mat base = at(pose);
  for (const cv::Point s : {cv::Point(3, 0), cv::Point(0, -3)}) {
    SCOPED_TRACE(testing::Message() << s.x << "," << s.y);
    cv::Mat moved;
    const cv::Mat t = (cv::Mat_<double>(2, 3) << 1, 0, s.x, 0, 1, s.y);
    cv::warpAffine(base, moved, t, base.size(), cv::INTER_NEAREST,
                   cv::BORDER_CONSTANT, cv::Scalar::all(0));
    const auto mean_difference = [&](int sign) {
      const Eigen::Matrix3d r = Eigen::Quaterniond::FromTwoVectors(
                                    Eigen::Vector3d::UnitZ(),
                                    Eigen::Vector3d(sign * s.x / camera.fx, sign * s.y / camera.fy, 1))
                                    .toRotationMatrix();
      const cv::Mat turned = at(Pose(Eigen::Matrix3d(pose.rotation().toRotationMatrix() * r.transpose()),
                                     pose.translation()));
      const cv::Mat both = (moved > 0) & (turned > 0);
      cv::Mat diff;
      cv::absdiff(moved, turned, diff);
      return cv::mean(diff, both)[0];
    };
    // (The room's 5 cm point grid leaves about a centimetre of difference even so.)
    const double right = mean_difference(1), wrong = mean_difference(-1), unturned = mean_difference(0);
    EXPECT_LT(right, 0.02);
    EXPECT_LT(right, 0.5 * unturned);
    EXPECT_GT(wrong, unturned);
  }
}

TEST(ShiftPattern, NamesItsShiftsAndRefusesOthers) {
  auto h = ShiftPattern("h", 2);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(*h, (std::vector<cv::Point>{{0, 0}, {2, 0}, {-2, 0}}));
  EXPECT_EQ(ShiftPattern("hv", 2)->size(), 5u);
  EXPECT_FALSE(ShiftPattern("diagonal", 2).ok());
  EXPECT_FALSE(ShiftPattern("h", 0).ok());
}

TEST(MakeTranslationPredictor, MirrorsByDefault) {
  auto net = model::PoseNet::Create(SmallConfig(model::Architecture::kEnforceNet));
  ASSERT_TRUE(net.ok()) << net.message();
  auto shared = std::make_shared<const model::PoseNet>(std::move(net).value());
  const auto mirrored = MakeTranslationPredictor(shared);
  const auto plain = MakeTranslationPredictor(shared, /*mirror=*/false);
  EXPECT_NE(dynamic_cast<const MirrorAveragingPredictor*>(mirrored.get()), nullptr);
  ASSERT_NE(dynamic_cast<const PoseNetPredictor*>(plain.get()), nullptr);
  EXPECT_EQ(&dynamic_cast<const PoseNetPredictor*>(plain.get())->net(), shared.get());
  EXPECT_EQ(mirrored->input_width(), 64);
  // Shifts wrap the mirror; the unshifted input alone adds nothing.
  const auto shifted = MakeTranslationPredictor(shared, true, {{0, 0}, {2, 0}, {-2, 0}});
  ASSERT_NE(dynamic_cast<const ShiftAveragingPredictor*>(shifted.get()), nullptr);
  EXPECT_EQ(dynamic_cast<const ShiftAveragingPredictor*>(shifted.get())->shifts().size(), 3u);
  EXPECT_NE(dynamic_cast<const MirrorAveragingPredictor*>(MakeTranslationPredictor(shared, true, {{0, 0}}).get()),
            nullptr);
}

}  // namespace
}  // namespace camloc::localize
