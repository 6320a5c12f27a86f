#include "core/dataset/pair_sampler.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/io/image_io.h"
#include "tests/testing/testing.h"

namespace fs = std::filesystem;

namespace camloc::dataset {
namespace {

// A box room of points and two keyframes looking into it.
struct Scene {
  std::string dir;
  std::vector<Keyframe> keyframes;
  std::vector<std::shared_ptr<const render::DepthRenderer>> maps;
};

Scene MakeScene() {
  Scene s;
  s.dir = testing::MakeTempDir("camloc-pairs");
  auto map = std::make_shared<PointCloud>();
  for (double a = -10; a <= 10; a += 0.05)
    for (double b = -3; b <= 3; b += 0.05) {
      map->xyz.emplace_back(a, b, 12.0);   // far wall
      map->xyz.emplace_back(-6.0, b, a + 10);  // left wall
      map->xyz.emplace_back(6.0, b, a + 10);   // right wall
      for (int k = 0; k < 3; ++k) map->intensity.push_back(0.5f);
    }
  s.maps.push_back(std::make_shared<render::DepthRenderer>(map));
  const PinholeCamera cam(320, 320, 319.5, 239.5, 640, 480);
  for (int i = 0; i < 2; ++i) {
    Keyframe kf;
    kf.image_path = s.dir + "/" + std::to_string(i) + ".png";
    cv::Mat img(480, 640, CV_8UC3, cv::Scalar(30 + 50 * i, 120, 200));
    cv::rectangle(img, {100, 100}, {300, 300}, cv::Scalar(255, 255, 255), -1);
    EXPECT_TRUE(io::WriteImage(kf.image_path, img).ok());
    kf.world_from_camera = Pose::FromRollPitchYaw(0, 0.05 * i, 0, Eigen::Vector3d(0.5 * i, 0, 0));
    kf.camera = cam;
    s.keyframes.push_back(kf);
  }
  return s;
}

TEST(PairSamplerTest, LabelComposesBackToTheTruePose) {
  Scene s = MakeScene();
  PairSamplerOptions o;
  o.workers = 0;
  PairSampler sampler(s.keyframes, s.maps, o);
  for (int64_t i = 0; i < 20; ++i) {
    int k = -1;
    const Pose guess = sampler.Guess(i, &k);
    auto pair = sampler.MakePair(i);
    ASSERT_TRUE(pair.ok()) << pair.message();
    const Pose dP = Pose::FromRotationVector(pair->delta_r_rad, pair->delta_t_m);
    EXPECT_THAT(guess * dP, testing::PoseNear(s.keyframes[k].world_from_camera, 1e-9, 1e-12));
    // The guess is within the paper's range of the truth (in the camera frame).
    const PoseError e = ComputePoseError(guess, s.keyframes[k].world_from_camera);
    EXPECT_LE(e.trans_xyz.cwiseAbs().maxCoeff(), 0.5 + 1e-12);
    EXPECT_LE(RadToDeg(e.rot_rad), 5.0 * std::sqrt(3.0) + 1e-9);
    EXPECT_EQ(pair->rgb.size(), cv::Size(160, 120));
    EXPECT_EQ(pair->depth.size(), cv::Size(160, 120));
    EXPECT_GT(cv::countNonZero(pair->depth > 0), 500);
  }
  fs::remove_all(s.dir);
}

// Where a point given in the true camera's frame lies in the guess camera's normalised
// image (x/z, y/z) for delta = camera_true_from_camera_guess.
Eigen::Vector2d InGuessImage(const Pose& delta, const Eigen::Vector3d& p_true) {
  const Eigen::Vector3d p = delta.Inverse() * p_true;
  return {p.x() / p.z(), p.y() / p.z()};
}

TEST(PairSamplerTest, AmbiguousDeltaKeepsOneDepthInPlaceAndMovesTheOthers) {
  for (const Eigen::Vector3d shift : {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, -0.2, 0),
                                      Eigen::Vector3d(-0.25, 0.15, 0.1)}) {
    for (const double d : {3.0, 6.0, 15.0}) {
      const Pose delta = AmbiguousDelta(shift, d);
      EXPECT_TRUE(delta.translation().isApprox(shift));
      // The point at depth d on the optical axis stays on it (exactly for one axis; the two
      // turns composed leave a second-order term).
      const double tol = (shift.x() != 0 && shift.y() != 0) ? 2e-3 : 1e-12;
      EXPECT_LT(InGuessImage(delta, {0, 0, d}).norm(), tol) << shift.transpose() << " d " << d;
      // Nearer and farther points do move, in opposite directions (parallax).
      const Eigen::Vector2d near = InGuessImage(delta, {0, 0, d / 2}), far = InGuessImage(delta, {0, 0, 4 * d});
      EXPECT_GT(near.norm(), 0.2 * shift.head<2>().norm() / d);
      EXPECT_GT(far.norm(), 0.2 * shift.head<2>().norm() / d);
      EXPECT_LT(near.dot(far), 0);
    }
  }
  // Without the turn (an ordinary delta of the same shift) the point at depth d moves.
  EXPECT_GT(InGuessImage(Pose::FromRollPitchYaw(0, 0, 0, {0.3, 0, 0}), {0, 0, 6}).norm(), 0.04);
  // extra adds to the angles.
  const Pose e = AmbiguousDelta({0.3, 0, 0}, 6, {0.01, 0.02, 0.03});
  const Pose b = AmbiguousDelta({0.3, 0, 0}, 6);
  EXPECT_NEAR(ComputePoseError(e, b).rot_rad, Eigen::Vector3d(0.01, 0.02, 0.03).norm(), 2e-3);
}

TEST(PairSamplerTest, AmbiguousShareMakesThatShareOfGuessesAndLeavesTheOthers) {
  Scene s = MakeScene();
  PairSamplerOptions plain, amb;
  plain.workers = amb.workers = 0;
  plain.range = amb.range = PerturbationRange::Symmetric(0.25, 0);  // no rotation noise: exact turns
  amb.ambiguous_share = 0.5;
  amb.ambiguous_depth_min_m = 4;
  amb.ambiguous_depth_max_m = 8;
  PairSampler a(s.keyframes, s.maps, plain), b(s.keyframes, s.maps, amb);
  int ambiguous = 0;
  const int n = 400;
  for (int64_t i = 0; i < n; ++i) {
    int ka = -1, kb = -1;
    const Pose ga = a.Guess(i, &ka), gb = b.Guess(i, &kb);
    ASSERT_EQ(ka, kb);
    const Pose truth = s.keyframes[ka].world_from_camera;
    const Pose da = truth.Inverse() * ga, db = truth.Inverse() * gb;
    EXPECT_TRUE(da.translation().isApprox(db.translation(), 1e-12));  // the same shift
    if (ComputePoseError(ga, gb).rot_rad < 1e-12) continue;  // an ordinary guess: unchanged
    ++ambiguous;
    // A turned one keeps some depth in [4, 8] m straight ahead in place.
    const double d_x = db.translation().z() + db.translation().x() / std::tan(-ComputePoseError(gb, truth).rpy_rad[1]);
    EXPECT_GE(d_x, 4 - 1e-3);
    EXPECT_LE(d_x, 8 + 0.1);
    EXPECT_LT(InGuessImage(db, {0, 0, d_x}).x(), 1e-2);
  }
  EXPECT_GT(ambiguous, 0.4 * n);
  EXPECT_LT(ambiguous, 0.6 * n);
  PairSamplerOptions bad = amb;
  bad.ambiguous_share = 1.5;
  EXPECT_FALSE(bad.Check().ok());
  bad = amb;
  bad.ambiguous_depth_min_m = 0;
  EXPECT_FALSE(bad.Check().ok());
  fs::remove_all(s.dir);
}

TEST(PairSamplerTest, SameSeedSamePairsWithAnyWorkerCountAndSeek) {
  Scene s = MakeScene();
  PairSamplerOptions a, b;
  a.workers = 0;
  b.workers = 2;
  b.prefetch = 5;
  PairSampler sa(s.keyframes, s.maps, a), sb(s.keyframes, s.maps, b);
  std::vector<model::TrainingPair> pa, pb;
  ASSERT_TRUE(sa.Next(8, &pa).ok());
  ASSERT_TRUE(sb.Next(8, &pb).ok());
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(pa[i].delta_t_m, pb[i].delta_t_m);
    EXPECT_EQ(cv::norm(pa[i].rgb, pb[i].rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(pa[i].depth, pb[i].depth, cv::NORM_INF), 0.0);
  }
  // Seek back to pair 3: the stream repeats from there.
  ASSERT_TRUE(sb.Seek(3).ok());
  ASSERT_TRUE(sb.Next(2, &pb).ok());
  EXPECT_EQ(pb[0].delta_r_rad, pa[3].delta_r_rad);
  EXPECT_EQ(pb[1].delta_r_rad, pa[4].delta_r_rad);
  // Another seed gives other pairs.
  PairSamplerOptions c = a;
  c.seed = 99;
  PairSampler sc(s.keyframes, s.maps, c);
  std::vector<model::TrainingPair> pc;
  ASSERT_TRUE(sc.Next(1, &pc).ok());
  EXPECT_NE(pc[0].delta_t_m, pa[0].delta_t_m);
  EXPECT_EQ(sa.Size(), 2 * 50);
  fs::remove_all(s.dir);
}

TEST(PairSamplerTest, AugmentationChangesTheImageOnly) {
  Scene s = MakeScene();
  PairSamplerOptions on, off;
  on.workers = off.workers = 0;
  off.augmentation.enabled = false;
  PairSampler a(s.keyframes, s.maps, on), b(s.keyframes, s.maps, off);
  auto pa = a.MakePair(0), pb = b.MakePair(0);
  ASSERT_TRUE(pa.ok() && pb.ok());
  EXPECT_GT(cv::norm(pa->rgb, pb->rgb, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(pa->depth, pb->depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(pa->delta_t_m, pb->delta_t_m);
  fs::remove_all(s.dir);
}

TEST(PairSamplerTest, IntensityComesWithTheDepthWhenAsked) {
  Scene s = MakeScene();
  PairSamplerOptions o;
  o.workers = 0;
  auto plain = PairSampler(s.keyframes, s.maps, o).MakePair(3);
  ASSERT_TRUE(plain.ok()) << plain.message();
  EXPECT_TRUE(plain->intensity.empty());
  o.render.intensity = true;
  auto pair = PairSampler(s.keyframes, s.maps, o).MakePair(3);
  ASSERT_TRUE(pair.ok()) << pair.message();
  ASSERT_EQ(pair->intensity.size(), pair->depth.size());
  ASSERT_EQ(pair->intensity.type(), CV_32FC1);
  EXPECT_EQ(cv::countNonZero(pair->intensity == 0.5f), cv::countNonZero(pair->depth > 0));
  EXPECT_EQ(cv::norm(pair->depth, plain->depth, cv::NORM_INF), 0.0);  // the same depth
  // A map without intensity: the pair fails and says why.
  auto bare = std::make_shared<PointCloud>();
  bare->xyz = s.maps[0]->index().points().xyz;
  std::vector<std::shared_ptr<const render::DepthRenderer>> bare_maps{std::make_shared<render::DepthRenderer>(bare)};
  auto missing = PairSampler(s.keyframes, bare_maps, o).MakePair(3);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("intensity"), std::string::npos) << missing.message();
  fs::remove_all(s.dir);
}

TEST(PairSamplerTest, TrueDepthAsColourMapsInverseDepthToGrey) {
  cv::Mat depth(1, 6, CV_32FC1);
  depth.at<float>(0, 0) = 0.0f;  // no return
  depth.at<float>(0, 1) = 1.0f;  // nearer than 2 m: white
  depth.at<float>(0, 2) = 2.0f;
  depth.at<float>(0, 3) = 10.0f;
  depth.at<float>(0, 4) = 30.0f;
  depth.at<float>(0, 5) = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat bgr = TrueDepthAsColour(depth);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  const int expected[] = {0, 255, 255, 51, 17, 0};
  for (int x = 0; x < 6; ++x)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(bgr.at<cv::Vec3b>(0, x)[c], expected[x]) << "pixel " << x << " channel " << c;
}

TEST(PairSamplerTest, ColourFromTrueDepthIsTheMapSeenFromTheTruePose) {
  Scene s = MakeScene();
  PairSamplerOptions o;
  o.workers = 0;
  const auto image_pair = PairSampler(s.keyframes, s.maps, o).MakePair(5);
  o.colour_from_true_depth = true;
  PairSampler sampler(s.keyframes, s.maps, o);
  auto pair = sampler.MakePair(5);
  ASSERT_TRUE(pair.ok() && image_pair.ok()) << pair.message();
  int k = -1;
  sampler.Guess(5, &k);
  auto truth = s.maps[0]->Render(s.keyframes[k].camera.Rescaled(160, 120), s.keyframes[k].world_from_camera.Inverse(),
                                 o.render);
  ASSERT_TRUE(truth.ok()) << truth.message();
  EXPECT_EQ(cv::norm(pair->rgb, TrueDepthAsColour(truth->depth), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::countNonZero(truth->depth > 0), 500);
  // The depth and the label are those of the ordinary pair; only the colour input differs
  // (and it is not the guess's depth: the guess is off the true pose).
  EXPECT_EQ(cv::norm(pair->depth, image_pair->depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(pair->delta_t_m, image_pair->delta_t_m);
  EXPECT_GT(cv::norm(pair->rgb, TrueDepthAsColour(pair->depth), cv::NORM_L1), 0.0);
  fs::remove_all(s.dir);
}

TEST(PairSamplerTest, BadImageIsAClearError) {
  Scene s = MakeScene();
  s.keyframes[0].image_path = s.dir + "/missing.png";
  s.keyframes[1].image_path = s.dir + "/missing.png";
  PairSamplerOptions o;
  o.workers = 1;
  PairSampler sampler(s.keyframes, s.maps, o);
  std::vector<model::TrainingPair> pairs;
  const Status st = sampler.Next(2, &pairs);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("missing.png"), std::string::npos) << st.message();
  // Wrong size.
  Scene t = MakeScene();
  t.keyframes[0].camera = t.keyframes[0].camera.Rescaled(320, 240);
  t.keyframes[1].camera = t.keyframes[0].camera;
  PairSamplerOptions o2;
  o2.workers = 0;
  PairSampler s2(t.keyframes, t.maps, o2);
  auto p = s2.MakePair(0);
  EXPECT_FALSE(p.ok());
  EXPECT_NE(p.message().find("640x480"), std::string::npos) << p.message();
  fs::remove_all(s.dir);
  fs::remove_all(t.dir);
}

}  // namespace
}  // namespace camloc::dataset
