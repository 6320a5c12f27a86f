#include "core/localize/learned_localizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <random>

#include "core/geometry/perturb.h"
#include "core/localize/synthetic_room.h"
#include "tests/testing/testing.h"

namespace camloc::localize {
namespace {

using camloc::testing::PoseNear;

// Error of a guess as the oracle's value sees it: metres + radians.
double GuessError(const Pose& guess, const Pose& truth) {
  const PoseError e = ComputePoseError(guess, truth);
  return e.trans_m + e.rot_rad;
}

// Knows the true pose: predicts dP = guess^-1 * truth, spoiled by an error of
// `relative_noise` times the guess error (plus a small absolute part), and a value of
// -GuessError. Records what it was given.
class OraclePredictor : public PosePredictor {
 public:
  OraclePredictor(const Pose& truth, bool with_value, double relative_noise = 0.2, uint64_t seed = 3)
      : truth_(truth), with_value_(with_value), relative_noise_(relative_noise), rng_(seed) {}
  int input_width() const override { return 160; }
  int input_height() const override { return 120; }
  bool has_value() const override { return with_value_; }
  std::string name() const override { return "oracle"; }
  std::vector<Prediction> Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                  const std::vector<cv::Mat>& intensities, const std::vector<Pose>& guesses,
                                  const PinholeCamera& camera) const override {
    std::lock_guard<std::mutex> lock(mu_);
    ++calls_;
    EXPECT_EQ(camera.width, 160);
    EXPECT_EQ(camera.height, 120);
    EXPECT_EQ(depths.size(), guesses.size());
    EXPECT_TRUE(intensities.empty()) << "no intensity was asked for";
    EXPECT_EQ(rgb.type(), CV_8UC3);
    EXPECT_EQ(rgb.cols, 160);
    EXPECT_EQ(rgb.rows, 120);
    std::vector<Prediction> out;
    for (size_t i = 0; i < guesses.size(); ++i) {
      EXPECT_EQ(depths[i].type(), CV_32FC1);
      EXPECT_EQ(depths[i].cols, 160);
      EXPECT_EQ(depths[i].rows, 120);
      EXPECT_GT(cv::countNonZero(depths[i]), 160 * 120 / 4) << "the room should fill the view";
      const Pose exact = guesses[i].Inverse() * truth_;
      const double err = GuessError(guesses[i], truth_);
      PoseSampler s(rng_());
      const double tn = relative_noise_ * err + 0.002, rn = RadToDeg(relative_noise_ * err) + 0.02;
      const Pose noisy = exact * s.SampleDelta(PerturbationRange::Symmetric(tn / std::sqrt(3.0), rn / std::sqrt(3.0)));
      Prediction p;
      p.delta_t_m = noisy.translation();
      p.delta_r_rad = noisy.RotationVector();
      p.has_value = with_value_;
      p.value = with_value_ ? -err : 0;
      out.push_back(p);
    }
    return out;
  }
  int calls() const { return calls_; }

 private:
  Pose truth_;
  bool with_value_;
  double relative_noise_;
  mutable std::mt19937_64 rng_;
  mutable std::mutex mu_;
  mutable int calls_ = 0;
};

// Predicts no correction; records how many depth pixels have a return, and asks for the
// given splat radius.
class SplatRecorder : public PosePredictor {
 public:
  explicit SplatRecorder(int splat) : splat_(splat) {}
  int input_width() const override { return 160; }
  int input_height() const override { return 120; }
  bool has_value() const override { return false; }
  std::string name() const override { return "splat-recorder"; }
  int depth_splat_px() const override { return splat_; }
  std::vector<Prediction> Predict(const cv::Mat&, const std::vector<cv::Mat>& depths, const std::vector<cv::Mat>&,
                                  const std::vector<Pose>&, const PinholeCamera&) const override {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& d : depths) returns_ = std::max(returns_, cv::countNonZero(d > 0));
    return std::vector<Prediction>(depths.size());
  }
  int returns() const { return returns_; }

 private:
  int splat_;
  mutable std::mutex mu_;
  mutable int returns_ = 0;
};

class LearnedLocalizerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    renderer_ = std::make_shared<const render::DepthRenderer>(MakeSyntheticRoom());
  }
  static void TearDownTestSuite() { renderer_.reset(); }

  Frame MakeFrame(const Pose& truth, int64_t index = 0) {
    Frame f;
    f.camera = RoomCameraIntrinsics();
    auto image = RenderRoomImage(*renderer_, f.camera, truth);
    EXPECT_TRUE(image.ok()) << image.message();
    f.image = *image;
    f.index = index;
    return f;
  }
  static Pose Truth(int i) {
    return RoomCamera({3.0 + 0.2 * i, 2.5 + 0.1 * i, 1.4}, 0.6 * i);
  }

  static std::shared_ptr<const render::DepthRenderer> renderer_;
};
std::shared_ptr<const render::DepthRenderer> LearnedLocalizerTest::renderer_;

TEST_F(LearnedLocalizerTest, ConvergesFromThePaperRange) {
  PoseSampler sampler(11);
  for (int i = 0; i < 6; ++i) {
    const Pose truth = Truth(i);
    const Pose initial = sampler.Perturb(truth, PerturbationRange::Paper());
    auto oracle = std::make_shared<OraclePredictor>(truth, true);
    const LearnedLocalizer localizer(renderer_, oracle);
    auto r = localizer.Localize(MakeFrame(truth, i), initial);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_THAT(r->world_from_camera, PoseNear(truth, 0.3, 0.03)) << "frame " << i;
    EXPECT_EQ(r->method, "oracle");
    // The value of the estimate is its own (score_final): minus its error.
    EXPECT_NEAR(r->value, -GuessError(r->world_from_camera, truth), 1e-9);
  }
}

// The model's splat radius rules, not the options': a sparse map fills more pixels with it.
TEST_F(LearnedLocalizerTest, RendersWithTheModelsSplatRadius) {
  PointCloud sparse;
  const PointCloud& room = renderer_->index().points();
  for (size_t i = 0; i < room.size(); i += 40) sparse.xyz.push_back(room.xyz[i]);
  auto map = std::make_shared<const render::DepthRenderer>(sparse);
  const Pose truth = Truth(0);
  auto one = std::make_shared<SplatRecorder>(0), disk = std::make_shared<SplatRecorder>(2);
  LearnedLocalizerOptions o;
  o.render.splat_radius_px = 5;  // ignored: the predictor's radius is used
  ASSERT_TRUE(LearnedLocalizer(map, one, o).Localize(MakeFrame(truth), truth).ok());
  ASSERT_TRUE(LearnedLocalizer(map, disk, o).Localize(MakeFrame(truth), truth).ok());
  render::RenderOptions single = LearnedLocalizerOptions::DefaultRenderOptions();
  auto direct = map->Render(RoomCameraIntrinsics().Rescaled(160, 120), truth.Inverse(), single);
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ(one->returns(), cv::countNonZero(direct->depth > 0));
  EXPECT_GT(disk->returns(), 2 * one->returns());
}

TEST_F(LearnedLocalizerTest, ValuePicksTheBestCandidate) {
  const Pose truth = Truth(1);
  PoseSampler sampler(5);
  const Pose initial = sampler.Perturb(truth, PerturbationRange::Paper());
  LearnedLocalizerOptions o;
  o.num_candidates = 8;
  o.max_iterations = 4;
  o.stop_trans_m = 0;  // run every iteration
  o.stop_rot_deg = 0;
  o.spread_trans_m = 0.5;
  o.spread_rot_deg = 5;
  const LearnedLocalizer localizer(renderer_, std::make_shared<OraclePredictor>(truth, true, 0.5), o);
  auto r = localizer.Localize(MakeFrame(truth), initial);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->iterations.size(), 4u);
  int picked_other_than_current = 0;
  for (const auto& it : r->iterations) {
    ASSERT_EQ(it.candidates.size(), 8u);
    int best = 0;
    for (int j = 0; j < 8; ++j) {
      EXPECT_NEAR(it.candidates[j].value, -GuessError(it.candidates[j].world_from_camera, truth), 1e-9);
      if (GuessError(it.candidates[j].world_from_camera, truth) < GuessError(it.candidates[best].world_from_camera, truth))
        best = j;
    }
    EXPECT_EQ(it.chosen, best);
    EXPECT_DOUBLE_EQ(it.value, it.candidates[best].value);
    if (it.chosen != 0) ++picked_other_than_current;
  }
  // With a wide spread, some sampled candidate beats the current estimate at least once.
  EXPECT_GT(picked_other_than_current, 0);
}

TEST_F(LearnedLocalizerTest, WithoutValueItIsPlainIterativeRegression) {
  const Pose truth = Truth(2);
  PoseSampler sampler(6);
  const Pose initial = sampler.Perturb(truth, PerturbationRange::Paper());
  auto oracle = std::make_shared<OraclePredictor>(truth, false);
  LearnedLocalizerOptions o;
  o.num_candidates = 6;  // ignored: no value to choose by
  o.max_iterations = 5;
  EXPECT_EQ(o.EffectiveCandidates(false), 1);
  const LearnedLocalizer localizer(renderer_, oracle, o);
  auto r = localizer.Localize(MakeFrame(truth), initial);
  ASSERT_TRUE(r.ok()) << r.message();
  for (const auto& it : r->iterations) {
    ASSERT_EQ(it.candidates.size(), 1u);
    EXPECT_EQ(it.chosen, 0);
    EXPECT_TRUE(std::isnan(it.value));
  }
  EXPECT_FALSE(r->has_value());
  EXPECT_EQ(oracle->calls(), static_cast<int>(r->iterations.size()));  // no final scoring pass
  EXPECT_THAT(r->world_from_camera, PoseNear(truth, 0.3, 0.03));
}

// score_final: one more network pass for the final estimate's own value; without it (the
// stage before a refine stage) the value is the chosen candidate's and no pass is made.
TEST_F(LearnedLocalizerTest, ScoreFinalCostsOneNetworkPass) {
  const Pose truth = Truth(1);
  PoseSampler sampler(4);
  const Pose initial = sampler.Perturb(truth, PerturbationRange::Paper());
  LearnedLocalizerOptions o;
  o.num_candidates = 4;
  o.max_iterations = 2;
  o.stop_trans_m = 0;  // run every iteration
  o.stop_rot_deg = 0;
  for (const bool score : {true, false}) {
    o.score_final = score;
    auto oracle = std::make_shared<OraclePredictor>(truth, true);
    auto r = LearnedLocalizer(renderer_, oracle, o).Localize(MakeFrame(truth), initial);
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_EQ(r->iterations.size(), 2u);
    EXPECT_EQ(oracle->calls(), score ? 3 : 2) << score;
    EXPECT_EQ(r->evaluations, score ? 9 : 8) << score;
    if (!score) EXPECT_EQ(r->value, r->iterations.back().value);
  }
}

// correct_rotation = false: the oracle's translation is applied, its rotation is not, so
// the estimate keeps the initial guess's rotation and moves towards the truth's position.
TEST_F(LearnedLocalizerTest, TranslationOnlyCorrectionKeepsTheRotation) {
  const Pose truth = Truth(2);
  PoseSampler sampler(6);
  const Pose initial = sampler.Perturb(truth, PerturbationRange::Paper());
  LearnedLocalizerOptions o;
  o.num_candidates = 1;
  o.max_iterations = 1;
  o.correct_rotation = false;
  const LearnedLocalizer localizer(renderer_, std::make_shared<OraclePredictor>(truth, false, 0.0), o);
  auto r = localizer.Localize(MakeFrame(truth), initial);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->iterations.size(), 1u);
  const CandidateTrace& c = r->iterations[0].candidates[0];
  EXPECT_GT(c.delta.rotation().angularDistance(Eigen::Quaterniond::Identity()), 1e-3);  // predicted, not applied
  EXPECT_LT(r->world_from_camera.rotation().angularDistance(initial.rotation()), 1e-12);
  EXPECT_THAT(r->world_from_camera,
              PoseNear(initial * Pose(Eigen::Quaterniond::Identity(), c.delta.translation()), 1e-12, 1e-12));
  // With the rotation applied, the same prediction lands on the truth (the oracle's noise
  // is about 2 mm and 0.02 deg here).
  o.correct_rotation = true;
  auto full = LearnedLocalizer(renderer_, std::make_shared<OraclePredictor>(truth, false, 0.0), o)
                  .Localize(MakeFrame(truth), initial);
  ASSERT_TRUE(full.ok()) << full.message();
  EXPECT_THAT(full->world_from_camera, PoseNear(truth, 0.05, 0.005));  // deg, m
  EXPECT_GT(r->world_from_camera.rotation().angularDistance(truth.rotation()), 0.01);
}

// forward_only: of the oracle's translation only the forward (camera z) part is applied;
// the guess keeps its rotation and its sideways and vertical position in its own frame.
TEST_F(LearnedLocalizerTest, ForwardOnlyCorrectionAppliesTheForwardPartAlone) {
  const Pose truth = Truth(2);
  PoseSampler sampler(6);
  // Little rotation error (as after the Manhattan stage), so that the guess's forward axis
  // is the truth's.
  const Pose initial = sampler.Perturb(truth, PerturbationRange::Symmetric(0.3, 0.1));
  const LearnedLocalizerOptions o = LearnedLocalizerOptions().ForwardStage(0);
  const LearnedLocalizer localizer(renderer_, std::make_shared<OraclePredictor>(truth, false, 0.0), o);
  auto r = localizer.Localize(MakeFrame(truth), initial);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->iterations.size(), 1u);
  const Eigen::Vector3d t = r->iterations[0].candidates[0].delta.translation();
  ASSERT_GT(std::abs(t.x()), 0.01);  // a sideways and a vertical part were predicted ...
  ASSERT_GT(std::abs(t.y()), 0.01);
  ASSERT_GT(std::abs(t.z()), 0.01);
  const Pose moved = initial.Inverse() * r->world_from_camera;  // ... and only z applied
  EXPECT_LT(moved.rotation().angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_NEAR(moved.translation().x(), 0, 1e-12);
  EXPECT_NEAR(moved.translation().y(), 0, 1e-12);
  EXPECT_NEAR(moved.translation().z(), t.z(), 1e-12);
  // The forward error itself falls to the oracle's noise (about 2 mm), the others stay.
  const Eigen::Vector3d before = (truth.Inverse() * initial).translation(),
                        after = (truth.Inverse() * r->world_from_camera).translation();
  EXPECT_LT(std::abs(after.z()), std::min(0.01, 0.2 * std::abs(before.z())));
  EXPECT_GT(after.head<2>().norm(), 0.5 * before.head<2>().norm());
}

TEST_F(LearnedLocalizerTest, ForwardVerticalAppliesTheVerticalPartTooAndNotTheSideways) {
  const Pose truth = Truth(2);
  const Pose initial = PoseSampler(6).Perturb(truth, PerturbationRange::Symmetric(0.3, 0.1));
  const LearnedLocalizerOptions o = LearnedLocalizerOptions().ForwardStage(0, true, /*vertical=*/true);
  ASSERT_TRUE(o.forward_only && o.forward_vertical);
  const LearnedLocalizer localizer(renderer_, std::make_shared<OraclePredictor>(truth, false, 0.0), o);
  auto r = localizer.Localize(MakeFrame(truth), initial);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->iterations.size(), 1u);
  const Eigen::Vector3d t = r->iterations[0].candidates[0].delta.translation();
  ASSERT_GT(std::abs(t.x()), 0.01);
  ASSERT_GT(std::abs(t.y()), 0.01);
  const Pose moved = initial.Inverse() * r->world_from_camera;  // y and z applied, x not
  EXPECT_LT(moved.rotation().angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_NEAR(moved.translation().x(), 0, 1e-12);
  EXPECT_NEAR(moved.translation().y(), t.y(), 1e-12);
  EXPECT_NEAR(moved.translation().z(), t.z(), 1e-12);
  // The vertical and forward errors fall to the oracle's noise, the sideways one stays.
  const Eigen::Vector3d before = (truth.Inverse() * initial).translation(),
                        after = (truth.Inverse() * r->world_from_camera).translation();
  EXPECT_LT(after.tail<2>().norm(), std::min(0.015, 0.2 * before.tail<2>().norm()));
  EXPECT_NEAR(after.x(), before.x(), 0.01);
  // Without forward_only it is refused.
  LearnedLocalizerOptions bad = LearnedLocalizerOptions().TranslationStage(0);
  bad.forward_vertical = true;
  EXPECT_THAT(bad.Check().message(), ::testing::HasSubstr("forward_vertical needs forward_only"));
}

// One iteration with fusion `f`: the estimate and the candidates it came from.
IterationTrace OneFusedIteration(const std::shared_ptr<const render::DepthRenderer>& renderer, const Frame& frame,
                                 const Pose& truth, const Pose& initial, bool with_value, CandidateFusion f,
                                 double temperature) {
  LearnedLocalizerOptions o;
  o.num_candidates = 6;
  o.max_iterations = 1;
  o.fusion = f;
  o.value_temperature = temperature;
  const LearnedLocalizer localizer(renderer, std::make_shared<OraclePredictor>(truth, with_value, 0.5), o);
  auto r = localizer.Localize(frame, initial);
  EXPECT_TRUE(r.ok()) << r.message();
  if (!r.ok() || r->iterations.size() != 1) return {};
  EXPECT_THAT(r->world_from_camera, PoseNear(r->iterations[0].pose_after, 1e-12, 1e-12));
  return r->iterations[0];
}

TEST_F(LearnedLocalizerTest, MeanFusionAveragesEveryCandidatesCorrection) {
  const Pose truth = Truth(4);
  const Pose initial = PoseSampler(9).Perturb(truth, PerturbationRange::Paper());
  const Frame frame = MakeFrame(truth);
  // Mean fusion needs no value: all six candidates are evaluated anyway.
  const IterationTrace it = OneFusedIteration(renderer_, frame, truth, initial, false, CandidateFusion::kMean, 1.0);
  ASSERT_EQ(it.candidates.size(), 6u);
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const auto& c : it.candidates) t += c.corrected.translation() / 6.0;
  EXPECT_LT((it.pose_after.translation() - t).norm(), 1e-12);
  // The mean rotation is a better centre of the six than any one of them: the sum of its
  // squared angles to them is the smallest.
  auto spread = [&](const Pose& centre) {
    double sum = 0;
    for (const auto& c : it.candidates) {
      double dt, dr;
      PoseStep(centre, c.corrected, &dt, &dr);
      sum += dr * dr;
    }
    return sum;
  };
  for (const auto& c : it.candidates) EXPECT_LE(spread(it.pose_after), spread(c.corrected));
}

TEST_F(LearnedLocalizerTest, WeightedFusionGoesFromTheBestCandidateToTheMean) {
  const Pose truth = Truth(5);
  const Pose initial = PoseSampler(10).Perturb(truth, PerturbationRange::Paper());
  const Frame frame = MakeFrame(truth);
  // A cold temperature gives all the weight to the best candidate, a hot one none.
  const IterationTrace cold = OneFusedIteration(renderer_, frame, truth, initial, true, CandidateFusion::kValueWeighted, 1e-9);
  ASSERT_EQ(cold.candidates.size(), 6u);
  EXPECT_THAT(cold.pose_after, PoseNear(cold.candidates[cold.chosen].corrected, 1e-9, 1e-9));
  const IterationTrace hot = OneFusedIteration(renderer_, frame, truth, initial, true, CandidateFusion::kValueWeighted, 1e9);
  ASSERT_EQ(hot.candidates.size(), 6u);
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const auto& c : hot.candidates) t += c.corrected.translation() / 6.0;
  EXPECT_LT((hot.pose_after.translation() - t).norm(), 1e-6);
}

TEST_F(LearnedLocalizerTest, TraceIsCompleteAndConsistentWithTheResult) {
  const Pose truth = Truth(3);
  PoseSampler sampler(8);
  const Pose initial = sampler.Perturb(truth, PerturbationRange::Paper());
  LearnedLocalizerOptions o;
  o.max_iterations = 6;
  const LearnedLocalizer localizer(renderer_, std::make_shared<OraclePredictor>(truth, true), o);
  auto r = localizer.Localize(MakeFrame(truth), initial);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_FALSE(r->iterations.empty());
  ASSERT_LE(r->iterations.size(), 6u);
  EXPECT_THAT(r->initial, PoseNear(initial, 0, 0));
  EXPECT_THAT(r->iterations.front().pose_before, PoseNear(initial, 0, 0));
  // The last iteration's pose is the result, bit for bit.
  EXPECT_EQ(r->iterations.back().pose_after.translation(), r->world_from_camera.translation());
  EXPECT_EQ(r->iterations.back().pose_after.rotation().coeffs(), r->world_from_camera.rotation().coeffs());
  int evaluations = 0;
  for (size_t i = 0; i < r->iterations.size(); ++i) {
    const auto& it = r->iterations[i];
    evaluations += static_cast<int>(it.candidates.size());
    EXPECT_EQ(it.candidates.size(), 4u);
    EXPECT_THAT(it.candidates[0].world_from_camera, PoseNear(it.pose_before, 0, 0));
    for (const auto& c : it.candidates) {
      EXPECT_THAT(c.corrected, PoseNear(c.world_from_camera * c.delta, 1e-9, 1e-12));
      // Candidates lie within the spread (per axis, so within sqrt(3) times it overall).
      double t = 0, rdeg = 0;
      PoseStep(it.pose_before, c.world_from_camera, &t, &rdeg);
      EXPECT_LE(t, it.spread_trans_m * std::sqrt(3.0) + 1e-9);
      EXPECT_LE(rdeg, it.spread_rot_deg * std::sqrt(3.0) + 1e-9);
    }
    EXPECT_THAT(it.pose_after, PoseNear(it.candidates[it.chosen].corrected, 0, 0));
    double t = 0, rdeg = 0;
    PoseStep(it.pose_before, it.pose_after, &t, &rdeg);
    EXPECT_NEAR(it.step_trans_m, t, 1e-12);
    EXPECT_NEAR(it.step_rot_deg, rdeg, 1e-9);
    if (i > 0) {
      EXPECT_THAT(it.pose_before, PoseNear(r->iterations[i - 1].pose_after, 0, 0));
      EXPECT_NEAR(it.spread_trans_m, r->iterations[i - 1].spread_trans_m * o.spread_shrink, 1e-12);
    }
    EXPECT_GE(it.total_ms, it.render_ms + it.predict_ms - 1e-6);
  }
  EXPECT_EQ(r->evaluations, evaluations + 1);  // + the final scoring pass
  if (r->stop_reason == StopReason::kConverged) {
    EXPECT_LT(r->iterations.back().step_trans_m, o.stop_trans_m);
    EXPECT_LT(r->iterations.back().step_rot_deg, o.stop_rot_deg);
  } else {
    EXPECT_EQ(r->iterations.size(), 6u);
  }
  EXPECT_GE(r->total_ms, 0);
}

TEST_F(LearnedLocalizerTest, IsRepeatableAndSeededPerFrame) {
  const Pose truth = Truth(4);
  const Pose initial = PoseSampler(9).Perturb(truth, PerturbationRange::Paper());
  auto run = [&](uint64_t seed, int64_t index) {
    LearnedLocalizerOptions o;
    o.seed = seed;
    o.max_iterations = 1;
    const LearnedLocalizer localizer(renderer_, std::make_shared<OraclePredictor>(truth, true), o);
    auto r = localizer.Localize(MakeFrame(truth, index), initial);
    EXPECT_TRUE(r.ok()) << r.message();
    return r->iterations.at(0).candidates.at(1).world_from_camera;
  };
  EXPECT_THAT(run(1, 0), PoseNear(run(1, 0), 0, 0));
  EXPECT_FALSE(::testing::Matches(PoseNear(run(1, 0), 1e-6, 1e-9))(run(2, 0)));
  EXPECT_FALSE(::testing::Matches(PoseNear(run(1, 0), 1e-6, 1e-9))(run(1, 1)));
}

class CancelAfterFirst : public Progress {
 public:
  void Report(int64_t done, int64_t, const std::string&) override { reports_ = done; }
  bool Cancelled() const override { return reports_ >= 1; }
  int64_t reports_ = 0;
};

TEST_F(LearnedLocalizerTest, StopsWhenCancelledKeepingWhatIsDone) {
  const Pose truth = Truth(0);
  LearnedLocalizerOptions o;
  o.max_iterations = 5;
  o.stop_trans_m = o.stop_rot_deg = 0;
  const LearnedLocalizer localizer(renderer_, std::make_shared<OraclePredictor>(truth, true), o);
  CancelAfterFirst progress;
  auto r = localizer.Localize(MakeFrame(truth), PoseSampler(1).Perturb(truth, PerturbationRange::Paper()), &progress);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->stop_reason, StopReason::kCancelled);
  ASSERT_EQ(r->iterations.size(), 1u);
  EXPECT_THAT(r->world_from_camera, PoseNear(r->iterations[0].pose_after, 0, 0));
}

TEST_F(LearnedLocalizerTest, MismatchedInputsGiveClearErrors) {
  const Pose truth = Truth(0);
  auto oracle = std::make_shared<OraclePredictor>(truth, true);
  const LearnedLocalizer localizer(renderer_, oracle);
  Frame frame = MakeFrame(truth);

  Frame small = frame;
  small.camera = frame.camera.Rescaled(160, 120);
  auto r = localizer.Localize(small, truth);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("320x240"), std::string::npos) << r.message();
  EXPECT_NE(r.message().find("160x120"), std::string::npos) << r.message();

  Frame depth_image = frame;
  depth_image.image = cv::Mat(240, 320, CV_32FC1, cv::Scalar(1));
  r = localizer.Localize(depth_image, truth);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("8-bit"), std::string::npos) << r.message();

  Frame no_image = frame;
  no_image.image = cv::Mat();
  EXPECT_FALSE(localizer.Localize(no_image, truth).ok());

  Pose nan_pose = truth;
  nan_pose.set_translation(Eigen::Vector3d(std::nan(""), 0, 0));
  r = localizer.Localize(frame, nan_pose);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("not finite"), std::string::npos) << r.message();

  const LearnedLocalizer empty(std::make_shared<const render::DepthRenderer>(PointCloud{}), oracle);
  r = empty.Localize(frame, truth);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("empty"), std::string::npos) << r.message();
  EXPECT_EQ(oracle->calls(), 0);
}

TEST(LearnedLocalizerOptions, CheckNamesTheBadField) {
  LearnedLocalizerOptions o;
  EXPECT_TRUE(o.Check().ok());
  o.num_candidates = 0;
  EXPECT_NE(o.Check().message().find("num_candidates"), std::string::npos);
  o = {};
  o.spread_shrink = 0;
  EXPECT_NE(o.Check().message().find("spread_shrink"), std::string::npos);
  o = {};
  o.stop_trans_m = std::nan("");
  EXPECT_NE(o.Check().message().find("stop_trans_m"), std::string::npos);
  o = {};
  o.value_temperature = 0;
  EXPECT_NE(o.Check().message().find("value_temperature"), std::string::npos);
  for (auto f : {CandidateFusion::kBest, CandidateFusion::kMean, CandidateFusion::kValueWeighted})
    EXPECT_EQ(*ParseCandidateFusion(ToString(f)), f);
  EXPECT_NE(ParseCandidateFusion("median").message().find("best, mean or weighted"), std::string::npos);
  o = {};
  o.render.near_m = -1;
  EXPECT_NE(o.Check().message().find("render"), std::string::npos);
  EXPECT_THROW(LearnedLocalizer(nullptr, nullptr), CheckError);
}

// A refine stage keeps the first stage's rendering, threads and thresholds, takes its own
// candidates and iterations, and draws other candidates.
TEST(LearnedLocalizerOptions, RefineStageKeepsRenderingAndThresholds) {
  LearnedLocalizerOptions o;
  o.num_candidates = 8;
  o.max_iterations = 5;
  o.use_value = false;
  o.threads = 3;
  o.stop_trans_m = 0.02;
  o.render.far_m = 40;
  o.seed = 11;
  o.score_final = false;  // as the stage before a refine stage runs
  const LearnedLocalizerOptions r = o.RefineStage(2);
  EXPECT_EQ(r.num_candidates, 1);
  EXPECT_EQ(r.max_iterations, 2);
  EXPECT_TRUE(r.use_value);
  EXPECT_TRUE(r.score_final);  // the last stage's value is the chain's
  EXPECT_EQ(r.threads, 3);
  EXPECT_EQ(r.stop_trans_m, 0.02);
  EXPECT_EQ(r.render.far_m, 40);
  EXPECT_NE(r.seed, o.seed);
  EXPECT_TRUE(r.Check().ok());
  EXPECT_EQ(o.RefineStage(1, 4).num_candidates, 4);
  // A cascade: each stage its own candidates, only the last scores its final pose.
  const LearnedLocalizerOptions second = o.RefineStage(2, 1, 1), inner = o.RefineStage(2, 1, 0, /*last=*/false);
  EXPECT_NE(second.seed, r.seed);
  EXPECT_NE(second.seed, o.seed);
  EXPECT_EQ(inner.seed, r.seed);
  EXPECT_FALSE(inner.score_final);
  EXPECT_TRUE(second.score_final);
  EXPECT_EQ(r.EffectiveCandidates(true), 1);  // plain regression
}

TEST(LearnedLocalizerOptions, TranslationStageIsAOneIterationRefineStageWithoutRotation) {
  LearnedLocalizerOptions o;
  o.num_candidates = 8;
  o.threads = 3;
  o.seed = 11;
  ASSERT_TRUE(o.correct_rotation);
  for (bool last : {true, false}) {
    const LearnedLocalizerOptions t = o.TranslationStage(2, last), r = o.RefineStage(1, 1, 2, last);
    EXPECT_FALSE(t.correct_rotation);
    EXPECT_EQ(t.num_candidates, 1);
    EXPECT_EQ(t.max_iterations, 1);
    EXPECT_EQ(t.seed, r.seed);
    EXPECT_EQ(t.score_final, last);
    EXPECT_EQ(t.threads, 3);
    EXPECT_FALSE(t.forward_only);
    EXPECT_TRUE(t.Check().ok());
    // A forward stage is the same stage applying the forward translation alone.
    const LearnedLocalizerOptions f = o.ForwardStage(2, last);
    EXPECT_TRUE(f.forward_only);
    EXPECT_FALSE(f.correct_rotation);
    EXPECT_EQ(f.seed, t.seed);
    EXPECT_EQ(f.score_final, last);
    EXPECT_TRUE(f.Check().ok());
  }
  LearnedLocalizerOptions bad;
  bad.forward_only = true;  // with correct_rotation still true
  EXPECT_FALSE(bad.Check().ok());
  EXPECT_THAT(bad.Check().message(), ::testing::HasSubstr("forward_only"));
}

}  // namespace
}  // namespace camloc::localize
