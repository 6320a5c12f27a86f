// Regression against evo's definitions on a fixture pair (tests/data/eval): a 60-pose
// reference and a 54-pose estimate that is 2 ms late, misses every tenth pose, carries
// ~5 cm position noise and is moved by a Sim(3) (30 deg about z, scale 1.7).
//
// The expected numbers were produced by a line-by-line pure-Python port of evo's
// sync.associate_trajectories, geometry.umeyama_alignment, PosePath3D.align/align_origin,
// metrics.APE/RPE, filters.filter_pairs_by_index/_path and PE.get_statistic (numpy was not
// available to run evo itself); evo prints them with the same definitions.
#include <gtest/gtest.h>

#include "core/eval/trajectory_metrics.h"
#include "core/io/trajectory_io.h"
#include "tests/testing/testing.h"

namespace camloc::eval {
namespace {

struct Expected {
  const char* what;
  bool rpe;
  Alignment alignment;
  PoseRelation relation;
  double delta;
  DeltaUnit unit;
  size_t n;
  double rmse, mean, median, std, min, max, sse;
};

void ExpectRelNear(double actual, double expected, const std::string& what) {
  // Agreement to far better than evo's 6 printed significant digits.
  EXPECT_NEAR(actual, expected, 1e-8 * std::max(std::abs(expected), 1e-3)) << what;
}

TEST(EvoFixtureTest, MatchesEvoDefinitions) {
  auto ref = io::ReadTrajectory(testing::TestDataPath("eval/gt.tum"), io::TrajectoryFormat::kTum);
  auto est = io::ReadTrajectory(testing::TestDataPath("eval/est.tum"), io::TrajectoryFormat::kTum);
  ASSERT_TRUE(ref.ok()) << ref.message();
  ASSERT_TRUE(est.ok()) << est.message();
  const Expected cases[] = {
      {"ape none trans", false, Alignment::kNone, PoseRelation::kTranslation, 1, DeltaUnit::kFrames, 54,
       17.330190326582176, 15.405127005460777, 15.007116189250379, 7.938359950341473, 3.6206652452074986,
       29.2183738652709, 16218.11682480037},
      {"ape se3 trans", false, Alignment::kSE3, PoseRelation::kTranslation, 1, DeltaUnit::kFrames, 54,
       6.070731780722297, 5.252361886342961, 5.223891635239189, 3.044089185349785, 0.11879346327237658,
       10.252438873925449, 1990.1043550874722},
      {"ape sim3 trans", false, Alignment::kSim3, PoseRelation::kTranslation, 1, DeltaUnit::kFrames, 54,
       0.06158964514501628, 0.056016236146643784, 0.05727334237865439, 0.025602063921732275,
       0.002302805828977875, 0.12410902602024305, 0.20483735701080752},
      {"ape origin trans", false, Alignment::kOrigin, PoseRelation::kTranslation, 1, DeltaUnit::kFrames, 54,
       11.914954036515349, 10.254524723882763, 10.210588552360083, 6.067194770200683, 0.0,
       20.455248495290814, 7666.171003382763},
      {"ape sim3 rot-deg", false, Alignment::kSim3, PoseRelation::kRotationDeg, 1, DeltaUnit::kFrames, 54,
       0.037508645586018394, 0.03750864558601839, 0.037508645585116754, 0.0, 0.03750864552329764,
       0.037508645634131615, 0.075972518659667},
      {"ape sim3 full", false, Alignment::kSim3, PoseRelation::kFull, 1, DeltaUnit::kFrames, 54,
       0.06159660316391087, 0.05602950871129213, 0.057280825050161806, 0.02558975722635043,
       0.0024819440432097746, 0.12411247911166691, 0.20488364215194502},
      {"rpe none trans 1 frames", true, Alignment::kNone, PoseRelation::kTranslation, 1, DeltaUnit::kFrames, 53,
       0.4338989038823738, 0.40229932118756095, 0.38868585865404276, 0.1625531142806964, 0.13086784646568536,
       0.8172901441751543, 9.978217715887249},
      {"rpe sim3 trans 5 m", true, Alignment::kSim3, PoseRelation::kTranslation, 5, DeltaUnit::kMetres, 4,
       0.03562621894665858, 0.03284903214905993, 0.032948609540216514, 0.013790161830278924,
       0.016332974810809007, 0.04916593470499768, 0.005076909905741018},
  };
  for (const Expected& c : cases) {
    MetricOptions o;
    o.alignment = c.alignment;
    o.relation = c.relation;
    o.delta = c.delta;
    o.delta_unit = c.unit;
    auto r = c.rpe ? ComputeRpe(*ref, *est, o) : ComputeApe(*ref, *est, o);
    ASSERT_TRUE(r.ok()) << c.what << ": " << r.message();
    EXPECT_EQ(r->errors.size(), c.n) << c.what;
    const std::string w = c.what;
    ExpectRelNear(r->stats.rmse, c.rmse, w + " rmse");
    ExpectRelNear(r->stats.mean, c.mean, w + " mean");
    ExpectRelNear(r->stats.median, c.median, w + " median");
    // std and min can be exactly zero in theory (constant error, origin pose): compare
    // absolutely there.
    if (c.std > 1e-6) ExpectRelNear(r->stats.std, c.std, w + " std"); else EXPECT_LT(r->stats.std, 1e-9) << w;
    if (c.min > 1e-6) ExpectRelNear(r->stats.min, c.min, w + " min"); else EXPECT_LT(r->stats.min, 1e-9) << w;
    ExpectRelNear(r->stats.max, c.max, w + " max");
    ExpectRelNear(r->stats.sse, c.sse, w + " sse");
  }
}

}  // namespace
}  // namespace camloc::eval
