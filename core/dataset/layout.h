// The on-disk layout of a camloc data set (see the README, "Synthetic garages"):
//
//   ROOT/splits.json                          settings and their train/val/test sequences
//   ROOT/G<i>/map.pcd                         the garage's LiDAR map (world frame)
//   ROOT/G<i>/meta.json                       the garage: size, seed, collection times, survey
//   ROOT/G<i>/T<t>_J<j>_K<k>/images/000000.png ...
//   ROOT/G<i>/T<t>_J<j>_K<k>/poses.tum        world_from_camera, one line per image
//   ROOT/G<i>/T<t>_J<j>_K<k>/calib.yaml       intrinsics + camera_from_vehicle
//   ROOT/G<i>/T<t>_J<j>_K<k>/meta.json        written last: its presence marks completion
//
// i: garage, t: collection time (0 = the survey time), j: trajectory, k: mounting
// (0 forward-facing, 1 side-facing). A sequence is named "G<i>/T<t>_J<j>_K<k>".
#pragma once

#include <string>

#include "core/base/status.h"

namespace camloc::dataset {

struct SequenceId {
  int garage = 0, time = 0, trajectory = 0, mounting = 0;
  bool operator==(const SequenceId& o) const {
    return garage == o.garage && time == o.time && trajectory == o.trajectory && mounting == o.mounting;
  }
  bool operator<(const SequenceId& o) const;
};

std::string GarageDirName(int garage);            // "G0"
std::string SequenceDirName(const SequenceId& id); // "T0_J1_K0"
std::string SequenceName(const SequenceId& id);    // "G0/T0_J1_K0"
// Parses "G<i>/T<t>_J<j>_K<k>" (or the folder part "T<t>_J<j>_K<k>" with garage given).
Result<SequenceId> ParseSequenceName(const std::string& name);
Result<SequenceId> ParseSequenceDirName(const std::string& dir_name, int garage);
Result<int> ParseGarageDirName(const std::string& dir_name);
std::string ImageFileName(int frame);              // "000042.png"
const char* MountingName(int mounting);            // "forward", "side", ...

inline constexpr const char kSplitsFile[] = "splits.json";
inline constexpr const char kMapFile[] = "map.pcd";
inline constexpr const char kMetaFile[] = "meta.json";
inline constexpr const char kPosesFile[] = "poses.tum";
inline constexpr const char kCalibFile[] = "calib.yaml";
inline constexpr const char kImagesDir[] = "images";

}  // namespace camloc::dataset
