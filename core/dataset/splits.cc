#include "core/base/json_int.h"
#include "core/dataset/splits.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "core/base/enum_names.h"

namespace camloc::dataset {

using nlohmann::json;

constexpr EnumName<Setting> kSettingNames[] = {{Setting::kSpst, "SPST"},
                                               {Setting::kSpdt, "SPDT"},
                                               {Setting::kSpdtdc, "SPDTDC"},
                                               {Setting::kDpdt, "DPDT"},
                                               {Setting::kAll, "ALL"}};
constexpr EnumName<TrainingMode> kModeNames[] = {{TrainingMode::kPure, "pure"}, {TrainingMode::kMix, "mix"}};
constexpr EnumName<Part> kPartNames[] = {{Part::kTrain, "train"}, {Part::kVal, "val"}, {Part::kTest, "test"}};

const char* SettingName(Setting s) { return NameOf(kSettingNames, s); }
const char* TrainingModeName(TrainingMode m) { return NameOf(kModeNames, m); }
const char* PartName(Part p) { return NameOf(kPartNames, p); }
std::vector<Setting> AllSettings() {
  std::vector<Setting> all;
  for (const auto& entry : kSettingNames) all.push_back(entry.value);
  return all;
}

Result<Setting> ParseSetting(const std::string& name) {
  return ParseName(kSettingNames, name, "setting", NameCase::kIgnore);
}

Result<TrainingMode> ParseTrainingMode(const std::string& name) {
  return ParseName(kModeNames, name, "training mode");
}

SequenceParts SplitFrames(int n, double tf, double vf) {
  SequenceParts p;
  p.frames = n;
  const int a = std::clamp(static_cast<int>(std::lround(tf * n)), 0, n);
  const int b = std::clamp(static_cast<int>(std::lround((tf + vf) * n)), a, n);
  p.train = {0, a};
  p.val = {a, b};
  p.test = {b, n};
  return p;
}

Splits MakeSplits(const std::map<std::string, int>& seq, double tf, double vf) {
  Splits s;
  s.train_fraction = tf;
  s.val_fraction = vf;
  std::map<std::string, SequenceId> ids;
  for (const auto& [name, n] : seq) {
    auto id = ParseSequenceName(name);
    if (!id.ok()) continue;
    ids[name] = *id;
    s.sequences[name] = SplitFrames(n, tf, vf);
  }
  using Pred = std::function<bool(const SequenceId&)>;
  auto pick = [&](const Pred& p) {
    std::vector<std::string> out;
    for (const auto& [name, id] : ids)
      if (p(id)) out.push_back(name);
    return out;
  };
  auto make = [&](Setting st, const char* desc, const Pred& test, const Pred& pure, const Pred& mix) {
    SettingSplit ss;
    ss.description = desc;
    ss.pure.train = ss.pure.val = pick(pure);
    ss.mix.train = ss.mix.val = pick(mix);
    ss.pure.test = ss.mix.test = pick(test);
    ss.available = !ss.pure.test.empty() && !ss.pure.train.empty();
    s.settings[SettingName(st)] = ss;
  };
  const Pred base = [](const SequenceId& i) { return i.garage == 0 && i.time == 0 && i.mounting == 0; };
  make(Setting::kSpst, "same place, same time: G0 T0 K0",
       base, base, [](const SequenceId& i) { return i.garage == 0 && i.mounting == 0; });
  make(Setting::kSpdt, "same place, different time: test G0 T>=1 K0",
       [](const SequenceId& i) { return i.garage == 0 && i.time >= 1 && i.mounting == 0; }, base,
       [](const SequenceId& i) { return i.garage == 0 && i.mounting == 0; });
  make(Setting::kSpdtdc, "same place, different time, different camera: test G0 T>=1 K>=1",
       [](const SequenceId& i) { return i.garage == 0 && i.time >= 1 && i.mounting >= 1; }, base,
       [](const SequenceId& i) { return i.garage == 0; });
  make(Setting::kDpdt, "different place, different time: test G>=1 T>=1 K0",
       [](const SequenceId& i) { return i.garage >= 1 && i.time >= 1 && i.mounting == 0; }, base,
       [](const SequenceId& i) { return i.garage == 0; });
  make(Setting::kAll, "every sequence",
       [](const SequenceId&) { return true; }, [](const SequenceId& i) { return i.time == 0 && i.mounting == 0; },
       [](const SequenceId&) { return true; });
  return s;
}

Result<std::vector<FrameRef>> Splits::Frames(Setting st, TrainingMode m, Part p) const {
  auto it = settings.find(SettingName(st));
  if (it == settings.end()) return Result<std::vector<FrameRef>>::Error(std::string("splits: no setting ") + SettingName(st));
  if (!it->second.available)
    return Result<std::vector<FrameRef>>::Error(std::string("splits: setting ") + SettingName(st) +
                                                " is not available in this data set (" + it->second.description + ")");
  const SplitLists& l = it->second.lists(m);
  const auto& names = p == Part::kTrain ? l.train : p == Part::kVal ? l.val : l.test;
  std::vector<FrameRef> out;
  for (const auto& n : names) {
    auto sq = sequences.find(n);
    if (sq == sequences.end()) return Result<std::vector<FrameRef>>::Error("splits: sequence " + n + " has no frame parts");
    const FrameRange r = p == Part::kTrain ? sq->second.train : p == Part::kVal ? sq->second.val : sq->second.test;
    for (int f = r.begin; f < r.end; ++f) out.push_back({n, f});
  }
  return out;
}

std::string SplitsToJson(const Splits& s) {
  json j;
  j["format"] = "camloc-splits";
  j["version"] = 1;
  j["split_by"] = "keyframes: contiguous train/val/test parts along every sequence";
  j["fractions"] = {{"train", s.train_fraction}, {"val", s.val_fraction}, {"test", 1.0 - s.train_fraction - s.val_fraction}};
  json seqs = json::object();
  for (const auto& [name, p] : s.sequences)
    seqs[name] = {{"frames", p.frames}, {"train", {p.train.begin, p.train.end}}, {"val", {p.val.begin, p.val.end}},
                  {"test", {p.test.begin, p.test.end}}};
  j["sequences"] = seqs;
  json st = json::object();
  for (const auto& [name, ss] : s.settings) {
    auto lists = [](const SplitLists& l) { return json{{"train", l.train}, {"val", l.val}, {"test", l.test}}; };
    st[name] = {{"description", ss.description}, {"available", ss.available}, {"pure", lists(ss.pure)}, {"mix", lists(ss.mix)}};
  }
  j["settings"] = st;
  return j.dump(2) + "\n";
}

Status WriteSplitsJson(const std::string& path, const Splits& s) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) return Status::Error("cannot write " + tmp);
    f << SplitsToJson(s);
    if (!f.good()) return Status::Error("cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Status::Error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  return Status::Ok();
}

Result<Splits> ReadSplitsJson(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Result<Splits>::Error("cannot open " + path);
  json j;
  try {
    j = json::parse(f);
  } catch (const json::parse_error& e) {
    return Result<Splits>::Error(path + ": not valid JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const json::exception& e) {  // e.g. a number out of range
    return Result<Splits>::Error(path + ": not valid JSON: " + e.what());
  }
  Splits s;
  try {
    if (j.value("format", "") != "camloc-splits")
      return Result<Splits>::Error(path + ": field 'format': expected \"camloc-splits\"");
    s.train_fraction = j.at("fractions").at("train").get<double>();
    s.val_fraction = j.at("fractions").at("val").get<double>();
    for (const auto& item : j.at("sequences").items()) {
      const std::string& name = item.key();
      const json& v = item.value();
      SequenceParts p;
      p.frames = JsonInt<int>(v.at("frames"));
      auto range = [&](const char* key) {
        const auto& a = v.at(key);
        return FrameRange{JsonInt<int>(a.at(0)), JsonInt<int>(a.at(1))};
      };
      p.train = range("train");
      p.val = range("val");
      p.test = range("test");
      s.sequences[name] = p;
    }
    for (const auto& [name, v] : j.at("settings").items()) {
      SettingSplit ss;
      ss.description = v.value("description", "");
      ss.available = v.at("available").get<bool>();
      auto lists = [](const json& l) {
        SplitLists o;
        o.train = l.at("train").get<std::vector<std::string>>();
        o.val = l.at("val").get<std::vector<std::string>>();
        o.test = l.at("test").get<std::vector<std::string>>();
        return o;
      };
      ss.pure = lists(v.at("pure"));
      ss.mix = lists(v.at("mix"));
      s.settings[name] = ss;
    }
  } catch (const json::exception& e) {
    return Result<Splits>::Error(path + ": " + e.what());
  }
  return s;
}

}  // namespace camloc::dataset
