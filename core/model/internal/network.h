// LibTorch side of core/model: the network, the loss, tensors from images, and the file
// layout of models and checkpoints. Private to core/model (and its tests): nothing outside
// includes torch headers.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/model/model_config.h"
#include "core/model/pair_source.h"
#include "core/model/trainer.h"

namespace camloc::model::internal {

// Network outputs for a batch of N pairs.
struct NetOutput {
  torch::Tensor pose;   // N x 6: dP translation (m, 0..2), rotation vector (rad, 3..5)
  torch::Tensor value;  // N x 1 state value V; undefined for PoseRegression
};

// Convolution 3x3 (no bias), batch norm; ReLU is applied by the caller.
struct ConvBnImpl : torch::nn::Module {
  ConvBnImpl(int in, int out, int stride);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv2d conv{nullptr};
  torch::nn::BatchNorm2d bn{nullptr};
};
TORCH_MODULE(ConvBn);

// Stacked trunk (the paper's), 7 convolution layers (c = base_channels, input C x H x W,
// C = 4 or 5 with the intensity plane):
//   1: C -> c, stride 2
//   2: c -> 2c, stride 2;   3: 2c -> 2c, + output of 2 (residual)
//   4: 2c -> 4c, stride 2;  5: 4c -> 4c, + output of 4
//   6: 4c -> 8c, stride 2;  7: 8c -> 8c, + output of 6
// Correlation trunk: the colour planes and the depth (+ intensity) planes each go through
// an encoder of the shape of layers 1-5 (r1..r5, d1..d5, 1/8 resolution, 4c channels);
// their correlation over displacements of +-r cells, (2r + 1)^2 channels, is stacked with
// the colour features and goes through 6 ((2r + 1)^2 + 4c -> 8c) and 7.
// Both then: adaptive average pooling to pool_height x pool_width, flatten, a shared fully
// connected layer with ReLU, and the heads: pose (6) and, for EnforceNet, value (1).
struct PoseNetworkImpl : torch::nn::Module {
  explicit PoseNetworkImpl(const ModelConfig& config);
  NetOutput forward(const torch::Tensor& x);  // x: N x C x H x W (float)
  // Correlation trunk only. The colour encoder's features (r1..r5) of N x 3 x H x W colour
  // planes, and the rest of the network with those features given: `colour_features` is
  // N x ... or 1 x ... (one image against N depth views, as the localizer asks), so that an
  // image's features can be computed once and reused (PoseNet::Predict does).
  torch::Tensor encode_colour(const torch::Tensor& colour);
  NetOutput forward_with_colour(const torch::Tensor& x, const torch::Tensor& colour_features);

  ModelConfig config;
  ConvBn l1{nullptr}, l2{nullptr}, l3{nullptr}, l4{nullptr}, l5{nullptr}, l6{nullptr},
      l7{nullptr};
  ConvBn r1{nullptr}, r2{nullptr}, r3{nullptr}, r4{nullptr}, r5{nullptr};  // correlation:
  ConvBn d1{nullptr}, d2{nullptr}, d3{nullptr}, d4{nullptr}, d5{nullptr};  // encoders
  torch::nn::AdaptiveAvgPool2d pool{nullptr};
  torch::nn::Linear fc{nullptr}, pose_head{nullptr}, value_head{nullptr};

 private:
  NetOutput tail(torch::Tensor h);  // layers 6, 7, pooling, fc and the heads
};
TORCH_MODULE(PoseNetwork);

// Correlation of two feature maps (N x C x H x W each): channel k = dy * (2r + 1) + dx of
// the output is mean_c a[c, y, x] * b[c, y + dy - r, x + dx - r] (b zero outside).
torch::Tensor Correlation(const torch::Tensor& a, const torch::Tensor& b, int radius);

// Builds a network with weights initialised from config.seed (torch's global generator is
// seeded with it).
PoseNetwork MakeNetwork(const ModelConfig& config);
int64_t CountParameters(PoseNetwork& net);

// The loss of the paper (per-sample L2 norms, averaged over the batch):
//   L_pose  = a1 |dr - dr^|_2 + a2 |dt - dt^|_2
//   S       = -L_pose of the same sample, detached (no gradient through the label)
//   L_value = a3 |S - V|
//   total   = L_pose (+ L_value when `with_value`)
struct LossTerms {
  torch::Tensor total;             // scalar
  torch::Tensor pose;              // scalar, mean of pose_per_sample
  torch::Tensor value;             // scalar, 0 when not with_value
  torch::Tensor pose_per_sample;   // N
  torch::Tensor value_label;       // N, S (detached); undefined when not with_value
};
LossTerms ComputeLoss(const NetOutput& out, const torch::Tensor& target /*N x 6*/,
                      bool with_value, const LossWeights& weights);

// N x C x H x W input of pairs / of one colour image with several depth images (and, for
// a model with intensity_input, the intensity images rendered with them: same count and
// sizes; CheckError when missing).
torch::Tensor InputFromPairs(const std::vector<TrainingPair>& pairs, const ModelConfig& config);
torch::Tensor InputFromImages(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                              const ModelConfig& config, const std::vector<cv::Mat>& intensities = {});
// N x 6 targets [dt; dr].
torch::Tensor TargetFromPairs(const std::vector<TrainingPair>& pairs);

// --- files -------------------------------------------------------------------------------
// A model or checkpoint is one torch archive (zip) holding
//   camloc_kind        "camloc-model" or "camloc-checkpoint"
//   camloc_format      kModelFormatVersion
//   camloc_config      ModelConfigToJson text
//   net__<name>        every parameter and buffer ('.' of the name written as "__")
// and, in checkpoints, the optimizer, the step and the RNG state (see trainer.cc).
inline constexpr const char* kModelKind = "camloc-model";
inline constexpr const char* kCheckpointKind = "camloc-checkpoint";

void WriteHeader(torch::serialize::OutputArchive& archive, const std::string& kind,
                 const ModelConfig& config);
void WriteNetwork(torch::serialize::OutputArchive& archive, PoseNetwork& net);
// Writes to `path` through a temporary file and a rename, so a crash never leaves half a
// file behind.
Status SaveArchive(torch::serialize::OutputArchive& archive, const std::string& path);

// Opens a torch archive; a clear error when the file is missing or not an archive.
Result<std::shared_ptr<torch::serialize::InputArchive>> OpenArchive(const std::string& path);
// Reads kind, format version and config; rejects another kind.
Result<ModelConfig> ReadHeader(torch::serialize::InputArchive& archive,
                               const std::string& expected_kind, const std::string& path);
// Copies every parameter and buffer of `net` from the archive; rejects missing tensors and
// tensors whose shape differs from what the config builds (a mismatched config).
Status ReadNetwork(torch::serialize::InputArchive& archive, PoseNetwork& net,
                   const std::string& path);
// Initialises `net` (built from `config`) from the model file `path`. The stored network
// must be the same as config's but for the depth splat radius (fine-tuning to another
// rendering is allowed) and the intensity plane: config may add it where the stored one
// has none; then the weights of the first convolution that sees the depth for the planes
// both have are copied and those of the intensity plane set to zero, so the widened
// network predicts exactly what the stored one did until training changes it.
Status InitFromModel(const std::string& path, const ModelConfig& config, PoseNetwork& net);

// Saves `net` (switched to eval mode for the file's sake is not needed: parameters and
// batch-norm statistics are stored as they are) as a model file.
Status SaveModel(PoseNetwork& net, const ModelConfig& config, const std::string& path);
// Loads a model file into a fresh network in eval mode.
Result<PoseNetwork> LoadModel(const std::string& path, ModelConfig* config);

// Sets torch's intra-op thread count (<= 0: all hardware threads).
void SetThreads(int threads);

}  // namespace camloc::model::internal
