#include "app/loaders.h"

#include <algorithm>
#include <filesystem>

#include "core/io/trajectory_io.h"

namespace fs = std::filesystem;

namespace camloc::app {

namespace {
bool IsSequenceDir(const fs::path& p) {
  return fs::is_directory(p / "images") && fs::exists(p / "calib.yaml");
}
std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
}  // namespace

PathKind ClassifyPath(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) {
    if (IsSequenceDir(p)) return PathKind::kSequence;
    if (fs::exists(p / "map.pcd")) return PathKind::kGarage;
    if (!ListSequences(path).empty()) return PathKind::kDatasetRoot;
    return PathKind::kUnknown;
  }
  const std::string ext = Lower(p.extension().string());
  if (ext == ".pcd" || ext == ".ply" || ext == ".bin") return PathKind::kMap;
  if (ext == ".tum" || ext == ".txt" || ext == ".csv" || ext == ".kitti") return PathKind::kTrajectory;
  if (ext == ".pt") return PathKind::kModel;
  return PathKind::kUnknown;
}

std::vector<std::string> ListSequences(const std::string& root) {
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path r(root);
  if (!fs::is_directory(r, ec)) return out;
  auto scan = [&](const fs::path& garage, const std::string& prefix) {
    for (const auto& e : fs::directory_iterator(garage, ec))
      if (e.is_directory() && IsSequenceDir(e.path())) out.push_back(prefix + e.path().filename().string());
  };
  if (fs::exists(r / "map.pcd")) {
    scan(r, "");
  } else {
    for (const auto& g : fs::directory_iterator(r, ec))
      if (g.is_directory() && fs::exists(g.path() / "map.pcd")) scan(g.path(), g.path().filename().string() + "/");
  }
  std::sort(out.begin(), out.end());
  return out;
}

Result<SequenceData> LoadSequence(const std::string& dir) {
  const fs::path d(dir);
  if (!IsSequenceDir(d))
    return Result<SequenceData>::Error(dir + ": not a sequence folder (expected images/ and calib.yaml)");
  SequenceData s;
  s.dir = dir;
  s.name = d.filename().string();
  if (s.name.empty()) s.name = d.parent_path().filename().string();
  auto calib = io::ReadCalibration((d / "calib.yaml").string());
  if (!calib.ok()) return calib.status();
  s.calib = *calib;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d / "images", ec)) {
    const std::string ext = Lower(e.path().extension().string());
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") s.image_paths.push_back(e.path().string());
  }
  std::sort(s.image_paths.begin(), s.image_paths.end());
  if (s.image_paths.empty()) return Result<SequenceData>::Error((d / "images").string() + ": no images");
  if (fs::exists(d / "poses.tum")) {
    auto gt = io::ReadTrajectory((d / "poses.tum").string(), io::TrajectoryFormat::kTum);
    if (!gt.ok()) return gt.status();
    if (gt->size() != s.image_paths.size())
      return Result<SequenceData>::Error((d / "poses.tum").string() + ": " + std::to_string(gt->size()) +
                                         " poses for " + std::to_string(s.image_paths.size()) + " images");
    s.gt = std::move(*gt);
  }
  return s;
}

std::string MapPathForSequence(const std::string& sequence_dir) {
  return (fs::path(sequence_dir).parent_path() / "map.pcd").string();
}

}  // namespace camloc::app
