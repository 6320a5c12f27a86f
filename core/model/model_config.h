// Configuration of a pose network (EnforceNet or PoseRegression, Chen & Wang): the
// architecture, the input size and the input normalisation. It travels inside every model
// file and checkpoint as JSON, so a model always carries the preprocessing it was trained
// with.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/base/status.h"

namespace camloc::model {

// Version of the model and checkpoint file layout written by this code.
constexpr int kModelFormatVersion = 1;

enum class Architecture {
  kEnforceNet,      // shared trunk, pose head (dP) and value head (V, the resistor module)
  kPoseRegression,  // the same trunk and pose head, no value head
};
// "enforcenet" / "poseregression"
std::string ArchitectureName(Architecture arch);
Result<Architecture> ParseArchitecture(const std::string& name);

// How the trunk compares the colour image with the depth image.
enum class Trunk {
  kStacked,      // the paper's: colour and depth stacked as input planes of one ConvNet
  kCorrelation,  // CMRNet-like: separate colour and depth encoders, a correlation layer
                 // between their 1/8-resolution feature maps, then the shared layers
};
// "stacked" / "correlation"
std::string TrunkName(Trunk trunk);
Result<Trunk> ParseTrunk(const std::string& name);

// How images become the input planes of the network (4, or 5 with the intensity plane).
//
// Colour: the 8-bit colour image in OpenCV's BGR channel order (as io::ReadColorImage
// returns it) is resized to the input size (area averaging when shrinking, bilinear when
// enlarging), then plane c = (value / 255 - mean[c]) / std[c], c = B, G, R.
//
// Depth (float metres, 0 = no return): resized by keeping, in each output pixel, the
// nearest return of the source pixels it covers (sparse returns survive shrinking, no
// return is ever blended with a return), then encoded as inverse depth
//     plane = near_m / clamp(d, near_m, far_m)   for d > 0 (finite), in [near/far, 1];
//     plane = 0                                  for no return (d <= 0 or not finite).
// Inverse depth gives near structure, where a pose error moves points most, the widest
// range, and keeps "no return" apart from every real return.
//
// Intensity (ModelConfig::intensity_input; float map intensity rendered with the depth,
// same pixels): resized with the depth (each output pixel takes the intensity of the
// return the depth keeps), then
//     plane = clamp(intensity / intensity_scale, 0, 1)   where the depth has a return;
//     plane = 0                                          elsewhere.
struct Normalization {
  std::array<double, 3> bgr_mean{0.406, 0.456, 0.485};  // of value / 255, B, G, R
  std::array<double, 3> bgr_std{0.225, 0.224, 0.229};
  double depth_near_m = 0.5;  // closer returns are clamped to this
  double depth_far_m = 80.0;  // farther returns are clamped to this
  double intensity_scale = 255.0;  // map intensity that becomes 1 (camloc's maps: 0-255)
};

struct ModelConfig {
  Architecture arch = Architecture::kEnforceNet;
  Trunk trunk = Trunk::kStacked;
  // Correlation trunk: displacements of +-correlation_radius cells (of 8 input pixels) in x
  // and y are compared, (2r + 1)^2 correlation channels.
  int correlation_radius = 3;
  int input_width = 160;   // pixels; inputs of any size are resized to this
  int input_height = 120;
  // Channels of the first convolution; every stride-2 layer doubles them (16 -> 128).
  int base_channels = 16;
  // The last feature map is average-pooled to this grid (keeps coarse image position,
  // which rotation about the optical axis and forward motion need), then flattened.
  int pool_width = 4;
  int pool_height = 3;
  int hidden_units = 256;  // shared fully connected layer before the two heads
  // A fifth input plane: the map's LiDAR intensity rendered at the guessed pose (lane
  // markings, painted stripes: texture the depth image lacks). Needs a map with intensity.
  bool intensity_input = false;
  // Radius (pixels, at the input size) of the point splats the depth (and intensity) images
  // are rendered with: 0 = one pixel a point, as the first models were trained. The
  // localizer renders with the model's value, so a model always sees what it learned on.
  int depth_splat_px = 0;
  Normalization normalization;
  // Free text: what the network was trained on (garages, sequences, perturbation ranges).
  std::string training_data;
  uint64_t seed = 1;          // weight initialisation seed
  int64_t trained_steps = 0;  // filled by the trainer

  bool has_value_head() const { return arch == Architecture::kEnforceNet; }
  int input_channels() const { return intensity_input ? 5 : 4; }
  // Ok, or a message naming the first out-of-range field.
  Status Check() const;
};

// JSON text of a config (includes "format_version": kModelFormatVersion).
std::string ModelConfigToJson(const ModelConfig& config);
// Parses ModelConfigToJson's output; `source` (a file name) is used in error messages.
// Unknown fields are rejected, missing fields take their defaults except "arch".
Result<ModelConfig> ModelConfigFromJson(const std::string& json, const std::string& source);

// The fields that decide the network's shape and input (all but training_data, seed and
// trained_steps; depth_splat_px included) are equal. On a difference, `*difference` names the field and both values.
bool SameNetwork(const ModelConfig& a, const ModelConfig& b, std::string* difference = nullptr);

}  // namespace camloc::model
