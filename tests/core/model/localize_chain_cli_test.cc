// End to end: the later stages of `camloc-cli localize`'s chain on a `camloc-cli generate
// --preset tiny` garage with the bundled models: the Manhattan stage (alone, after the
// learned stages, early, its searches and options), the translation and forward stages,
// --nmi-polish, and the map's Manhattan axes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/pose.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"
#include "core/localize/trace_io.h"
#include "tests/testing/cli_fixture.h"
#include "tests/testing/testing.h"

namespace camloc {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class LocalizeChainCliTest : public testing::CliFixture<LocalizeChainCliTest> {
 public:
  static constexpr const char* kTempPrefix = "camloc-chain-cli";
};

// --nmi-polish: after the translation stages, NMI within its region of the chain's
// estimate, the Manhattan stage again from NMI's pose and the last translation stage again
// (rotation kept); --method nmi's region option; the options' errors.
TEST_F(LocalizeChainCliTest, NmiPolishAfterTheTranslationStages) {
  const std::string seq = *root_ + "/data/G0/T1_J0_K0", trace = *root_ + "/polish.json";
  const std::string model = std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet.pt";
  const std::string translate = std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-translate320.pt";
  const std::string chain = "localize --data " + seq + " --model " + model + " --manhattan --translation-model " +
                            translate + " --frames 0:2 --threads 1 --quiet ";
  ASSERT_EQ(Run(chain + "--nmi-polish --nmi-max-offset 0.04,0.4 --out " + *root_ + "/polish.tum --trace " + trace), 0)
      << err_;
  auto frames = localize::ReadTraceJson(trace);
  ASSERT_TRUE(frames.ok()) << frames.message();
  ASSERT_EQ(frames->size(), 2u);
  for (const auto& f : *frames) {
    const auto& r = f.result;
    EXPECT_EQ(r.method, "enforcenet+manhattan+enforcenet+nmi+manhattan+enforcenet");
    std::vector<const localize::IterationTrace*> nmi, manhattan2;
    for (const auto& it : r.iterations) {
      if (it.stage == 3) nmi.push_back(&it);
      if (it.stage == 4) manhattan2.push_back(&it);
    }
    ASSERT_FALSE(nmi.empty());
    ASSERT_EQ(manhattan2.size(), 3u);  // its three levels
    // NMI starts where the translation stage ended and stays within --nmi-max-offset.
    const Pose start = nmi.front()->pose_before;
    const Pose nmi_end = manhattan2.front()->pose_before;
    const PoseError moved = ComputePoseError(nmi_end, start);
    EXPECT_LE(moved.trans_m, 0.04 + 1e-9);
    EXPECT_LE(moved.rot_deg(), 0.4 + 1e-9);
    // The Manhattan stage keeps NMI's centre; the last stage keeps the Manhattan rotation.
    EXPECT_LT((manhattan2.back()->pose_after.translation() - nmi_end.translation()).norm(), 1e-9);
    const auto& last = r.iterations.back();
    EXPECT_EQ(last.stage, 5);
    EXPECT_LT(last.pose_before.rotation().angularDistance(manhattan2.back()->pose_after.rotation()), 1e-9);
    EXPECT_LT(last.pose_before.rotation().angularDistance(last.pose_after.rotation()), 1e-9);
    EXPECT_TRUE(std::isfinite(r.value));  // the last translation stage's value
  }

  // --method nmi keeps to its region too.
  const std::string nmi_out = *root_ + "/nmi_region.tum";
  ASSERT_EQ(Run("localize --data " + seq + " --method nmi --iterations 1 --nmi-steps 0.1,1 --nmi-max-offset 0.01,0.1 "
                "--frames 0:2 --threads 1 --quiet --out " + nmi_out),
            0)
      << err_;
  auto est = io::ReadTrajectory(nmi_out), init = io::ReadTrajectory(*root_ + "/nmi_region.init.txt");
  ASSERT_TRUE(est.ok() && init.ok());
  ASSERT_EQ(est->size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const PoseError d = ComputePoseError(est->poses[i], init->poses[i]);
    EXPECT_LE(d.trans_m, 0.01 + 1e-9) << i;
    EXPECT_LE(d.rot_deg(), 0.1 + 1e-9) << i;
  }

  const std::string out = " --out " + *root_ + "/x.tum";
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --manhattan --nmi-polish" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--nmi-polish needs --translation-model"));
  EXPECT_NE(Run("localize --data " + seq + " --method nmi --nmi-polish" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--nmi-polish needs a learned --method"));
  EXPECT_NE(Run(chain + "--nmi-steps 0.1,1" + out), 0);
  EXPECT_THAT(err_, HasSubstr("need --method nmi or --nmi-polish"));
  EXPECT_NE(Run(chain + "--nmi-polish --nmi-steps 0.1" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--nmi-steps: expected T,R (metres, degrees), got '0.1'"));
  EXPECT_NE(Run(chain + "--nmi-polish --nmi-max-offset 0.1,2x" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--nmi-max-offset: expected T,R"));
  EXPECT_NE(Run(chain + "--nmi-polish --nmi-steps -0.1,1" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--nmi-polish: "));
  EXPECT_NE(Run("localize --data " + seq + " --method nmi --nmi-levels 2" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--nmi-levels is --nmi-polish's"));
}

// The Manhattan rotation stage: alone from --init (rotation only, no value), after the
// learned stages (the chain's last stage, the learned value kept), followed by a
// translation-only stage, and the options' errors.
TEST_F(LocalizeChainCliTest, ManhattanStageAloneAndAfterTheLearnedStages) {
  const std::string seq = *root_ + "/data/G0/T1_J0_K0", out = *root_ + "/manhattan.tum", trace = *root_ + "/m.json";
  ASSERT_EQ(Run("localize --data " + seq + " --method manhattan --init gt-noise --trans-noise 0.1 --rot-noise 1 "
                "--frames 0:3 --quiet --out " + out + " --trace " + trace),
            0)
      << err_;
  auto est = io::ReadTrajectory(out);
  auto init = io::ReadTrajectory(*root_ + "/manhattan.init.txt");
  ASSERT_TRUE(est.ok()) << est.message();
  ASSERT_TRUE(init.ok()) << init.message();
  ASSERT_EQ(est->size(), 3u);
  ASSERT_EQ(init->size(), 3u);
  for (size_t i = 0; i < est->size(); ++i)
    EXPECT_LT((est->poses[i].translation() - init->poses[i].translation()).norm(), 1e-9) << i;
  EXPECT_THAT(testing::ReadTextFile(*root_ + "/manhattan.values.txt"), HasSubstr("none: the Manhattan stage has no value"));
  auto frames = localize::ReadTraceJson(trace);
  ASSERT_TRUE(frames.ok()) << frames.message();
  ASSERT_EQ(frames->size(), 3u);
  for (const auto& f : *frames) EXPECT_EQ(f.result.iterations.size(), 3u);  // three levels (the wide search's)

  const std::string model = std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet.pt";
  const std::string refine = std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-refine.pt";
  // The wide search (the default, as its options spell it): the narrow one runs beside it
  // (a level's candidates: its start, the wide end, the narrow end) unless
  // --manhattan-narrow-correction 0; with a 1.5 deg limit and two levels the narrow search
  // runs alone. (A learned chain's trace holds the candidates.)
  struct Search {
    std::string options;
    size_t levels, candidates;
  };
  for (const Search& search : {Search{"", 3, 3}, Search{" --manhattan-max-correction 6 --manhattan-sigma 4 2 0.5", 3, 3},
                               Search{" --manhattan-max-correction 6 --manhattan-sigma 4 2 0.5 "
                                      "--manhattan-narrow-correction 0",
                                      3, 2},
                               Search{" --manhattan-max-correction 1.5 --manhattan-sigma 2 0.5", 2, 2}}) {
    ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --manhattan --frames 0:2 --threads 1 --quiet --out " +
                  out + " --trace " + trace + search.options),
              0)
        << err_;
    auto wide = localize::ReadTraceJson(trace);
    ASSERT_TRUE(wide.ok()) << wide.message();
    ASSERT_EQ(wide->size(), 2u);
    for (const auto& f : *wide) {
      int levels = 0;
      for (const auto& it : f.result.iterations) {
        if (it.stage != 1) continue;
        ++levels;
        EXPECT_EQ(it.candidates.size(), search.candidates) << search.options;
      }
      EXPECT_EQ(levels, static_cast<int>(search.levels)) << search.options;
    }
  }
  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --manhattan-narrow-correction -1 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("narrow_correction_deg must be finite and >= 0"));
  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --manhattan-wide-turn-penalty -1 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("wide_turn_penalty must be finite and >= 0"));
  // inf is a value, not "not given": refused where the options need a finite one.
  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --manhattan-min-length inf --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("min_length_px must be finite and >= 0"));

  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --refine-model " + refine + " --manhattan "
                "--frames 0:2 --threads 1 --quiet --out " + *root_ + "/chain.tum --trace " + trace),
            0)
      << err_;
  frames = localize::ReadTraceJson(trace);
  ASSERT_TRUE(frames.ok()) << frames.message();
  ASSERT_EQ(frames->size(), 2u);
  for (const auto& f : *frames) {
    EXPECT_EQ(f.result.method, "enforcenet+enforcenet+manhattan");
    ASSERT_GE(f.result.iterations.size(), 3u);
    EXPECT_EQ(f.result.iterations.back().stage, 2);
    EXPECT_TRUE(std::isfinite(f.result.value));  // the refine stage's value head
  }

  // --manhattan-early: the Manhattan stage also between the first stage and the refine
  // stage, which starts from its pose; the first stage's own iterations as before.
  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --refine-model " + refine + " --manhattan "
                "--manhattan-early --frames 0:2 --threads 1 --quiet --out " + *root_ + "/early.tum --trace " + trace),
            0)
      << err_;
  {
    auto early = localize::ReadTraceJson(trace);
    ASSERT_TRUE(early.ok()) << early.message();
    ASSERT_EQ(early->size(), 2u);
    for (size_t k = 0; k < 2; ++k) {
      const auto& r = (*early)[k].result;
      EXPECT_EQ(r.method, "enforcenet+manhattan+enforcenet+manhattan");
      std::vector<int> stages;
      for (const auto& it : r.iterations) stages.push_back(it.stage);
      size_t first_iterations = 0;
      while (first_iterations < stages.size() && stages[first_iterations] == 0) ++first_iterations;
      ASSERT_GE(stages.size(), first_iterations + 7);  // + 3 levels, >= 1 refine iteration, 3 levels
      EXPECT_EQ(stages[first_iterations], 1);      // the early Manhattan stage's three levels
      EXPECT_EQ(stages[first_iterations + 1], 1);
      EXPECT_EQ(stages[first_iterations + 2], 1);
      EXPECT_EQ(stages[first_iterations + 3], 2);  // the refine stage, from the early stage's pose
      EXPECT_EQ(r.iterations[first_iterations + 3].pose_before.translation(),
                r.iterations[first_iterations + 2].pose_after.translation());
      EXPECT_EQ(stages.back(), 3);
      // The first stage ran as without the early stage.
      const auto& plain = (*frames)[k].result;
      ASSERT_GE(plain.iterations.size(), first_iterations);
      for (size_t i = 0; i < first_iterations; ++i)
        EXPECT_EQ(plain.iterations[i].pose_after.translation(), r.iterations[i].pose_after.translation());
    }
  }
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --manhattan --manhattan-early --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("--manhattan-early needs --manhattan and --refine-model"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --refine-model " + refine +
                " --manhattan-early --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("--manhattan-early needs --manhattan and --refine-model"));

  // A translation-only stage after the Manhattan stage: it moves the estimate, never turns it.
  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --refine-model " + refine + " --manhattan "
                "--translation-model " + refine + " --frames 0:2 --threads 1 --quiet --out " + *root_ +
                "/chain2.tum --trace " + trace),
            0)
      << err_;
  frames = localize::ReadTraceJson(trace);
  ASSERT_TRUE(frames.ok()) << frames.message();
  ASSERT_EQ(frames->size(), 2u);
  for (const auto& f : *frames) {
    EXPECT_EQ(f.result.method, "enforcenet+enforcenet+manhattan+enforcenet");
    const auto& last = f.result.iterations.back();
    EXPECT_EQ(last.stage, 3);
    EXPECT_LT(last.pose_before.rotation().angularDistance(last.pose_after.rotation()), 1e-9);
    EXPECT_GT((last.pose_before.translation() - last.pose_after.translation()).norm(), 0.0);
    EXPECT_TRUE(std::isfinite(f.result.value));
  }
  // The translation stage is averaged over the mirror image unless told not to: the
  // estimates differ, the rotation is still that of the stage before.
  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --refine-model " + refine + " --manhattan "
                "--translation-model " + refine + " --translation-mirror off --frames 0:2 --threads 1 --quiet --out " +
                *root_ + "/chain3.tum"),
            0)
      << err_;
  auto mirrored = io::ReadTrajectory(*root_ + "/chain2.tum"), plain = io::ReadTrajectory(*root_ + "/chain3.tum");
  ASSERT_TRUE(mirrored.ok() && plain.ok());
  ASSERT_EQ(mirrored->size(), plain->size());
  for (size_t i = 0; i < plain->size(); ++i) {
    EXPECT_GT((mirrored->poses[i].translation() - plain->poses[i].translation()).norm(), 1e-6) << i;
    EXPECT_LT(mirrored->poses[i].rotation().angularDistance(plain->poses[i].rotation()), 1e-9) << i;
  }
  // Averaged over shifted inputs too: other estimates again, the same rotation.
  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --refine-model " + refine + " --manhattan "
                "--translation-model " + refine + " --translation-shift 2 --translation-shift-pattern h --frames 0:2 "
                "--threads 1 --quiet --out " + *root_ + "/chain4.tum"),
            0)
      << err_;
  auto shifted = io::ReadTrajectory(*root_ + "/chain4.tum");
  ASSERT_TRUE(shifted.ok());
  ASSERT_EQ(shifted->size(), mirrored->size());
  for (size_t i = 0; i < shifted->size(); ++i) {
    EXPECT_GT((mirrored->poses[i].translation() - shifted->poses[i].translation()).norm(), 1e-6) << i;
    EXPECT_LT(mirrored->poses[i].rotation().angularDistance(shifted->poses[i].rotation()), 1e-9) << i;
  }
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --translation-shift 2 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("--translation-shift and --translation-shift-pattern need --translation-model"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --manhattan --translation-model " + refine +
                " --translation-shift-pattern h --out " + out),
            0);
  EXPECT_THAT(err_, HasSubstr("--translation-shift-pattern needs --translation-shift"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --manhattan --translation-model " + refine +
                " --translation-shift -1 --out " + out),
            0);
  EXPECT_THAT(err_, HasSubstr("positive number of pixels"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --manhattan --translation-model " + refine +
                " --translation-mirror sideways --out " + out),
            0);
  EXPECT_THAT(err_, HasSubstr("--translation-mirror"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --translation-mirror off --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("--translation-mirror needs --translation-model"));
  // --translation-only on the first stage: the estimates keep the guesses' rotation.
  ASSERT_EQ(Run("localize --data " + seq + " --model " + refine + " --method poseregression --candidates 1 "
                "--iterations 1 --translation-only --frames 0:2 --threads 1 --quiet --out " + *root_ + "/tonly.tum"),
            0)
      << err_;
  auto tonly = io::ReadTrajectory(*root_ + "/tonly.tum");
  auto tonly_init = io::ReadTrajectory(*root_ + "/tonly.init.txt");
  ASSERT_TRUE(tonly.ok()) << tonly.message();
  ASSERT_TRUE(tonly_init.ok()) << tonly_init.message();
  ASSERT_EQ(tonly->size(), 2u);
  for (size_t i = 0; i < tonly->size(); ++i) {
    EXPECT_LT(tonly->poses[i].rotation().angularDistance(tonly_init->poses[i].rotation()), 1e-9) << i;
    EXPECT_GT((tonly->poses[i].translation() - tonly_init->poses[i].translation()).norm(), 0.0) << i;
  }
  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --translation-model " + refine + " --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("--translation-model needs a learned --method"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --translation-model " + *root_ +
                "/missing.pt --out " + out),
            0);
  EXPECT_THAT(err_, HasSubstr("--translation-model: "));

  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --manhattan-max-correction -1 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("max_correction_deg must be > 0"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --manhattan-width 320 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("need --manhattan"));
  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --refine-model " + refine + " --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("--refine-model needs a learned --method"));
  // The scale reaches the stage's options (their check names it).
  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --manhattan-lsd-scale 0 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("lsd_scales must be in (0, 1]"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --manhattan-lsd-scale 0.5 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("need --manhattan"));
  // So does each segment's own tolerance (its check names it).
  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --manhattan-segment-tolerance -1 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("segment_tolerance_px must be finite and >= 0"));
  EXPECT_NE(Run("localize --data " + seq + " --method manhattan --manhattan-refine-sigma -1 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("refine_sigma_px must be finite and >= 0"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --manhattan-segment-tolerance 0 --out " + out), 0);
  EXPECT_THAT(err_, HasSubstr("need --manhattan"));
}

// --forward-model: after the translation stages, a stage that moves the estimate along its
// own forward axis alone.
TEST_F(LocalizeChainCliTest, ForwardStagesAfterTheTranslationStages) {
  const std::string seq = *root_ + "/data/G0/T1_J0_K0", trace = *root_ + "/forward.json";
  const std::string models = std::string(CAMLOC_SOURCE_DIR) + "/resources/models/";
  const std::string chain = "localize --data " + seq + " --model " + models + "enforcenet.pt --manhattan --frames 0:2 "
                            "--threads 1 --quiet ";
  const std::string translate = "--translation-model " + models + "enforcenet-translate320.pt ";
  ASSERT_EQ(Run(chain + translate + "--forward-model " + models + "enforcenet-translate480.pt --forward-model " + models +
                "enforcenet-translate480.pt --out " + *root_ + "/forward.tum --trace " + trace),
            0)
      << err_;
  auto frames = localize::ReadTraceJson(trace);
  ASSERT_TRUE(frames.ok()) << frames.message();
  ASSERT_EQ(frames->size(), 2u);
  for (const auto& f : *frames) {
    const auto& r = f.result;
    EXPECT_EQ(r.method, "enforcenet+manhattan+enforcenet+enforcenet+enforcenet");
    int forward_stages = 0;
    for (const auto& it : r.iterations) {
      if (it.stage < 3) continue;
      ++forward_stages;
      // No turn, and no move but along the camera's own z axis.
      EXPECT_LT(it.pose_before.rotation().angularDistance(it.pose_after.rotation()), 1e-12);
      const Eigen::Vector3d moved = (it.pose_before.Inverse() * it.pose_after).translation();
      EXPECT_LT(moved.head<2>().norm(), 1e-9) << moved.transpose();
      EXPECT_GT(std::abs(moved.z()), 0.0);
      ASSERT_EQ(it.candidates.size(), 1u);
      EXPECT_NEAR(moved.z(), it.candidates[0].delta.translation().z(), 1e-9);
    }
    EXPECT_EQ(forward_stages, 2);
    EXPECT_TRUE(std::isfinite(r.value));  // the last forward stage scores its pose
  }
  const std::string out = " --out " + *root_ + "/x.tum";
  EXPECT_NE(Run(chain + "--forward-model " + models + "enforcenet-translate480.pt" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--forward-model needs --translation-model"));
  EXPECT_NE(Run(chain + translate + "--forward-model " + *root_ + "/missing.pt" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--forward-model: "));
  // --forward-vertical: the vertical part too, still no sideways move and no turn.
  ASSERT_EQ(Run(chain + translate + "--forward-model " + models + "enforcenet-translate480.pt --forward-vertical --out " +
                *root_ + "/vertical.tum --trace " + trace),
            0)
      << err_;
  frames = localize::ReadTraceJson(trace);
  ASSERT_TRUE(frames.ok()) << frames.message();
  for (const auto& f : *frames) {
    const auto& it = f.result.iterations.back();
    ASSERT_EQ(it.stage, 3);
    EXPECT_LT(it.pose_before.rotation().angularDistance(it.pose_after.rotation()), 1e-12);
    const Eigen::Vector3d moved = (it.pose_before.Inverse() * it.pose_after).translation();
    const Eigen::Vector3d predicted = it.candidates[0].delta.translation();
    EXPECT_LT(std::abs(moved.x()), 1e-9);
    EXPECT_NEAR(moved.y(), predicted.y(), 1e-9);
    EXPECT_NEAR(moved.z(), predicted.z(), 1e-9);
    EXPECT_GT(std::abs(moved.y()), 0.0);
  }
  EXPECT_NE(Run(chain + translate + "--forward-vertical" + out), 0);
  EXPECT_THAT(err_, HasSubstr("--forward-vertical needs --forward-model"));
}

// The Manhattan stage's axes come from the map unless --manhattan-yaw gives them; a map
// without walls along two directions is refused with the reason and the way round it.
TEST_F(LocalizeChainCliTest, ManhattanAxesComeFromTheMap) {
  const std::string seq = *root_ + "/data/G0/T1_J0_K0", out = *root_ + "/axes.tum";
  const std::string common = "localize --data " + seq + " --method manhattan --init gt-noise --trans-noise 0 "
                             "--rot-noise 1 --frames 0:2 --out ";
  ASSERT_EQ(Run(common + out), 0) << err_;
  const size_t at = err_.find("Manhattan axes: x and y turned ");
  ASSERT_NE(at, std::string::npos) << err_;
  const double yaw_deg = std::stod(err_.substr(at + std::string("Manhattan axes: x and y turned ").size()));
  EXPECT_LT(std::abs(yaw_deg), 0.3);  // the generated garages are built along x and y
  // Given by hand, they are not looked for.
  ASSERT_EQ(Run(common + out + " --manhattan-yaw 30"), 0) << err_;
  EXPECT_THAT(err_, Not(HasSubstr("Manhattan axes:")));

  EXPECT_NE(Run(common + out + " --manhattan-yaw east"), 0);
  EXPECT_THAT(err_, HasSubstr("--manhattan-yaw: expected degrees or auto, got 'east'"));
  // A map that is one flat floor has no walls to read the axes from.
  PointCloud floor;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) floor.xyz.emplace_back(0.1f * i, 0.1f * j, 0.0f);
  const std::string floor_map = *root_ + "/floor.pcd";
  ASSERT_TRUE(io::WritePcd(floor_map, floor, io::PcdEncoding::kBinary).ok());
  EXPECT_NE(Run(common + out + " --map " + floor_map), 0);
  EXPECT_THAT(err_, HasSubstr("floor.pcd: the Manhattan stage found no axes in the map: only 0 planar wall patches"));
  EXPECT_THAT(err_, HasSubstr("--manhattan-yaw DEG"));
  EXPECT_EQ(Run(common + out + " --map " + floor_map + " --manhattan-yaw 0 --quiet"), 0) << err_;
}

// --chain default, far and side run the very stages their options spell out (the same
// estimates to the last digit), options the chain does not set are kept, and the chain
// refuses model options beside it, another method and a resource folder without the files.
TEST_F(LocalizeChainCliTest, BundledChainsRunTheStagesTheirOptionsSpellOut) {
  const std::string seq = *root_ + "/data/G0/T1_J0_K0";
  const std::string resources = std::string(CAMLOC_SOURCE_DIR) + "/resources";
  const std::string m = resources + "/models/";
  // CAMLOC_RESOURCE_DIR as the test found it, put back at the end of the test.
  const char* env = std::getenv("CAMLOC_RESOURCE_DIR");
  const std::optional<std::string> saved = env ? std::optional<std::string>(env) : std::nullopt;
  struct Restore {
    const std::optional<std::string>& value;
    ~Restore() { value ? setenv("CAMLOC_RESOURCE_DIR", value->c_str(), 1) : unsetenv("CAMLOC_RESOURCE_DIR"); }
  } restore{saved};
  ASSERT_EQ(setenv("CAMLOC_RESOURCE_DIR", resources.c_str(), 1), 0);
  const std::string base = "localize --data " + seq + " --frames 0:1 --threads 1 --quiet ";
  const auto out = [&](const std::string& name) { return " --out " + *root_ + "/" + name + ".tum"; };
  std::string later = " --manhattan";
  for (const char* t : {"enforcenet-translate320.pt", "enforcenet-translate320-fine.pt",
                        "enforcenet-translate320-finer.pt", "enforcenet-translate320-finer.pt",
                        "enforcenet-translate320-finer.pt", "enforcenet-translate480.pt", "enforcenet-translate480.pt",
                        "enforcenet-translate480.pt"})
    later += " --translation-model " + m + t;
  later += " --forward-model " + m + "enforcenet-forward640.pt";
  const std::string refine = " --refine-model " + m + "enforcenet-refine.pt --refine-model " + m + "enforcenet-refine2.pt";

  ASSERT_EQ(Run(base + "--chain default --trace " + *root_ + "/chain.json" + out("chain_default")), 0) << err_;
  ASSERT_EQ(Run(base + "--model " + m + "enforcenet.pt" + refine + " --refine-iterations 1" + later +
                out("spelled_default")),
            0)
      << err_;
  const std::string chain_default = testing::ReadTextFile(*root_ + "/chain_default.tum");
  ASSERT_FALSE(chain_default.empty());
  EXPECT_EQ(chain_default, testing::ReadTextFile(*root_ + "/spelled_default.tum"));
  auto frames = localize::ReadTraceJson(*root_ + "/chain.json");
  ASSERT_TRUE(frames.ok()) << frames.message();
  ASSERT_EQ(frames->size(), 1u);
  // The first stage, two refine stages, the Manhattan stage, eight translation stages, the forward stage.
  EXPECT_EQ(frames->front().result.method,
            "enforcenet+enforcenet+enforcenet+manhattan+enforcenet+enforcenet+enforcenet+enforcenet+enforcenet+"
            "enforcenet+enforcenet+enforcenet+enforcenet");

  // Runs --chain NAME and the options it stands for: both must give the same estimates,
  // which it returns.
  const auto chain_as_spelled = [&](const std::string& name, const std::string& spelled) {
    EXPECT_EQ(Run(base + "--chain " + name + out("chain_" + name)), 0) << err_;
    EXPECT_EQ(Run(base + spelled + out("spelled_" + name)), 0) << err_;
    const std::string estimates = testing::ReadTextFile(*root_ + "/chain_" + name + ".tum");
    EXPECT_FALSE(estimates.empty()) << name;
    EXPECT_EQ(estimates, testing::ReadTextFile(*root_ + "/spelled_" + name + ".tum")) << name;
    return estimates;
  };

  const std::string chain_far = chain_as_spelled(
      "far", "--model " + m + "enforcenet-wide.pt --candidates 1" + refine + " --refine-iterations 3 3" + later);
  EXPECT_NE(chain_far, chain_default);

  // The side chains: the default and far chains' stages and options with the side-camera files.
  std::string side_later = " --manhattan";
  for (const char* t : {"translate320", "translate320-fine", "translate320-finer", "translate320-finer",
                        "translate320-finer", "translate480", "translate480", "translate480"})
    side_later += " --translation-model " + m + "enforcenet-side-" + t + ".pt";
  side_later += " --forward-model " + m + "enforcenet-side-forward640.pt";
  const std::string side_refine =
      " --refine-model " + m + "enforcenet-side-refine.pt --refine-model " + m + "enforcenet-side-refine2.pt";
  const std::string chain_side = chain_as_spelled(
      "side", "--model " + m + "enforcenet-side.pt" + side_refine + " --refine-iterations 1" + side_later);
  EXPECT_NE(chain_side, chain_default);
  const std::string chain_side_far =
      chain_as_spelled("side-far", "--model " + m + "enforcenet-side-wide.pt --candidates 1" + side_refine +
                                       " --refine-iterations 3 3" + side_later);
  EXPECT_NE(chain_side_far, chain_side);
  EXPECT_NE(chain_side_far, chain_far);

  // An option the chain sets, given too, wins.
  ASSERT_EQ(Run(base + "--chain default --refine-iterations 2 --candidates 2" + out("chain_override")), 0) << err_;
  ASSERT_EQ(Run(base + "--model " + m + "enforcenet.pt --candidates 2" + refine + " --refine-iterations 2" + later +
                out("spelled_override")),
            0)
      << err_;
  EXPECT_EQ(testing::ReadTextFile(*root_ + "/chain_override.tum"), testing::ReadTextFile(*root_ + "/spelled_override.tum"));
  EXPECT_NE(testing::ReadTextFile(*root_ + "/chain_override.tum"), chain_default);

  EXPECT_NE(Run(base + "--chain default --model " + m + "enforcenet.pt" + out("x")), 0);
  EXPECT_THAT(err_, HasSubstr("--chain default: the chain sets the models"));
  EXPECT_NE(Run(base + "--chain far --forward-model " + m + "enforcenet-forward640.pt" + out("x")), 0);
  EXPECT_THAT(err_, HasSubstr("leave out --model, --refine-model, --translation-model and --forward-model"));
  EXPECT_NE(Run(base + "--chain default --method nmi" + out("x")), 0);
  EXPECT_THAT(err_, HasSubstr("the bundled chains run --method enforcenet, not nmi"));
  EXPECT_NE(Run(base + "--chain fastest" + out("x")), 0);
  EXPECT_THAT(err_, HasSubstr("--chain"));
  // A resource folder without the models: the missing file is named.
  const std::string empty = *root_ + "/no-models";
  std::filesystem::create_directories(empty);
  ASSERT_EQ(setenv("CAMLOC_RESOURCE_DIR", empty.c_str(), 1), 0);
  EXPECT_NE(Run(base + "--chain default" + out("x")), 0);
  EXPECT_THAT(err_, HasSubstr(empty + "/models/enforcenet.pt: no such model file"));
}

}  // namespace
}  // namespace camloc
