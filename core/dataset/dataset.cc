#include "core/base/json_int.h"
#include "core/dataset/dataset.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"

namespace camloc::dataset {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
Result<json> ReadJson(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Result<json>::Error("cannot open " + path);
  try {
    return json::parse(f);
  } catch (const json::parse_error& e) {
    return Result<json>::Error(path + ": not valid JSON at byte " + std::to_string(e.byte));
  } catch (const json::exception& e) {  // e.g. a number out of range
    return Result<json>::Error(path + ": not valid JSON: " + e.what());
  }
}
}  // namespace

std::string Sequence::ImagePath(int frame) const {
  return info_.dir + "/" + kImagesDir + "/" + ImageFileName(frame);
}

Result<cv::Mat> Sequence::LoadImage(int frame) const {
  if (frame < 0 || frame >= info_.frames)
    return Result<cv::Mat>::Error(info_.name + ": frame " + std::to_string(frame) + " out of range [0, " +
                                  std::to_string(info_.frames) + ")");
  return io::ReadColorImage(ImagePath(frame));
}

Result<Dataset> Dataset::Open(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return Result<Dataset>::Error("data set: " + root + " is not a folder");
  Dataset d;
  d.root_ = root;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(root, ec)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  for (const auto& gdir : entries) {
    auto gi = ParseGarageDirName(gdir.filename().string());
    if (!gi.ok() || !fs::is_directory(gdir)) continue;
    const std::string meta_path = (gdir / kMetaFile).string();
    if (!fs::exists(meta_path)) continue;  // survey not finished
    auto meta = ReadJson(meta_path);
    if (!meta.ok()) return Result<Dataset>::Error("data set: " + meta.message());
    GarageInfo g;
    g.index = *gi;
    g.dir = gdir.string();
    g.map_path = (gdir / kMapFile).string();
    try {
      g.width_m = meta->at("width_m").get<double>();
      g.depth_m = meta->at("depth_m").get<double>();
      g.height_m = meta->at("height_m").get<double>();
      g.map_points = JsonInt<size_t>(meta->at("map").at("points"));
    } catch (const json::exception& e) {
      return Result<Dataset>::Error("data set: " + meta_path + ": " + e.what());
    }
    d.garages_.push_back(g);
    std::vector<fs::path> seqs;
    for (const auto& e : fs::directory_iterator(gdir, ec)) seqs.push_back(e.path());
    std::sort(seqs.begin(), seqs.end());
    for (const auto& sdir : seqs) {
      auto id = ParseSequenceDirName(sdir.filename().string(), g.index);
      if (!id.ok() || !fs::is_directory(sdir)) continue;  // also skips .tmp-* folders
      const std::string smeta_path = (sdir / kMetaFile).string();
      if (!fs::exists(smeta_path)) continue;
      auto sm = ReadJson(smeta_path);
      if (!sm.ok()) return Result<Dataset>::Error("data set: " + sm.message());
      SequenceInfo si;
      si.id = *id;
      si.name = SequenceName(*id);
      si.dir = sdir.string();
      try {
        si.frames = JsonInt<int>(sm->at("frames"));
        si.width = JsonInt<int>(sm->at("image_width"));
        si.height = JsonInt<int>(sm->at("image_height"));
      } catch (const json::exception& e) {
        return Result<Dataset>::Error("data set: " + smeta_path + ": " + e.what());
      }
      if (si.frames < 1) return Result<Dataset>::Error("data set: " + smeta_path + ": field 'frames': expected >= 1");
      d.sequences_.push_back(si);
    }
  }
  std::sort(d.sequences_.begin(), d.sequences_.end(),
            [](const SequenceInfo& a, const SequenceInfo& b) { return a.id < b.id; });
  const std::string split_path = root + "/" + kSplitsFile;
  if (fs::exists(split_path)) {
    auto s = ReadSplitsJson(split_path);
    if (!s.ok()) return Result<Dataset>::Error("data set: " + s.message());
    d.splits_ = std::move(*s);
  } else {
    std::map<std::string, int> frames;
    for (const auto& s : d.sequences_) frames[s.name] = s.frames;
    d.splits_ = MakeSplits(frames);
  }
  return d;
}

const SequenceInfo* Dataset::Find(const std::string& name) const {
  for (const auto& s : sequences_)
    if (s.name == name) return &s;
  return nullptr;
}

Result<Sequence> Dataset::OpenSequence(const std::string& name) const {
  const SequenceInfo* si = Find(name);
  if (!si) return Result<Sequence>::Error("data set " + root_ + ": no complete sequence named '" + name + "'");
  Sequence s;
  s.info_ = *si;
  auto calib = io::ReadCalibrationYaml(si->dir + "/" + kCalibFile);
  if (!calib.ok()) return Result<Sequence>::Error(calib.message());
  s.calib_ = std::move(*calib);
  auto poses = io::ReadTrajectory(si->dir + "/" + kPosesFile, io::TrajectoryFormat::kTum);
  if (!poses.ok()) return Result<Sequence>::Error(poses.message());
  if (static_cast<int>(poses->size()) != si->frames)
    return Result<Sequence>::Error(si->dir + "/" + kPosesFile + ": " + std::to_string(poses->size()) +
                                   " poses, expected one per frame (" + std::to_string(si->frames) + ")");
  s.poses_ = std::move(*poses);
  return s;
}

Result<PointCloud> Dataset::LoadMap(int garage) const {
  for (const auto& g : garages_)
    if (g.index == garage) return io::ReadPointCloud(g.map_path);
  return Result<PointCloud>::Error("data set " + root_ + ": no garage G" + std::to_string(garage));
}

}  // namespace camloc::dataset
