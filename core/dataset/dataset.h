// Reads a camloc data set (layout.h): garages, their maps, sequences, frames (lazily), splits.
#pragma once

#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/dataset/layout.h"
#include "core/dataset/splits.h"
#include "core/geometry/point_cloud.h"
#include "core/geometry/trajectory.h"
#include "core/io/calibration_io.h"

namespace camloc::dataset {

struct GarageInfo {
  int index = 0;
  std::string dir;       // ROOT/G<i>
  std::string map_path;  // ROOT/G<i>/map.pcd
  double width_m = 0, depth_m = 0, height_m = 0;
  size_t map_points = 0;
};

struct SequenceInfo {
  std::string name;  // "G0/T0_J0_K0"
  SequenceId id;
  std::string dir;
  int frames = 0;
  int width = 0, height = 0;
};

// One sequence: calibration and poses loaded on open, images on demand.
class Sequence {
 public:
  const SequenceInfo& info() const { return info_; }
  int size() const { return info_.frames; }
  const io::Calibration& calibration() const { return calib_; }
  // world_from_camera (OpenCV camera frame), one pose per frame, time-stamped.
  const Trajectory& world_from_camera() const { return poses_; }
  std::string ImagePath(int frame) const;
  Result<cv::Mat> LoadImage(int frame) const;  // CV_8UC3 BGR

 private:
  friend class Dataset;
  SequenceInfo info_;
  io::Calibration calib_;
  Trajectory poses_;
};

class Dataset {
 public:
  // Lists ROOT: garages (G<i> with meta.json) and their complete sequences (with
  // meta.json; temporary folders of interrupted runs are ignored). Reads splits.json when
  // present, else computes the splits for the sequences found.
  static Result<Dataset> Open(const std::string& root);

  const std::string& root() const { return root_; }
  const std::vector<GarageInfo>& garages() const { return garages_; }
  const std::vector<SequenceInfo>& sequences() const { return sequences_; }
  const SequenceInfo* Find(const std::string& name) const;
  Result<Sequence> OpenSequence(const std::string& name) const;
  Result<PointCloud> LoadMap(int garage) const;
  const Splits& splits() const { return splits_; }
  // The frames of one part of a setting (fails when the setting is unavailable).
  Result<std::vector<FrameRef>> SplitFrames(Setting s, TrainingMode m, Part p) const { return splits_.Frames(s, m, p); }

 private:
  std::string root_;
  std::vector<GarageInfo> garages_;
  std::vector<SequenceInfo> sequences_;
  Splits splits_;
};

}  // namespace camloc::dataset
