#include "core/localize/multi_start.h"

#include <algorithm>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/testing.h"

namespace camloc::localize {
namespace {

using camloc::testing::PoseNear;
using ::testing::HasSubstr;

const Pose kTruth(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY())), {4, 1, -2});

// Reaches the truth from starts within `capture_m` of it; from farther it ends stuck at a
// place of its own (the start moved 3 m up), as a localizer caught by a wrong view does.
// Records its starts; fails when told to. With `leak` > 0 a caught run ends short of the
// truth by that fraction of its start's offset (translation and rotation vector), as a
// network's reading depends on where it looks from.
class Basin : public Localizer {
 public:
  explicit Basin(double capture_m) : capture_m_(capture_m) {}
  mutable std::vector<Pose> starts;
  int fail_at = -1;  // the run (0-based) that fails
  double leak = 0;

  Pose End(const Pose& start) const {
    if (!Caught(start)) return start * Pose(Eigen::Quaterniond::Identity(), {0, -3, 0});
    const Pose d = kTruth.Inverse() * start;
    const Eigen::AngleAxisd aa(d.rotation());
    return kTruth * Pose(Eigen::Quaterniond(Eigen::AngleAxisd(leak * aa.angle(), aa.axis())), leak * d.translation());
  }

  Result<LocalizationResult> Localize(const Frame&, const Pose& initial, Progress*) const override {
    starts.push_back(initial);
    if (static_cast<int>(starts.size()) - 1 == fail_at) return Result<LocalizationResult>::Error("rendering failed");
    LocalizationResult r;
    r.method = "basin";
    r.initial = initial;
    const bool caught = Caught(initial);
    r.world_from_camera = End(initial);
    IterationTrace it;
    it.pose_before = initial;
    it.pose_after = r.world_from_camera;
    r.iterations.push_back(it);
    r.value = caught ? -0.1 : -0.05;  // the value prefers the wrong end, as V can
    r.evaluations = 4;
    r.total_ms = 2;
    r.stop_reason = StopReason::kConverged;
    return r;
  }
  std::string name() const override { return "basin"; }
  bool Caught(const Pose& p) const { return (p.translation() - kTruth.translation()).norm() < capture_m_; }

 private:
  double capture_m_;
};

Pose FarGuess() { return kTruth * Pose(Eigen::Quaterniond::Identity(), {2.0, 0, 0.4}); }

Frame FrameAt(int64_t index) {
  Frame f;
  f.index = index;
  return f;
}

TEST(MultiStartLocalizer, OneStartIsTheLocalizerItself) {
  auto basin = std::make_shared<Basin>(2.0);
  MultiStartOptions o;
  o.starts = 1;
  MultiStartLocalizer ms(basin, o);
  auto r = ms.Localize(FrameAt(3), FarGuess());
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(basin->starts.size(), 1u);
  EXPECT_THAT(basin->starts[0], PoseNear(FarGuess(), 1e-12, 1e-12));
  EXPECT_THAT(r->world_from_camera, PoseNear(FarGuess() * Pose(Eigen::Quaterniond::Identity(), {0, -3, 0}), 1e-9, 1e-9));
  EXPECT_EQ(r->agreeing_starts, 1);
  EXPECT_EQ(r->start_spread_m, 0.0);
  EXPECT_EQ(r->evaluations, 4);
}

TEST(MultiStartLocalizer, TheStartsThatAgreeWinOverTheGuessAndTheValue) {
  auto basin = std::make_shared<Basin>(2.0);
  MultiStartOptions o;
  o.starts = 9;
  o.spread_trans_m = 0.8;
  o.spread_rot_deg = 5;
  o.seed = 4;
  MultiStartLocalizer ms(basin, o);
  auto r = ms.Localize(FrameAt(7), FarGuess());
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(basin->starts.size(), 9u);
  // Start 0 is the guess (stuck: 2.04 m from the truth); the others lie within the spread.
  EXPECT_THAT(basin->starts[0], PoseNear(FarGuess(), 1e-12, 1e-12));
  EXPECT_FALSE(basin->Caught(basin->starts[0]));
  int caught = 0;
  for (size_t s = 1; s < 9; ++s) {
    const Pose d = FarGuess().Inverse() * basin->starts[s];
    EXPECT_LE(d.translation().cwiseAbs().maxCoeff(), 0.8 + 1e-12) << s;
    EXPECT_LE(d.rotation().angularDistance(Eigen::Quaterniond::Identity()) * 180 / M_PI, 5 * std::sqrt(3.0) + 1e-9) << s;
    caught += basin->Caught(basin->starts[s]) ? 1 : 0;
  }
  ASSERT_GE(caught, 2) << "this seed must put two starts in the basin for the test to mean anything";
  EXPECT_THAT(r->world_from_camera, PoseNear(kTruth, 1e-9, 1e-9));
  EXPECT_EQ(r->agreeing_starts, caught);
  EXPECT_THAT(r->initial, PoseNear(FarGuess(), 1e-12, 1e-12));
  // The chosen run's trace and value; evaluations and times of all nine.
  ASSERT_EQ(r->iterations.size(), 1u);
  EXPECT_THAT(r->iterations[0].pose_after, PoseNear(kTruth, 1e-9, 1e-9));
  EXPECT_TRUE(basin->Caught(r->iterations[0].pose_before));
  EXPECT_DOUBLE_EQ(r->value, -0.1);
  EXPECT_EQ(r->evaluations, 9 * 4);
  EXPECT_DOUBLE_EQ(r->total_ms, 9 * 2.0);
  // The spread: the median distance of the other eight ends (the caught ones at the truth,
  // the stuck ones 3 m from their starts) from the estimate.
  std::vector<double> others;
  bool skipped_self = false;
  for (const Pose& start : basin->starts) {
    const Pose end = basin->Caught(start) ? kTruth : start * Pose(Eigen::Quaterniond::Identity(), {0, -3, 0});
    const double d = (end.translation() - kTruth.translation()).norm();
    if (d == 0 && !skipped_self) {
      skipped_self = true;  // the chosen end itself
      continue;
    }
    others.push_back(d);
  }
  ASSERT_EQ(others.size(), 8u);
  std::sort(others.begin(), others.end());
  EXPECT_NEAR(r->start_spread_m, 0.5 * (others[3] + others[4]), 1e-9);
}

TEST(MultiStartLocalizer, TheMeanFusionAveragesTheAgreeingEndsAndLeavesTheOthersOut) {
  auto basin = std::make_shared<Basin>(2.0);
  basin->leak = 0.02;  // caught ends within about 3 cm of the truth, apart by their starts
  MultiStartOptions o;
  o.starts = 16;
  o.spread_trans_m = 0.8;
  o.spread_rot_deg = 5;
  o.seed = 4;
  o.fusion = StartFusion::kMean;
  auto r = MultiStartLocalizer(basin, o).Localize(FrameAt(7), FarGuess());
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(basin->starts.size(), 16u);
  // The oracle: the mean of the caught runs' ends (the stuck ones lie metres away).
  std::vector<Pose> caught_ends;
  for (const Pose& s : basin->starts)
    if (basin->Caught(s)) caught_ends.push_back(basin->End(s));
  ASSERT_GE(caught_ends.size(), 3u) << "this seed must put three starts in the basin";
  ASSERT_LT(caught_ends.size(), 16u) << "and one outside it";
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d rv = Eigen::Vector3d::Zero();  // small turns: their rotation vectors average
  for (const Pose& e : caught_ends) {
    t += e.translation();
    const Eigen::AngleAxisd aa((kTruth.Inverse() * e).rotation());
    rv += aa.angle() * aa.axis();
  }
  t /= static_cast<double>(caught_ends.size());
  rv /= static_cast<double>(caught_ends.size());
  const Pose want(kTruth.rotation() * Eigen::Quaterniond(Eigen::AngleAxisd(rv.norm(), rv.normalized())), t);
  EXPECT_THAT(r->world_from_camera, PoseNear(want, 1e-6, 1e-9));  // deg, m
  EXPECT_EQ(r->agreeing_starts, static_cast<int>(caught_ends.size()));
  // Nearer the truth than any single end is on average, and than the chosen one.
  double mean_single = 0;
  for (const Pose& e : caught_ends) mean_single += (e.translation() - kTruth.translation()).norm();
  mean_single /= static_cast<double>(caught_ends.size());
  EXPECT_LT((r->world_from_camera.translation() - kTruth.translation()).norm(), mean_single);
  // One more iteration: from the chosen end to the mean, the agreeing ends its candidates.
  ASSERT_EQ(r->iterations.size(), 2u);
  const IterationTrace& fused = r->iterations.back();
  EXPECT_EQ(fused.stage, -1);
  EXPECT_THAT(fused.pose_before, PoseNear(r->iterations[0].pose_after, 0, 0));
  EXPECT_THAT(fused.pose_after, PoseNear(r->world_from_camera, 0, 0));
  ASSERT_EQ(fused.candidates.size(), caught_ends.size());
  ASSERT_GE(fused.chosen, 0);
  ASSERT_LT(fused.chosen, static_cast<int>(fused.candidates.size()));
  EXPECT_THAT(fused.candidates[static_cast<size_t>(fused.chosen)].world_from_camera, PoseNear(fused.pose_before, 0, 0));
  for (const auto& c : fused.candidates) EXPECT_TRUE(basin->Caught(c.world_from_camera));
  double step_t = 0, step_r = 0;
  PoseStep(fused.pose_before, fused.pose_after, &step_t, &step_r);
  EXPECT_DOUBLE_EQ(fused.step_trans_m, step_t);
  EXPECT_GT(step_t, 0.0);
  // The chosen fusion on the same runs keeps the chosen end.
  o.fusion = StartFusion::kChosen;
  auto chosen = MultiStartLocalizer(std::make_shared<Basin>(*basin), o).Localize(FrameAt(7), FarGuess());
  ASSERT_TRUE(chosen.ok());
  EXPECT_EQ(chosen->iterations.size(), 1u);
  EXPECT_THAT(chosen->world_from_camera, PoseNear(fused.pose_before, 1e-12, 1e-12));
  EXPECT_EQ(ParseStartFusion("mean").value(), StartFusion::kMean);
  EXPECT_EQ(ToString(*ParseStartFusion("chosen")), "chosen");
  EXPECT_THAT(ParseStartFusion("median").message(), HasSubstr("expected chosen or mean"));
}

TEST(MultiStartLocalizer, StartsAreSeededByTheSeedAndTheFrame) {
  auto starts_of = [](uint64_t seed, int64_t frame) {
    auto basin = std::make_shared<Basin>(2.0);
    MultiStartOptions o;
    o.starts = 4;
    o.seed = seed;
    MultiStartLocalizer ms(basin, o);
    EXPECT_TRUE(ms.Localize(FrameAt(frame), FarGuess()).ok());
    return basin->starts;
  };
  const auto a = starts_of(1, 5), b = starts_of(1, 5), c = starts_of(1, 6), d = starts_of(2, 5);
  ASSERT_EQ(a.size(), 4u);
  for (size_t s = 0; s < 4; ++s) EXPECT_THAT(a[s], PoseNear(b[s], 0, 0)) << s;
  EXPECT_GT((a[1].translation() - c[1].translation()).norm(), 1e-6);
  EXPECT_GT((a[1].translation() - d[1].translation()).norm(), 1e-6);
}

TEST(MultiStartLocalizer, AFailedRunNamesItsStartAndBadOptionsAreRefused) {
  auto basin = std::make_shared<Basin>(2.0);
  basin->fail_at = 2;
  MultiStartOptions o;
  o.starts = 4;
  MultiStartLocalizer ms(basin, o);
  auto r = ms.Localize(FrameAt(0), FarGuess());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("start 3 of 4: rendering failed"));
  Pose nan_pose = FarGuess();
  nan_pose.set_translation(Eigen::Vector3d(std::nan(""), 0, 0));
  EXPECT_FALSE(ms.Localize(FrameAt(0), nan_pose).ok());

  MultiStartOptions bad;
  bad.starts = 0;
  EXPECT_THAT(bad.Check().message(), HasSubstr("starts must be in 1..64"));
  bad = MultiStartOptions();
  bad.radius_m = 0;
  EXPECT_THAT(bad.Check().message(), HasSubstr("radius"));
  bad = MultiStartOptions();
  bad.spread_trans_m = -1;
  EXPECT_FALSE(bad.Check().ok());
}

}  // namespace
}  // namespace camloc::localize
