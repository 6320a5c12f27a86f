// Finding and loading what the GUI opens: a dataset root (ROOT/G<i>/T<t>_J<j>_K<k>/), one
// sequence folder, or a map file. No Qt: unit-tested like core code.
#pragma once

#include <string>
#include <vector>

#include "app/session.h"
#include "core/base/status.h"

namespace camloc::app {

enum class PathKind { kDatasetRoot, kGarage, kSequence, kMap, kTrajectory, kModel, kUnknown };
PathKind ClassifyPath(const std::string& path);

// Sequence folders below a dataset root or a garage folder, sorted ("G0/T0_J0_K0", ...).
std::vector<std::string> ListSequences(const std::string& root);

// A sequence folder: images/*.png, poses.tum (world_from_camera, one a frame; optional),
// calib.yaml. Errors name the file.
Result<SequenceData> LoadSequence(const std::string& dir);

// The map of a sequence: <garage>/map.pcd, the sequence's parent.
std::string MapPathForSequence(const std::string& sequence_dir);

}  // namespace camloc::app
