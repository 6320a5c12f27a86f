// Known answers for the evo-compatible metrics. Every expected number is derived in the
// comments from the construction of the trajectories, not copied from a run.
#include "core/eval/trajectory_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/testing/testing.h"

namespace camloc::eval {
namespace {

using Pairs = std::vector<std::pair<size_t, size_t>>;

Trajectory Stamped(const std::vector<double>& stamps) {
  Trajectory t;
  for (double s : stamps) t.Add(s, Pose());
  return t;
}

// A wiggly random trajectory with 3-D extent, so Umeyama is well conditioned.
Trajectory RandomTrajectory(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Trajectory t;
  for (size_t i = 0; i < n; ++i) t.Add(0.1 * static_cast<double>(i), testing::RandomPose(rng, 20.0));
  return t;
}

Trajectory Transformed(const Trajectory& t, const Similarity& s) {
  Trajectory out = t;
  out.poses = ApplySimilarity(s, t.poses);
  return out;
}

Similarity MakeSimilarity(double yaw_deg, const Eigen::Vector3d& t, double scale) {
  Similarity s;
  s.rotation = Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.translation = t;
  s.scale = scale;
  return s;
}

// --- association ---------------------------------------------------------------------------

TEST(AssociationTest, OffsetsAndGaps) {
  // Reference at 0..9 s; the estimate 4 ms late, missing 3 s and 4 s, plus a stray 20 s.
  Trajectory ref = Stamped({0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  Trajectory est = Stamped({0.004, 1.004, 2.004, 5.004, 6.004, 7.004, 8.004, 9.004, 20});
  auto a = Associate(ref, est, 0.01);
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(a->ref_ids, (std::vector<size_t>{0, 1, 2, 5, 6, 7, 8, 9}));
  EXPECT_EQ(a->est_ids, (std::vector<size_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(a->max_pairs, 9u);
  // 4 ms is beyond a 3 ms tolerance.
  EXPECT_FALSE(Associate(ref, est, 0.003).ok());
}

TEST(AssociationTest, TimeOffsetIsAddedToTheEstimate) {
  Trajectory ref = Stamped({10, 11, 12});
  Trajectory est = Stamped({15, 16, 17});
  auto none = Associate(ref, est, 0.01);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.message().find("no matching timestamps"), std::string::npos) << none.message();
  auto a = Associate(ref, est, 0.01, -5.0);
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(a->ref_ids, (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(a->est_ids, (std::vector<size_t>{0, 1, 2}));
  // With the estimate longer the reference is the one matched: the sign must hold too.
  est.Add(18, Pose());
  a = Associate(ref, est, 0.01, -5.0);
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(a->est_ids, (std::vector<size_t>{0, 1, 2}));
}

TEST(AssociationTest, ShorterTrajectoryIsMatchedAsEvoDoes) {
  // Equal counts: each estimate stamp takes its nearest reference stamp, so reference 0
  // is used twice and reference 1 not at all.
  Trajectory ref = Stamped({0, 1, 2});
  Trajectory est = Stamped({0.005, 0.006, 2.0});
  auto a = Associate(ref, est, 0.01);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->ref_ids, (std::vector<size_t>{0, 0, 2}));
  EXPECT_EQ(a->est_ids, (std::vector<size_t>{0, 1, 2}));
  // Estimate longer: now each reference stamp takes its nearest estimate stamp.
  est.Add(3.0, Pose());
  a = Associate(ref, est, 0.01);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->ref_ids, (std::vector<size_t>{0, 2}));
  EXPECT_EQ(a->est_ids, (std::vector<size_t>{0, 2}));
}

TEST(AssociationTest, DuplicatesAndTiesTakeTheFirstIndex) {
  // numpy.argmin returns the first of equal minima.
  auto m = MatchingTimeIndices({1.0}, {0.0, 1.0, 1.0, 2.0}, 0.01);
  EXPECT_EQ(m.second, (std::vector<size_t>{1}));
  m = MatchingTimeIndices({0.5}, {0.0, 1.0}, 1.0);  // both 0.5 away
  EXPECT_EQ(m.second, (std::vector<size_t>{0}));
  m = MatchingTimeIndices({0.5, 0.5}, {0.0, 0.0, 1.0, 1.0}, 1.0);
  EXPECT_EQ(m.first, (std::vector<size_t>{0, 1}));
  EXPECT_EQ(m.second, (std::vector<size_t>{0, 0}));
  m = MatchingTimeIndices({0.9}, {2.0, 0.0, 1.0}, 0.5);  // unsorted second list
  EXPECT_EQ(m.second, (std::vector<size_t>{2}));
}

TEST(AssociationTest, FastSearchAgreesWithBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> tick(0, 40);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> s1, s2;
    for (int i = 0; i < 30; ++i) s1.push_back(0.01 * tick(rng) + 1e9);  // large, epoch-like
    for (int i = 0; i < 25; ++i) s2.push_back(0.01 * tick(rng) + 1e9);
    std::sort(s2.begin(), s2.end());  // duplicates stay
    const double max_diff = 0.015, offset = trial % 2 ? 0.003 : 0.0;
    const auto fast = MatchingTimeIndices(s1, s2, max_diff, offset);
    std::vector<size_t> ids1, ids2;
    for (size_t i = 0; i < s1.size(); ++i) {
      size_t best = 0;
      for (size_t k = 1; k < s2.size(); ++k)
        if (std::abs((s2[k] + offset) - s1[i]) < std::abs((s2[best] + offset) - s1[i])) best = k;
      if (std::abs((s2[best] + offset) - s1[i]) <= max_diff) {
        ids1.push_back(i);
        ids2.push_back(best);
      }
    }
    ASSERT_EQ(fast.first, ids1) << "trial " << trial;
    ASSERT_EQ(fast.second, ids2) << "trial " << trial;
  }
}

TEST(AssociationTest, KittiWithoutStampsPairsByIndex) {
  Trajectory ref = Stamped({0, 1, 2});
  Trajectory est = Stamped({7, 8, 9});
  ref.has_stamps = est.has_stamps = false;
  ref.stamps.clear();
  est.stamps.clear();
  auto a = Associate(ref, est);
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_TRUE(a->by_index);
  EXPECT_EQ(a->est_ids, (std::vector<size_t>{0, 1, 2}));
  est.poses.pop_back();
  a = Associate(ref, est);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.message().find("paired by index"), std::string::npos) << a.message();
  EXPECT_NE(a.message().find("3 poses"), std::string::npos) << a.message();
  EXPECT_NE(a.message().find("estimate 2"), std::string::npos) << a.message();
}

TEST(AssociationTest, BadInput) {
  EXPECT_FALSE(Associate(Trajectory(), Stamped({1})).ok());
  Trajectory bad = Stamped({0, std::nan(""), 2});
  auto a = Associate(Stamped({0, 1, 2}), bad);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.message().find("pose 1"), std::string::npos) << a.message();
}

// --- Umeyama ----------------------------------------------------------------------------

TEST(UmeyamaTest, RecoversAKnownSimilarity) {
  const Trajectory est = RandomTrajectory(30, 11);
  const Similarity truth = MakeSimilarity(37.0, Eigen::Vector3d(4, -2, 7), 1.7);
  std::vector<Eigen::Vector3d> x, y;
  for (const Pose& p : est.poses) {
    x.push_back(p.translation());
    y.push_back(truth.scale * truth.rotation * p.translation() + truth.translation);
  }
  auto s = UmeyamaAlignment(x, y, true);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_NEAR(s->scale, 1.7, 1e-12);
  EXPECT_LT((s->rotation - truth.rotation).norm(), 1e-12);
  EXPECT_LT((s->translation - truth.translation).norm(), 1e-10);
  auto r = UmeyamaAlignment(x, y, false);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->scale, 1.0);
  EXPECT_LT((r->rotation - truth.rotation).norm(), 1e-12);  // rotation is scale-independent
}

TEST(UmeyamaTest, NeverReturnsAReflection) {
  const Trajectory est = RandomTrajectory(20, 5);
  std::vector<Eigen::Vector3d> x, y;
  for (const Pose& p : est.poses) {
    x.push_back(p.translation());
    y.push_back(Eigen::Vector3d(-p.translation().x(), p.translation().y(), p.translation().z()));
  }
  auto s = UmeyamaAlignment(x, y, true);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->rotation.determinant(), 1.0, 1e-12);
}

TEST(UmeyamaTest, DegeneratePointsFail) {
  std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_FALSE(UmeyamaAlignment(line, line, false).ok());
  std::vector<Eigen::Vector3d> two{{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(UmeyamaAlignment(two, two, true).ok());
  EXPECT_FALSE(UmeyamaAlignment({}, {}, false).ok());
  // Three points span a plane: rank 2 is enough.
  std::vector<Eigen::Vector3d> plane{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_TRUE(UmeyamaAlignment(plane, plane, true).ok());
}

// --- APE ----------------------------------------------------------------------------------

TEST(ApeTest, KnownErrorBeforeAndZeroAfterAlignment) {
  const Trajectory ref = RandomTrajectory(20, 1);
  // est = T * ref with T a rotation of 10 deg about (1,2,3) and a translation.
  const Similarity T = MakeSimilarity(10.0, Eigen::Vector3d(0.3, -0.4, 1.2), 1.0);
  const Trajectory est = Transformed(ref, T);
  MetricOptions o;
  o.relation = PoseRelation::kRotationDeg;
  auto r = ComputeApe(ref, est, o);
  ASSERT_TRUE(r.ok()) << r.message();
  // E = est^-1 ref = ref^-1 T^-1 ref: a conjugate of T^-1, so every angle is 10 deg.
  EXPECT_EQ(r->errors.size(), 20u);
  EXPECT_NEAR(r->stats.mean, 10.0, 1e-9);
  EXPECT_NEAR(r->stats.rmse, 10.0, 1e-9);
  EXPECT_NEAR(r->stats.std, 0.0, 1e-9);
  EXPECT_NEAR(r->stats.sse, 20 * 100.0, 1e-6);

  for (Alignment a : {Alignment::kSE3, Alignment::kSim3, Alignment::kOrigin}) {
    o.alignment = a;
    for (PoseRelation rel : {PoseRelation::kTranslation, PoseRelation::kRotationDeg, PoseRelation::kFull}) {
      o.relation = rel;
      auto z = ComputeApe(ref, est, o);
      ASSERT_TRUE(z.ok()) << z.message();
      EXPECT_LT(z->stats.max, 1e-8) << ToString(a) << " " << ToString(rel);
    }
  }
  // The alignment found is T^-1 (est back onto ref).
  o.alignment = Alignment::kSE3;
  auto z = ComputeApe(ref, est, o);
  EXPECT_LT((z->alignment.rotation - T.rotation.transpose()).norm(), 1e-10);
}

TEST(ApeTest, PureTranslationOffset) {
  const Trajectory ref = RandomTrajectory(8, 2);
  Similarity T;
  T.translation = Eigen::Vector3d(0.3, -0.4, 0);  // |t| = 0.5 m
  auto r = ComputeApe(ref, Transformed(ref, T), MetricOptions{});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->stats.rmse, 0.5, 1e-12);
  EXPECT_NEAR(r->stats.median, 0.5, 1e-12);
  EXPECT_NEAR(r->stats.min, 0.5, 1e-12);
  EXPECT_NEAR(r->stats.sse, 8 * 0.25, 1e-12);
  EXPECT_EQ(r->title, "APE w.r.t. translation part (m), not aligned");
}

TEST(ApeTest, Sim3NeedsScale) {
  const Trajectory ref = RandomTrajectory(25, 3);
  const Trajectory est = Transformed(ref, MakeSimilarity(-20.0, Eigen::Vector3d(1, 2, 3), 2.5));
  MetricOptions o;
  o.alignment = Alignment::kSE3;
  auto se3 = ComputeApe(ref, est, o);
  ASSERT_TRUE(se3.ok());
  EXPECT_GT(se3->stats.rmse, 1.0);  // a rigid fit cannot undo a 2.5x scale of a 20 m cloud
  o.alignment = Alignment::kSim3;
  auto sim3 = ComputeApe(ref, est, o);
  ASSERT_TRUE(sim3.ok());
  EXPECT_LT(sim3->stats.max, 1e-9);
  EXPECT_NEAR(sim3->alignment.scale, 1 / 2.5, 1e-12);
}

TEST(ApeTest, Sim3ResidualIsTheKnownNoise) {
  // est positions x at +-a e1, +-b e2, +-c e3; ref = S(x) + n with noise v on the e1 pair
  // and -v on the e2 pair. Then sum n = 0 and sum n (x - mean)^T = 0, so the covariance is
  // s R diag(var) and Umeyama recovers S exactly: the residuals are |v| on 4 of 6 poses.
  const Similarity S = MakeSimilarity(25.0, Eigen::Vector3d(-3, 1, 2), 0.8);
  const Eigen::Vector3d v(0.03, -0.04, 0.12);  // |v| = 0.13 m
  const std::vector<Eigen::Vector3d> xs{{3, 0, 0}, {-3, 0, 0}, {0, 2, 0}, {0, -2, 0}, {0, 0, 1}, {0, 0, -1}};
  const std::vector<Eigen::Vector3d> ns{v, v, -v, -v, {0, 0, 0}, {0, 0, 0}};
  Trajectory ref, est;
  for (size_t i = 0; i < xs.size(); ++i) {
    est.Add(double(i), Pose(Eigen::Quaterniond::Identity(), xs[i]));
    ref.Add(double(i), Pose(Eigen::Quaterniond(S.rotation), S.scale * S.rotation * xs[i] + S.translation + ns[i]));
  }
  MetricOptions o;
  o.alignment = Alignment::kSim3;
  auto r = ComputeApe(ref, est, o);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_NEAR(r->alignment.scale, 0.8, 1e-12);
  EXPECT_NEAR(r->stats.rmse, 0.13 * std::sqrt(4.0 / 6.0), 1e-12);
  EXPECT_NEAR(r->stats.mean, 0.13 * 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(r->stats.median, 0.13, 1e-12);  // sorted 0 0 .13 .13 .13 .13: middle pair
  EXPECT_NEAR(r->stats.max, 0.13, 1e-12);
  EXPECT_NEAR(r->stats.min, 0.0, 1e-12);
  EXPECT_NEAR(r->stats.sse, 4 * 0.0169, 1e-12);
  // std: mean m = 0.13 * 2/3; population variance = 0.13^2 * (2/3) (1/3).
  EXPECT_NEAR(r->stats.std, 0.13 * std::sqrt(2.0 / 9.0), 1e-12);
  // Rotations are recovered too: the angle error is zero.
  o.relation = PoseRelation::kRotationDeg;
  EXPECT_LT(ComputeApe(ref, est, o)->stats.max, 1e-9);
}

TEST(ApeTest, RotationPartAndFullTransformation) {
  // ref: identity rotation at p; est: Rz(theta) at p + d. E = est^-1 ref has angle theta
  // and translation -Rz^T d: ||R - I||_F = 2 sqrt(2) sin(theta / 2), full adds |d|^2.
  const double theta = DegToRad(30.0);
  const Eigen::Vector3d d(0.2, 0.1, -0.2);  // |d| = 0.3
  Trajectory ref, est;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p(i, 2.0 * i, 0.5);
    ref.Add(i, Pose(Eigen::Quaterniond::Identity(), p));
    est.Add(i, Pose::FromRollPitchYaw(0, 0, theta, p + d));
  }
  MetricOptions o;
  o.relation = PoseRelation::kRotationPart;
  const double rot_part = 2 * std::sqrt(2.0) * std::sin(theta / 2);
  EXPECT_NEAR(ComputeApe(ref, est, o)->stats.mean, rot_part, 1e-12);
  o.relation = PoseRelation::kFull;
  EXPECT_NEAR(ComputeApe(ref, est, o)->stats.mean, std::sqrt(rot_part * rot_part + 0.09), 1e-12);
  o.relation = PoseRelation::kRotationRad;
  EXPECT_NEAR(ComputeApe(ref, est, o)->stats.max, theta, 1e-12);
  o.relation = PoseRelation::kTranslation;
  EXPECT_NEAR(ComputeApe(ref, est, o)->stats.max, 0.3, 1e-12);
}

// --- RPE ----------------------------------------------------------------------------------

// ref: positions (i, 0, 0), identity rotation. est: the same shifted by e_i along y and
// rotated by theta_i about z. With Q_rel = trans(j - i) and P_rel = P_i^-1 P_j, the error
// E = Q_rel^-1 P_rel has rotation Rz(theta_j - theta_i).
struct RpeFixture {
  Trajectory ref, est;
  RpeFixture(const std::vector<double>& e, const std::vector<double>& theta_deg) {
    for (size_t i = 0; i < e.size(); ++i) {
      ref.Add(double(i), Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(double(i), 0, 0)));
      est.Add(double(i), Pose::FromRollPitchYaw(0, 0, DegToRad(theta_deg[i]), Eigen::Vector3d(double(i), e[i], 0)));
    }
  }
};

TEST(RpeTest, TranslationDriftKnownAnswer) {
  // No rotation: E = trans(0, e_j - e_i, 0).
  RpeFixture f({0, 0.1, 0.1, -0.2, 0}, {0, 0, 0, 0, 0});
  MetricOptions o;
  auto r = ComputeRpe(f.ref, f.est, o);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->pairs, (Pairs{{0, 1}, {1, 2}, {2, 3}, {3, 4}}));
  ASSERT_EQ(r->errors.size(), 4u);
  EXPECT_NEAR(r->errors[0], 0.1, 1e-12);
  EXPECT_NEAR(r->errors[1], 0.0, 1e-12);
  EXPECT_NEAR(r->errors[2], 0.3, 1e-12);
  EXPECT_NEAR(r->errors[3], 0.2, 1e-12);
  EXPECT_NEAR(r->stats.sse, 0.01 + 0.09 + 0.04, 1e-12);
  EXPECT_NEAR(r->stats.median, 0.15, 1e-12);
  EXPECT_EQ(r->stamps, (std::vector<double>{1, 2, 3, 4}));
  // delta 2 frames: pairs (0,2), (2,4): |0.1 - 0| and |0 - 0.1|.
  o.delta = 2;
  r = ComputeRpe(f.ref, f.est, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->pairs, (Pairs{{0, 2}, {2, 4}}));
  EXPECT_NEAR(r->stats.mean, 0.1, 1e-12);
  // all pairs with delta 2: (0,2) (1,3) (2,4).
  o.all_pairs = true;
  r = ComputeRpe(f.ref, f.est, o);
  EXPECT_EQ(r->pairs, (Pairs{{0, 2}, {1, 3}, {2, 4}}));
  EXPECT_NEAR(r->errors[1], 0.3, 1e-12);
}

TEST(RpeTest, RotationDriftKnownAnswer) {
  RpeFixture f({0, 0, 0, 0}, {0, 2, 7, 4});
  MetricOptions o;
  o.relation = PoseRelation::kRotationDeg;
  auto r = ComputeRpe(f.ref, f.est, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->errors.size(), 3u);
  EXPECT_NEAR(r->errors[0], 2.0, 1e-9);
  EXPECT_NEAR(r->errors[1], 5.0, 1e-9);
  EXPECT_NEAR(r->errors[2], 3.0, 1e-9);
  EXPECT_NEAR(r->stats.rmse, std::sqrt((4.0 + 25.0 + 9.0) / 3), 1e-9);
}

TEST(RpeTest, RigidMotionOfTheWholeEstimateGivesZero) {
  const Trajectory ref = RandomTrajectory(15, 9);
  const Trajectory est = Transformed(ref, MakeSimilarity(50.0, Eigen::Vector3d(5, 5, -1), 1.0));
  MetricOptions o;
  for (PoseRelation rel : {PoseRelation::kTranslation, PoseRelation::kRotationDeg, PoseRelation::kFull,
                           PoseRelation::kPointDistance}) {
    o.relation = rel;
    auto r = ComputeRpe(ref, est, o);
    ASSERT_TRUE(r.ok());
    EXPECT_LT(r->stats.max, 1e-9) << ToString(rel);
  }
  // A scaled copy has RPE unless Sim(3) alignment undoes the scale.
  const Trajectory scaled = Transformed(ref, MakeSimilarity(0.0, Eigen::Vector3d(0, 0, 0), 2.0));
  o.relation = PoseRelation::kTranslation;
  auto r = ComputeRpe(ref, scaled, o);
  // Translation of E = the relative motion's translation, doubled minus itself.
  EXPECT_NEAR(r->errors[0], (ref.poses[0].Inverse() * ref.poses[1]).translation().norm(), 1e-9);
  o.alignment = Alignment::kSim3;
  EXPECT_LT(ComputeRpe(ref, scaled, o)->stats.max, 1e-9);
}

TEST(RpeTest, PairsByPathFollowEvo) {
  std::vector<Pose> poses;
  for (int i = 0; i < 10; ++i) poses.emplace_back(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i, 0, 0));
  // Kept indices are where the path since the last kept one reaches delta: 2, 4, 6, 8.
  auto p = PairsByPath(poses, 2.0, 0.0, false);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(*p, (Pairs{{2, 4}, {4, 6}, {6, 8}}));
  p = PairsByPath(poses, 2.5, 0.0, false);  // kept 3, 6, 9
  EXPECT_EQ(*p, (Pairs{{3, 6}, {6, 9}}));
  p = PairsByPath(poses, 2.0, 0.2, true);  // every i with a pose 2 m further on
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->size(), 8u);
  EXPECT_EQ(p->front(), (std::pair<size_t, size_t>{0, 2}));
  EXPECT_EQ(p->back(), (std::pair<size_t, size_t>{7, 9}));
  EXPECT_FALSE(PairsByPath(poses, 50.0, 0.0, false).ok());

  RpeFixture f({0, 0.1, 0.1, -0.2, 0}, {0, 0, 0, 0, 0});
  MetricOptions o;
  o.delta_unit = DeltaUnit::kMetres;
  o.delta = 1.0;
  // The estimate's steps are >= 1 m, so indices 1..4 are kept: pairs (1,2) (2,3) (3,4).
  auto r = ComputeRpe(f.ref, f.est, o);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->pairs, (Pairs{{1, 2}, {2, 3}, {3, 4}}));
  EXPECT_NEAR(r->stats.max, 0.3, 1e-12);
}

TEST(RpeTest, OptionErrors) {
  RpeFixture f({0, 0, 0}, {0, 0, 0});
  MetricOptions o;
  o.delta = 5;
  auto r = ComputeRpe(f.ref, f.est, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("empty index list"), std::string::npos) << r.message();
  o.delta = 1.5;
  EXPECT_FALSE(ComputeRpe(f.ref, f.est, o).ok());
  o.delta = 1;
  o.t_max_diff_s = -1;
  EXPECT_FALSE(ComputeRpe(f.ref, f.est, o).ok());
}

TEST(MetricNamesTest, RoundTrip) {
  for (const char* n : {"trans", "rot-deg", "rot-rad", "rot-part", "full", "point-distance"})
    EXPECT_EQ(ToString(*ParsePoseRelation(n)), n);
  for (const char* n : {"none", "se3", "sim3", "origin"}) EXPECT_EQ(ToString(*ParseAlignment(n)), n);
  EXPECT_FALSE(ParseAlignment("umeyama").ok());
  EXPECT_EQ(*ParseDeltaUnit("m"), DeltaUnit::kMetres);
  EXPECT_FALSE(ParseDeltaUnit("s").ok());
}

}  // namespace
}  // namespace camloc::eval
