#include "core/localize/chain_plan.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace camloc::localize {
namespace {

std::vector<std::string> Names(const std::vector<PlannedStage>& plan) {
  std::vector<std::string> names;
  for (const PlannedStage& p : plan) names.push_back(PlannedStageName(p));
  return names;
}

// The bundled default chain's shape: two refine stages once each, the Manhattan stage,
// eight translation stages and a forward stage.
ChainShape DefaultShape() {
  ChainShape s;
  s.refine = {{1, 1}, {1, 1}};
  s.manhattan = true;
  s.translation = 8;
  s.forward = 1;
  return s;
}

TEST(ChainPlan, StagesInOrderWithTheirNumbers) {
  LearnedLocalizerOptions first;
  first.num_candidates = 4;
  first.seed = 11;
  const auto plan = PlanChain(first, DefaultShape());
  EXPECT_EQ(Names(plan), (std::vector<std::string>{"first", "refine", "refine 2", "manhattan", "translation",
                                                   "translation 2", "translation 3", "translation 4", "translation 5",
                                                   "translation 6", "translation 7", "translation 8", "forward"}));
  // The first stage keeps its options; the later learned stages each have their own seed
  // (stage numbers 0, 1, ... after the first: the refine stages, then the late ones).
  EXPECT_EQ(plan[0].options.num_candidates, 4);
  EXPECT_EQ(plan[0].options.seed, 11u);
  std::vector<uint64_t> seeds;
  for (const PlannedStage& p : plan)
    if (p.learned() && p.kind != StageKind::kFirst) seeds.push_back(p.options.seed);
  ASSERT_EQ(seeds.size(), 11u);
  for (size_t i = 0; i < seeds.size(); ++i) EXPECT_EQ(seeds[i], first.RefineStage(1, 1, static_cast<int>(i)).seed);
  // Rotation corrected by the first and the refine stages only; the forward stage applies
  // its forward part alone.
  for (const PlannedStage& p : plan) {
    if (!p.learned()) continue;
    const bool rotation = p.kind == StageKind::kFirst || p.kind == StageKind::kRefine;
    EXPECT_EQ(p.options.correct_rotation, rotation) << PlannedStageName(p);
    EXPECT_EQ(p.options.forward_only, p.kind == StageKind::kForward) << PlannedStageName(p);
    if (p.kind != StageKind::kFirst) {
      EXPECT_EQ(p.options.num_candidates, 1) << PlannedStageName(p);
    }
  }
}

TEST(ChainPlan, OnlyTheLastLearnedStageScoresItsFinalPose) {
  for (const ChainShape& shape : [] {
         ChainShape alone, refine, manhattan_last, polish = DefaultShape();
         refine.refine = {{2, 1}};
         manhattan_last.refine = {{1, 1}};
         manhattan_last.manhattan = true;
         polish.nmi_polish = true;
         return std::vector<ChainShape>{alone, refine, manhattan_last, DefaultShape(), polish};
       }()) {
    const auto plan = PlanChain(LearnedLocalizerOptions(), shape);
    int last_learned = -1;
    for (size_t i = 0; i < plan.size(); ++i)
      if (plan[i].learned()) last_learned = static_cast<int>(i);
    for (size_t i = 0; i < plan.size(); ++i)
      if (plan[i].learned())
        EXPECT_EQ(plan[i].options.score_final, static_cast<int>(i) == last_learned)
            << PlannedStageName(plan[i]) << " of " << plan.size();
  }
}

TEST(ChainPlan, RefineStagesTakeTheirIterationsAndCandidates) {
  ChainShape s;
  s.refine = {{3, 1}, {2, 4}};
  const auto plan = PlanChain(LearnedLocalizerOptions(), s);
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[1].options.max_iterations, 3);
  EXPECT_EQ(plan[1].options.num_candidates, 1);
  EXPECT_EQ(plan[2].options.max_iterations, 2);
  EXPECT_EQ(plan[2].options.num_candidates, 4);
  EXPECT_EQ(plan[2].index, 1);
}

TEST(ChainPlan, EarlyManhattanAndPolish) {
  ChainShape s = DefaultShape();
  s.translation = 2;
  s.forward = 0;
  s.manhattan_early = true;
  s.nmi_polish = true;
  s.forward_vertical = false;
  const auto plan = PlanChain(LearnedLocalizerOptions(), s);
  EXPECT_EQ(Names(plan), (std::vector<std::string>{"first", "manhattan", "refine", "refine 2", "manhattan",
                                                   "translation", "translation 2", "nmi", "manhattan 2",
                                                   "translation 2"}));
  // The polish's last stage runs the last translation stage's network again, as a stage of
  // its own (its own seed).
  EXPECT_EQ(plan.back().index, 1);
  EXPECT_NE(plan.back().options.seed, plan[6].options.seed);
  EXPECT_FALSE(plan.back().options.correct_rotation);
}

TEST(ChainPlan, ForwardVerticalReachesTheForwardStagesOnly) {
  ChainShape s = DefaultShape();
  s.forward = 2;
  s.forward_vertical = true;
  for (const PlannedStage& p : PlanChain(LearnedLocalizerOptions(), s))
    EXPECT_EQ(p.options.forward_vertical, p.kind == StageKind::kForward) << PlannedStageName(p);
}

TEST(ChainPlan, CheckNamesWhatIsMissing) {
  EXPECT_TRUE(DefaultShape().Check().ok());
  ChainShape early;
  early.manhattan_early = true;
  early.manhattan = true;
  EXPECT_NE(early.Check().message().find("refine stage"), std::string::npos);
  ChainShape forward;
  forward.forward = 1;
  EXPECT_NE(forward.Check().message().find("translation stages"), std::string::npos);
  ChainShape polish;
  polish.nmi_polish = true;
  EXPECT_FALSE(polish.Check().ok());
  ChainShape zero;
  zero.refine = {{0, 1}};
  EXPECT_FALSE(zero.Check().ok());
}

}  // namespace
}  // namespace camloc::localize
