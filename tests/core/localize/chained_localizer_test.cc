#include "core/localize/chained_localizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/testing.h"

namespace camloc::localize {
namespace {

using camloc::testing::PoseNear;
using ::testing::HasSubstr;

// Moves the pose it is given by `step` in `iterations` equal parts; records where it
// started. Fails or reports cancellation when told to.
class StepStage : public Localizer {
 public:
  StepStage(std::string name, const Eigen::Vector3d& step, int iterations, double value)
      : name_(std::move(name)), step_(step), iterations_(iterations), value_(value) {}
  bool fail = false, cancel = false;
  mutable std::vector<Pose> starts;

  Result<LocalizationResult> Localize(const Frame&, const Pose& initial, Progress*) const override {
    starts.push_back(initial);
    if (fail) return Result<LocalizationResult>::Error("the map is empty");
    LocalizationResult r;
    r.method = name_;
    r.initial = initial;
    Pose p = initial;
    for (int i = 0; i < iterations_; ++i) {
      IterationTrace it;
      it.pose_before = p;
      p = p * Pose(Eigen::Quaterniond::Identity(), step_ / iterations_);
      it.pose_after = p;
      it.total_ms = 1.5;
      r.iterations.push_back(it);
    }
    r.world_from_camera = p;
    r.value = value_;
    r.evaluations = 4 * iterations_;
    r.total_ms = 1.5 * iterations_;
    r.stop_reason = cancel ? StopReason::kCancelled : StopReason::kConverged;
    return r;
  }
  std::string name() const override { return name_; }

 private:
  std::string name_;
  Eigen::Vector3d step_;
  int iterations_;
  double value_;
};

Pose Start() { return Pose(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY())), {1, 2, 3}); }

TEST(ChainedLocalizer, EachStageStartsWhereTheLastEndedAndTheTracesFollowInOrder) {
  auto a = std::make_shared<StepStage>("coarse", Eigen::Vector3d(1, 0, 0), 3, -5.0);
  auto b = std::make_shared<StepStage>("fine", Eigen::Vector3d(0, 0, 0.5), 2, -0.25);
  ChainedLocalizer chain({a, b});
  EXPECT_EQ(chain.name(), "coarse+fine");
  auto r = chain.Localize(Frame{}, Start());
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(a->starts.size(), 1u);
  ASSERT_EQ(b->starts.size(), 1u);
  EXPECT_THAT(a->starts[0], PoseNear(Start(), 1e-9, 1e-12));
  const Pose after_a = Start() * Pose(Eigen::Quaterniond::Identity(), {1, 0, 0});
  EXPECT_THAT(b->starts[0], PoseNear(after_a, 1e-9, 1e-12));
  EXPECT_THAT(r->world_from_camera, PoseNear(after_a * Pose(Eigen::Quaterniond::Identity(), {0, 0, 0.5}), 1e-9, 1e-12));
  EXPECT_THAT(r->initial, PoseNear(Start(), 1e-9, 1e-12));
  EXPECT_EQ(r->method, "coarse+fine");
  EXPECT_DOUBLE_EQ(r->value, -0.25);  // the last stage's
  EXPECT_EQ(r->evaluations, 12 + 8);
  EXPECT_DOUBLE_EQ(r->total_ms, 1.5 * 5);
  EXPECT_EQ(r->stop_reason, StopReason::kConverged);
  ASSERT_EQ(r->iterations.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(r->iterations[i].stage, i < 3 ? 0 : 1) << i;
    if (i > 0) EXPECT_THAT(r->iterations[i].pose_before, PoseNear(r->iterations[i - 1].pose_after, 1e-9, 1e-12)) << i;
  }
  EXPECT_THAT(r->iterations.back().pose_after, PoseNear(r->world_from_camera, 1e-9, 1e-12));
}

TEST(ChainedLocalizer, AFailingStageFailsTheChainNamingIt) {
  auto a = std::make_shared<StepStage>("coarse", Eigen::Vector3d(1, 0, 0), 1, -1.0);
  auto b = std::make_shared<StepStage>("fine", Eigen::Vector3d(0, 0, 1), 1, -1.0);
  b->fail = true;
  auto r = ChainedLocalizer({a, b}).Localize(Frame{}, Start());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("stage 2 (fine): the map is empty"));
}

TEST(ChainedLocalizer, CancellationStopsTheChainWithWhatWasDone) {
  auto a = std::make_shared<StepStage>("coarse", Eigen::Vector3d(1, 0, 0), 2, -1.0);
  auto b = std::make_shared<StepStage>("fine", Eigen::Vector3d(0, 0, 1), 1, -1.0);
  a->cancel = true;
  auto r = ChainedLocalizer({a, b}).Localize(Frame{}, Start());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->stop_reason, StopReason::kCancelled);
  EXPECT_TRUE(b->starts.empty());
  EXPECT_EQ(r->iterations.size(), 2u);
}

TEST(ChainedLocalizer, OneStageIsThatStage) {
  auto a = std::make_shared<StepStage>("only", Eigen::Vector3d(0, 1, 0), 2, -2.0);
  a->fail = true;
  auto failed = ChainedLocalizer({a}).Localize(Frame{}, Start());
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.message(), "the map is empty");
  EXPECT_THROW(ChainedLocalizer({}), CheckError);
  EXPECT_THROW(ChainedLocalizer({a, nullptr}), CheckError);
}

}  // namespace
}  // namespace camloc::localize
