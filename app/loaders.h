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

// The bundled chain the GUI opens when started without --model (camloc-cli localize
// --chain default; core/localize/bundled_chain.h), as paths below the resources folder
// ("models/NAME.pt"; camloc::ResourcePath finds them): the refine stages, in order; the
// translation stages, in order (the 320x240 stage, the fine one, the finer one three times
// and the 480x360 one three times); the forward stage after them (the 640x480 network).
std::vector<std::string> BundledRefineModels();
std::vector<std::string> BundledTranslationModels();
std::string BundledForwardModel();

}  // namespace camloc::app
