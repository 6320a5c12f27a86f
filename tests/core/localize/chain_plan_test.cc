#include "core/localize/chain_plan.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "core/localize/chained_localizer.h"
#include "core/localize/synthetic_room.h"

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

// A predictor known by its name alone (the stages below are built, not run).
class NamedPredictor : public PosePredictor {
 public:
  explicit NamedPredictor(std::string name) : name_(std::move(name)) {}
  int input_width() const override { return 64; }
  int input_height() const override { return 48; }
  bool has_value() const override { return false; }
  std::string name() const override { return name_; }
  std::vector<Prediction> Predict(const cv::Mat&, const std::vector<cv::Mat>& depths, const std::vector<cv::Mat>&,
                                  const std::vector<Pose>&, const PinholeCamera&) const override {
    return std::vector<Prediction>(depths.size());
  }

 private:
  std::string name_;
};

// A stage that is not learned, known by its name.
class NamedStage : public Localizer {
 public:
  explicit NamedStage(std::string name) : name_(std::move(name)) {}
  Result<LocalizationResult> Localize(const Frame&, const Pose& initial, Progress*) const override {
    LocalizationResult r;
    r.world_from_camera = initial;
    return r;
  }
  std::string name() const override { return name_; }

 private:
  std::string name_;
};

ChainStages NamedStages(const ChainShape& shape) {
  ChainStages with;
  with.first = std::make_shared<NamedPredictor>("first");
  for (size_t i = 0; i < shape.refine.size(); ++i)
    with.refine.push_back(std::make_shared<NamedPredictor>("refine" + std::to_string(i)));
  for (int i = 0; i < shape.translation; ++i)
    with.translation.push_back(std::make_shared<NamedPredictor>("translation" + std::to_string(i)));
  for (int i = 0; i < shape.forward; ++i)
    with.forward.push_back(std::make_shared<NamedPredictor>("forward" + std::to_string(i)));
  with.manhattan = std::make_shared<NamedStage>("manhattan");
  with.nmi = std::make_shared<NamedStage>("nmi");
  return with;
}

std::shared_ptr<const render::DepthRenderer> Room() {
  static const auto renderer = std::make_shared<const render::DepthRenderer>(MakeSyntheticRoom());
  return renderer;
}

TEST(ChainPlan, MakeChainRunsEachStagesOwnNetworkWithItsOptions) {
  ChainShape shape = DefaultShape();
  shape.translation = 3;
  shape.forward = 2;
  shape.nmi_polish = true;
  const auto plan = PlanChain(LearnedLocalizerOptions(), shape);
  const ChainStages with = NamedStages(shape);
  auto chain = MakeChain(plan, Room(), with);
  ASSERT_TRUE(chain.ok()) << chain.message();
  const auto* chained = dynamic_cast<const ChainedLocalizer*>(chain->get());
  ASSERT_NE(chained, nullptr);
  ASSERT_EQ(chained->stages().size(), plan.size());
  std::vector<std::string> names;
  for (size_t i = 0; i < plan.size(); ++i) {
    const auto& stage = chained->stages()[i];
    names.push_back(stage->name());
    if (const auto* learned = dynamic_cast<const LearnedLocalizer*>(stage.get())) {
      ASSERT_TRUE(plan[i].learned()) << i;
      EXPECT_EQ(learned->options().seed, plan[i].options.seed) << i;
      EXPECT_EQ(learned->options().forward_only, plan[i].options.forward_only) << i;
      EXPECT_EQ(learned->options().score_final, plan[i].options.score_final) << i;
    } else {
      EXPECT_FALSE(plan[i].learned()) << i;
      EXPECT_EQ(stage, plan[i].kind == StageKind::kNmi ? with.nmi : with.manhattan) << i;
    }
  }
  // The k-th stage of a kind runs the k-th network of that kind; the NMI polish's last
  // translation stage repeats the last one.
  EXPECT_EQ(names, (std::vector<std::string>{"first", "refine0", "refine1", "manhattan", "translation0",
                                             "translation1", "translation2", "forward0", "forward1", "nmi",
                                             "manhattan", "translation2"}));
}

TEST(ChainPlan, MakePlannedStageTakesTheCallersOptions) {
  const auto plan = PlanChain(LearnedLocalizerOptions(), DefaultShape());
  const ChainStages with = NamedStages(DefaultShape());
  LearnedLocalizerOptions changed = plan[1].options;
  changed.max_iterations = 5;
  changed.correct_rotation = false;
  auto stage = MakePlannedStage(plan[1], changed, Room(), with);
  ASSERT_TRUE(stage.ok()) << stage.message();
  const auto* learned = dynamic_cast<const LearnedLocalizer*>(stage->get());
  ASSERT_NE(learned, nullptr);
  EXPECT_EQ(learned->options().max_iterations, 5);
  EXPECT_FALSE(learned->options().correct_rotation);
  // Options that fail their check are refused, the stage named.
  changed.max_iterations = 0;
  auto bad = MakePlannedStage(plan[1], changed, Room(), with);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("refine stage"), std::string::npos) << bad.message();
}

TEST(ChainPlan, MakeChainNamesTheStageItLacks) {
  const ChainShape shape = DefaultShape();
  const auto plan = PlanChain(LearnedLocalizerOptions(), shape);
  ChainStages one_short = NamedStages(shape);
  one_short.translation.pop_back();
  auto chain = MakeChain(plan, Room(), one_short);
  ASSERT_FALSE(chain.ok());
  EXPECT_NE(chain.message().find("translation 8"), std::string::npos) << chain.message();
  ChainStages no_manhattan = NamedStages(shape);
  no_manhattan.manhattan = nullptr;
  chain = MakeChain(plan, Room(), no_manhattan);
  ASSERT_FALSE(chain.ok());
  EXPECT_NE(chain.message().find("manhattan"), std::string::npos) << chain.message();
  // A plan of the first stage alone is that stage, not a chain of one.
  auto alone = MakeChain(PlanChain(LearnedLocalizerOptions(), ChainShape()), Room(), NamedStages(ChainShape()));
  ASSERT_TRUE(alone.ok()) << alone.message();
  EXPECT_NE(dynamic_cast<const LearnedLocalizer*>(alone->get()), nullptr);
}

}  // namespace
}  // namespace camloc::localize
