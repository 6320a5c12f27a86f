#include "core/model/model_config.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/testing/testing.h"

namespace camloc::model {
namespace {

using ::testing::HasSubstr;

TEST(ModelConfigTest, JsonRoundTrip) {
  ModelConfig c;
  c.arch = Architecture::kPoseRegression;
  c.input_width = 96;
  c.input_height = 72;
  c.base_channels = 12;
  c.pool_width = 3;
  c.pool_height = 2;
  c.hidden_units = 64;
  c.normalization.bgr_mean = {0.1, 0.2, 0.3};
  c.normalization.bgr_std = {0.4, 0.5, 0.6};
  c.normalization.depth_near_m = 0.3;
  c.normalization.depth_far_m = 42.5;
  c.training_data = "garage G_1, +-0.5 m";
  c.seed = 1234567890123ULL;
  c.trained_steps = 77;
  auto back = ModelConfigFromJson(ModelConfigToJson(c), "mem");
  ASSERT_TRUE(back.ok()) << back.message();
  std::string diff;
  EXPECT_TRUE(SameNetwork(c, *back, &diff)) << diff;
  EXPECT_EQ(back->training_data, c.training_data);
  EXPECT_EQ(back->seed, c.seed);
  EXPECT_EQ(back->trained_steps, 77);
}

TEST(ModelConfigTest, BadJsonNamesTheProblem) {
  auto r = ModelConfigFromJson("{\"arch\": ", "m.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("m.json"));
  EXPECT_THAT(r.message(), HasSubstr("byte"));

  nlohmann::json j = nlohmann::json::parse(ModelConfigToJson(ModelConfig{}));
  j["arch"] = "resnet";
  r = ModelConfigFromJson(j.dump(), "m.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("resnet"));

  j = nlohmann::json::parse(ModelConfigToJson(ModelConfig{}));
  j["input_width"] = "wide";
  r = ModelConfigFromJson(j.dump(), "m.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("input_width"));

  j = nlohmann::json::parse(ModelConfigToJson(ModelConfig{}));
  j["dropout"] = 0.5;
  r = ModelConfigFromJson(j.dump(), "m.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("unknown field 'dropout'"));

  j = nlohmann::json::parse(ModelConfigToJson(ModelConfig{}));
  j["format_version"] = kModelFormatVersion + 1;
  r = ModelConfigFromJson(j.dump(), "m.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("format_version"));

  j = nlohmann::json::parse(ModelConfigToJson(ModelConfig{}));
  j["normalization"]["depth_far_m"] = 0.1;  // below near
  r = ModelConfigFromJson(j.dump(), "m.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("depth_far_m"));
}

TEST(ModelConfigTest, CheckRejectsOutOfRangeFields) {
  ModelConfig c;
  EXPECT_TRUE(c.Check().ok());
  c.input_width = 8;
  EXPECT_THAT(c.Check().message(), HasSubstr("input_width"));
  c = ModelConfig{};
  c.normalization.bgr_std[1] = 0;
  EXPECT_THAT(c.Check().message(), HasSubstr("bgr_std"));
}

TEST(ModelConfigTest, SameNetworkNamesTheDifference) {
  ModelConfig a, b;
  b.training_data = "other";  // not part of the network
  b.seed = 99;
  EXPECT_TRUE(SameNetwork(a, b));
  b.hidden_units = 128;
  std::string diff;
  EXPECT_FALSE(SameNetwork(a, b, &diff));
  EXPECT_THAT(diff, HasSubstr("hidden_units 256 vs 128"));
  b = a;
  b.intensity_input = true;
  EXPECT_FALSE(SameNetwork(a, b, &diff));
  EXPECT_THAT(diff, HasSubstr("intensity_input false vs true"));
  a.intensity_input = true;
  a.normalization.intensity_scale = 1.0;  // KITTI-like reflectance in [0, 1]
  EXPECT_FALSE(SameNetwork(a, b, &diff));
  EXPECT_THAT(diff, HasSubstr("intensity_scale"));
}

TEST(ModelConfigTest, IntensityPlaneRoundTripsAndOldFilesHaveNone) {
  ModelConfig c;
  c.intensity_input = true;
  c.depth_splat_px = 2;
  c.trunk = Trunk::kCorrelation;
  c.correlation_radius = 4;
  c.normalization.intensity_scale = 1.5;
  EXPECT_EQ(c.input_channels(), 5);
  auto back = ModelConfigFromJson(ModelConfigToJson(c), "mem");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_TRUE(back->intensity_input);
  EXPECT_EQ(back->normalization.intensity_scale, 1.5);
  EXPECT_EQ(back->depth_splat_px, 2);
  EXPECT_EQ(back->trunk, Trunk::kCorrelation);
  EXPECT_EQ(back->correlation_radius, 4);
  std::string trunk_diff;
  EXPECT_TRUE(SameNetwork(c, *back, &trunk_diff)) << trunk_diff;
  // A config written before the intensity plane existed: 4 planes.
  nlohmann::json j = nlohmann::json::parse(ModelConfigToJson(ModelConfig()));
  j.erase("intensity_input");
  j.erase("depth_splat_px");
  j.erase("trunk");
  j.erase("correlation_radius");
  j["normalization"].erase("intensity_scale");
  j["normalization"].erase("intensity");
  auto old = ModelConfigFromJson(j.dump(), "old.json");
  ASSERT_TRUE(old.ok()) << old.message();
  EXPECT_FALSE(old->intensity_input);
  EXPECT_EQ(old->input_channels(), 4);
  EXPECT_EQ(old->depth_splat_px, 0);  // the first models: one pixel a point
  EXPECT_EQ(old->trunk, Trunk::kStacked);
  c.normalization.intensity_scale = 0;
  EXPECT_THAT(c.Check().message(), HasSubstr("intensity_scale"));
  c = ModelConfig();
  c.depth_splat_px = 33;
  EXPECT_THAT(c.Check().message(), HasSubstr("depth_splat_px"));
  ModelConfig d;
  d.depth_splat_px = 1;
  std::string diff;
  EXPECT_FALSE(SameNetwork(ModelConfig(), d, &diff));
  EXPECT_THAT(diff, HasSubstr("depth_splat_px 0 vs 1"));
  j["trunk"] = "siamese";
  EXPECT_THAT(ModelConfigFromJson(j.dump(), "old.json").message(), HasSubstr("unknown trunk 'siamese'"));
  j.erase("trunk");
  j["intensity_input"] = "yes";
  EXPECT_THAT(ModelConfigFromJson(j.dump(), "old.json").message(), HasSubstr("intensity_input"));
}

}  // namespace
}  // namespace camloc::model
