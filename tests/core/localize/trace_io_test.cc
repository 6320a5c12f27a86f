#include "core/localize/trace_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/testing/testing.h"

namespace camloc::localize {
namespace {

using camloc::testing::PoseNear;

LocalizationResult SampleResult() {
  std::mt19937_64 rng(3);
  LocalizationResult r;
  r.method = "enforcenet";
  r.initial = camloc::testing::RandomPose(rng, 5);
  r.stop_reason = StopReason::kConverged;
  r.evaluations = 9;
  r.total_ms = 12.5;
  Pose p = r.initial;
  for (int i = 0; i < 2; ++i) {
    IterationTrace it;
    it.pose_before = p;
    for (int j = 0; j < 4; ++j) {
      CandidateTrace c;
      c.world_from_camera = camloc::testing::RandomPose(rng, 5);
      c.delta = camloc::testing::RandomPose(rng, 0.5);
      c.corrected = c.world_from_camera * c.delta;
      c.value = j == 3 ? kNoValue : -0.1 * j;
      it.candidates.push_back(c);
    }
    it.chosen = 1;
    it.pose_after = it.candidates[1].corrected;
    it.value = it.candidates[1].value;
    it.step_trans_m = 0.3;
    it.step_rot_deg = 1.5;
    it.spread_trans_m = 0.25;
    it.spread_rot_deg = 2.5;
    it.render_ms = 1;
    it.predict_ms = 2;
    it.total_ms = 3.5;
    it.stage = i;
    p = it.pose_after;
    r.iterations.push_back(it);
  }
  r.world_from_camera = p;
  r.value = -0.05;
  return r;
}

TEST(TraceIo, RoundTrips) {
  const std::string dir = camloc::testing::MakeTempDir("trace_io");
  const std::string path = dir + "/trace.json";
  std::vector<FrameTrace> frames{{3, 0.3, SampleResult()}, {4, 0.4, SampleResult()}};
  frames[1].result.value = kNoValue;
  frames[1].result.agreeing_starts = 2;  // a multi-start run's frame
  frames[1].result.start_spread_m = 0.125;
  ASSERT_TRUE(WriteTraceJson(path, frames).ok());
  auto back = ReadTraceJson(path);
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_EQ(back->size(), 2u);
  for (size_t f = 0; f < 2; ++f) {
    const auto& a = frames[f].result;
    const auto& b = (*back)[f].result;
    EXPECT_EQ((*back)[f].frame, frames[f].frame);
    EXPECT_DOUBLE_EQ((*back)[f].stamp_s, frames[f].stamp_s);
    EXPECT_EQ(b.method, a.method);
    EXPECT_EQ(b.stop_reason, a.stop_reason);
    EXPECT_EQ(b.evaluations, a.evaluations);
    EXPECT_THAT(b.initial, PoseNear(a.initial, 1e-9, 1e-12));
    EXPECT_THAT(b.world_from_camera, PoseNear(a.world_from_camera, 1e-9, 1e-12));
    EXPECT_EQ(std::isnan(b.value), std::isnan(a.value));
    EXPECT_EQ(b.agreeing_starts, a.agreeing_starts);
    EXPECT_EQ(std::isnan(b.start_spread_m), std::isnan(a.start_spread_m));
    if (f == 1) EXPECT_DOUBLE_EQ(b.start_spread_m, 0.125);
    ASSERT_EQ(b.iterations.size(), a.iterations.size());
    for (size_t i = 0; i < a.iterations.size(); ++i) {
      EXPECT_EQ(b.iterations[i].chosen, 1);
      EXPECT_DOUBLE_EQ(b.iterations[i].total_ms, 3.5);
      EXPECT_EQ(b.iterations[i].stage, a.iterations[i].stage);
      ASSERT_EQ(b.iterations[i].candidates.size(), 4u);
      EXPECT_TRUE(std::isnan(b.iterations[i].candidates[3].value));
      EXPECT_DOUBLE_EQ(b.iterations[i].candidates[2].value, -0.2);
      EXPECT_THAT(b.iterations[i].candidates[2].delta, PoseNear(a.iterations[i].candidates[2].delta, 1e-9, 1e-12));
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(TraceIo, ErrorsNameTheFileAndTheField) {
  const std::string dir = camloc::testing::MakeTempDir("trace_io");
  const std::string path = dir + "/bad.json";
  std::vector<FrameTrace> frames{{0, 0, SampleResult()}};
  std::string text = TraceToJson(frames);
  const auto pos = text.find("\"chosen\"");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 8, "\"chosen_\"");
  std::ofstream(path) << text;
  auto r = ReadTraceJson(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find(path), std::string::npos) << r.message();
  EXPECT_NE(r.message().find("$.frames[0].iterations[0]"), std::string::npos) << r.message();
  EXPECT_NE(r.message().find("chosen"), std::string::npos) << r.message();
  std::ofstream(path) << "{\"format\": ";
  r = ReadTraceJson(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("byte"), std::string::npos) << r.message();
  EXPECT_FALSE(ReadTraceJson(dir + "/missing.json").ok());
  std::filesystem::remove_all(dir);
}

TEST(TraceIo, StageIsOptionalAndNotNegative) {
  const std::string dir = camloc::testing::MakeTempDir("trace_io");
  const std::string path = dir + "/stage.json";
  std::vector<FrameTrace> frames{{0, 0, SampleResult()}};
  std::string text = TraceToJson(frames);
  // Traces written before chained localizers have no "stage": read as stage 0.
  std::string old = text;
  for (size_t pos; (pos = old.find(",\"stage\":")) != std::string::npos;) old.erase(pos, old.find_first_of(",}", pos + 9) - pos);
  ASSERT_EQ(old.find("stage"), std::string::npos) << old;
  std::ofstream(path) << old;
  auto r = ReadTraceJson(path);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ((*r)[0].result.iterations[1].stage, 0);

  const auto pos = text.find("\"stage\":1");
  ASSERT_NE(pos, std::string::npos) << text;
  text.replace(pos, 9, "\"stage\":-1");
  std::ofstream(path) << text;
  r = ReadTraceJson(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("iterations[1].stage: must be >= 0"), std::string::npos) << r.message();

  std::string bad_reason = TraceToJson(frames);
  const auto at = bad_reason.find("\"converged\"");
  ASSERT_NE(at, std::string::npos);
  bad_reason.replace(at, 11, "\"done\"");
  std::ofstream(path) << bad_reason;
  r = ReadTraceJson(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("stop_reason: unknown stop reason 'done' (expected converged, max_iterations or "
                             "cancelled)"),
            std::string::npos)
      << r.message();
  std::filesystem::remove_all(dir);
}

// A quaternion's scale does not matter, but a plain norm overflows for 1e200 components
// (and underflows for 1e-170): such a rotation must read as the unit one it stands for,
// so that writing it gives it back; an all-zero one, or one too large to scale, is refused.
TEST(TraceIo, QuaternionsOfAnyScaleReadAsUnitRotations) {
  const std::string dir = camloc::testing::MakeTempDir("trace_io");
  const std::string path = dir + "/scale.json";
  std::vector<FrameTrace> frames{{0, 0, SampleResult()}};
  frames[0].result.initial = Pose(Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5), Eigen::Vector3d(1, 2, 3));
  const std::string text = TraceToJson(frames);
  const std::string unit = "\"q\":[0.5,-0.5,0.5,0.5]";
  const auto at = text.find(unit);
  ASSERT_NE(at, std::string::npos) << text;
  for (const std::string scale : {"e200", "e-170"}) {
    std::string scaled = text;
    scaled.replace(at, unit.size(), "\"q\":[0.5" + scale + ",-0.5" + scale + ",0.5" + scale + ",0.5" + scale + "]");
    std::ofstream(path) << scaled;
    auto r = ReadTraceJson(path);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_THAT((*r)[0].result.initial, PoseNear(frames[0].result.initial, 1e-12, 1e-12)) << scale;
    ASSERT_TRUE(WriteTraceJson(path, *r).ok());
    r = ReadTraceJson(path);
    ASSERT_TRUE(r.ok()) << scale << ": " << r.message();
    EXPECT_THAT((*r)[0].result.initial, PoseNear(frames[0].result.initial, 1e-12, 1e-12)) << scale;
  }
  // Refused, with the field: all zero, and components so large that even the stable norm is
  // not finite.
  for (const auto& [q, why] : {std::pair<std::string, std::string>{"[0,0,0,0.0]", "zero quaternion"},
                               {"[1.7e308,1.7e308,1.7e308,1.7e308]", "quaternion norm is not finite"}}) {
    std::string bad = text;
    bad.replace(at, unit.size(), "\"q\":" + q);
    std::ofstream(path) << bad;
    const auto r = ReadTraceJson(path);
    ASSERT_FALSE(r.ok()) << q;
    EXPECT_NE(r.message().find("$.frames[0].initial.q: " + why), std::string::npos) << r.message();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camloc::localize
