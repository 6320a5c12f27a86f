#include "core/base/json_int.h"
#include "core/model/model_config.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/base/enum_names.h"

namespace camloc::model {

using nlohmann::json;

constexpr EnumName<Architecture> kArchitectureNames[] = {{Architecture::kEnforceNet, "enforcenet"},
                                                         {Architecture::kPoseRegression, "poseregression"}};

std::string ArchitectureName(Architecture arch) { return NameOf(kArchitectureNames, arch); }

Result<Architecture> ParseArchitecture(const std::string& name) {
  return ParseName(kArchitectureNames, name, "architecture");
}

constexpr EnumName<Trunk> kTrunkNames[] = {{Trunk::kStacked, "stacked"}, {Trunk::kCorrelation, "correlation"}};

std::string TrunkName(Trunk trunk) { return NameOf(kTrunkNames, trunk); }

Result<Trunk> ParseTrunk(const std::string& name) { return ParseName(kTrunkNames, name, "trunk"); }

Status ModelConfig::Check() const {
  auto bad = [](const std::string& field, const std::string& what) {
    return Status::Error("model config: " + field + " " + what);
  };
  if (input_width < 16 || input_width > 4096) return bad("input_width", "must be in [16, 4096]");
  if (input_height < 16 || input_height > 4096)
    return bad("input_height", "must be in [16, 4096]");
  if (base_channels < 1 || base_channels > 512) return bad("base_channels", "must be in [1, 512]");
  if (pool_width < 1 || pool_width > 64) return bad("pool_width", "must be in [1, 64]");
  if (pool_height < 1 || pool_height > 64) return bad("pool_height", "must be in [1, 64]");
  if (hidden_units < 1 || hidden_units > 65536) return bad("hidden_units", "must be in [1, 65536]");
  if (depth_splat_px < 0 || depth_splat_px > 32) return bad("depth_splat_px", "must be in [0, 32]");
  if (correlation_radius < 1 || correlation_radius > 8) return bad("correlation_radius", "must be in [1, 8]");
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(normalization.bgr_mean[c]))
      return bad("normalization.bgr_mean", "must be finite");
    if (!(normalization.bgr_std[c] > 0) || !std::isfinite(normalization.bgr_std[c]))
      return bad("normalization.bgr_std", "must be positive");
  }
  const auto& n = normalization;
  if (!(n.depth_near_m > 0) || !std::isfinite(n.depth_near_m))
    return bad("normalization.depth_near_m", "must be positive");
  if (!(n.depth_far_m > n.depth_near_m) || !std::isfinite(n.depth_far_m))
    return bad("normalization.depth_far_m", "must be larger than depth_near_m");
  if (!(n.intensity_scale > 0) || !std::isfinite(n.intensity_scale))
    return bad("normalization.intensity_scale", "must be positive");
  if (trained_steps < 0) return bad("trained_steps", "must be >= 0");
  return Status::Ok();
}

std::string ModelConfigToJson(const ModelConfig& c) {
  json j;
  j["format_version"] = kModelFormatVersion;
  j["arch"] = ArchitectureName(c.arch);
  j["trunk"] = TrunkName(c.trunk);
  j["correlation_radius"] = c.correlation_radius;
  j["input_width"] = c.input_width;
  j["input_height"] = c.input_height;
  j["base_channels"] = c.base_channels;
  j["pool_width"] = c.pool_width;
  j["pool_height"] = c.pool_height;
  j["hidden_units"] = c.hidden_units;
  j["intensity_input"] = c.intensity_input;
  j["depth_splat_px"] = c.depth_splat_px;
  j["normalization"] = {
      {"color_order", "bgr"},
      {"color", "(value/255 - mean) / std"},
      {"bgr_mean", c.normalization.bgr_mean},
      {"bgr_std", c.normalization.bgr_std},
      {"depth", "near/clamp(d,near,far), 0 = no return"},
      {"depth_near_m", c.normalization.depth_near_m},
      {"depth_far_m", c.normalization.depth_far_m},
      {"intensity", "clamp(i/scale,0,1) where depth has a return, else 0"},
      {"intensity_scale", c.normalization.intensity_scale},
  };
  j["training_data"] = c.training_data;
  j["seed"] = c.seed;
  j["trained_steps"] = c.trained_steps;
  return j.dump(2);
}

namespace {

// Reads j[key] into *out when present; type errors name the field.
template <typename T>
Status ReadField(const json& j, const std::string& key, const std::string& where, T* out) {
  auto it = j.find(key);
  if (it == j.end()) return Status::Ok();
  try {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) *out = JsonInt<T>(*it);
    else *out = it->get<T>();
  } catch (const json::exception& e) {
    return Status::Error(where + ": field '" + key + "' has the wrong type (" +
                         std::string(it->type_name()) + ")");
  }
  return Status::Ok();
}

Status CheckKeys(const json& j, const std::set<std::string>& allowed, const std::string& where) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!allowed.count(it.key())) return Status::Error(where + ": unknown field '" + it.key() + "'");
  }
  return Status::Ok();
}

}  // namespace

Result<ModelConfig> ModelConfigFromJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    return Result<ModelConfig>::Error(source + ": model config is not valid JSON at byte " +
                                      std::to_string(e.byte) + ": " + e.what());
  } catch (const json::exception& e) {  // e.g. a number out of range
    return Result<ModelConfig>::Error(source + ": model config is not valid JSON: " + e.what());
  }
  if (!j.is_object()) return Result<ModelConfig>::Error(source + ": model config must be a JSON object");
  CAMLOC_RETURN_IF_ERROR(CheckKeys(
      j,
      {"format_version", "arch", "trunk", "correlation_radius", "input_width", "input_height", "base_channels", "pool_width",
       "pool_height", "hidden_units", "intensity_input", "depth_splat_px", "normalization", "training_data", "seed", "trained_steps"},
      source));
  int version = -1;
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "format_version", source, &version));
  if (version != kModelFormatVersion) {
    return Result<ModelConfig>::Error(source + ": model format_version " + std::to_string(version) +
                                      " is not supported (expected " +
                                      std::to_string(kModelFormatVersion) + ")");
  }
  if (!j.contains("arch")) return Result<ModelConfig>::Error(source + ": model config lacks 'arch'");
  std::string arch;
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "arch", source, &arch));
  auto parsed = ParseArchitecture(arch);
  if (!parsed) return Result<ModelConfig>::Error(source + ": field 'arch': " + parsed.message());
  ModelConfig c;
  c.arch = *parsed;
  if (j.contains("trunk")) {
    std::string trunk;
    CAMLOC_RETURN_IF_ERROR(ReadField(j, "trunk", source, &trunk));
    auto t = ParseTrunk(trunk);
    if (!t) return Result<ModelConfig>::Error(source + ": field 'trunk': " + t.message());
    c.trunk = *t;
  }
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "correlation_radius", source, &c.correlation_radius));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "input_width", source, &c.input_width));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "input_height", source, &c.input_height));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "base_channels", source, &c.base_channels));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "pool_width", source, &c.pool_width));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "pool_height", source, &c.pool_height));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "hidden_units", source, &c.hidden_units));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "intensity_input", source, &c.intensity_input));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "depth_splat_px", source, &c.depth_splat_px));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "training_data", source, &c.training_data));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "seed", source, &c.seed));
  CAMLOC_RETURN_IF_ERROR(ReadField(j, "trained_steps", source, &c.trained_steps));
  if (j.contains("normalization")) {
    const json& n = j["normalization"];
    const std::string where = source + ": normalization";
    if (!n.is_object()) return Result<ModelConfig>::Error(where + " must be an object");
    CAMLOC_RETURN_IF_ERROR(CheckKeys(n,
                                     {"color_order", "color", "bgr_mean", "bgr_std", "depth",
                                      "depth_near_m", "depth_far_m", "intensity", "intensity_scale"},
                                     where));
    std::string order = "bgr";
    CAMLOC_RETURN_IF_ERROR(ReadField(n, "color_order", where, &order));
    if (order != "bgr")
      return Result<ModelConfig>::Error(where + ": color_order '" + order + "' (expected 'bgr')");
    CAMLOC_RETURN_IF_ERROR(ReadField(n, "bgr_mean", where, &c.normalization.bgr_mean));
    CAMLOC_RETURN_IF_ERROR(ReadField(n, "bgr_std", where, &c.normalization.bgr_std));
    CAMLOC_RETURN_IF_ERROR(ReadField(n, "depth_near_m", where, &c.normalization.depth_near_m));
    CAMLOC_RETURN_IF_ERROR(ReadField(n, "depth_far_m", where, &c.normalization.depth_far_m));
    CAMLOC_RETURN_IF_ERROR(ReadField(n, "intensity_scale", where, &c.normalization.intensity_scale));
  }
  Status ok = c.Check();
  if (!ok.ok()) return Result<ModelConfig>::Error(source + ": " + ok.message());
  return c;
}

bool SameNetwork(const ModelConfig& a, const ModelConfig& b, std::string* difference) {
  std::ostringstream d;
  d << std::boolalpha;
  auto differ = [&](const char* field, auto x, auto y) {
    if (x == y) return false;
    d << field << " " << x << " vs " << y;
    return true;
  };
  const auto& na = a.normalization;
  const auto& nb = b.normalization;
  const bool different =
      differ("arch", ArchitectureName(a.arch), ArchitectureName(b.arch)) ||
      differ("trunk", TrunkName(a.trunk), TrunkName(b.trunk)) ||
      (a.trunk == Trunk::kCorrelation && differ("correlation_radius", a.correlation_radius, b.correlation_radius)) ||
      differ("input_width", a.input_width, b.input_width) ||
      differ("input_height", a.input_height, b.input_height) ||
      differ("base_channels", a.base_channels, b.base_channels) ||
      differ("pool_width", a.pool_width, b.pool_width) ||
      differ("pool_height", a.pool_height, b.pool_height) ||
      differ("hidden_units", a.hidden_units, b.hidden_units) ||
      differ("intensity_input", a.intensity_input, b.intensity_input) ||
      differ("depth_splat_px", a.depth_splat_px, b.depth_splat_px) ||
      differ("bgr_mean[0]", na.bgr_mean[0], nb.bgr_mean[0]) ||
      differ("bgr_mean[1]", na.bgr_mean[1], nb.bgr_mean[1]) ||
      differ("bgr_mean[2]", na.bgr_mean[2], nb.bgr_mean[2]) ||
      differ("bgr_std[0]", na.bgr_std[0], nb.bgr_std[0]) ||
      differ("bgr_std[1]", na.bgr_std[1], nb.bgr_std[1]) ||
      differ("bgr_std[2]", na.bgr_std[2], nb.bgr_std[2]) ||
      differ("depth_near_m", na.depth_near_m, nb.depth_near_m) ||
      differ("depth_far_m", na.depth_far_m, nb.depth_far_m) ||
      (a.intensity_input && differ("intensity_scale", na.intensity_scale, nb.intensity_scale));
  if (different && difference) *difference = d.str();
  return !different;
}

}  // namespace camloc::model
