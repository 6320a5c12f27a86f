// Inference with a trained EnforceNet / PoseRegression model, for the localizer and the GUI.
//
// Convention: for a colour image taken at the (unknown) camera pose P_i and a depth image
// of the map rendered at a guessed pose P_d (both world_from_camera), the network predicts
//     dP = P_d^-1 * P_i   in the depth camera's frame (translation m, rotation vector rad),
// so the corrected guess is P_i = P_d * dP.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/geometry/pose.h"
#include "core/model/model_config.h"

namespace camloc::model {

struct Prediction {
  Eigen::Vector3d delta_t_m{0, 0, 0};    // translation of dP, metres, depth camera frame
  Eigen::Vector3d delta_r_rad{0, 0, 0};  // rotation vector of dP, radians
  double value = 0;        // state value V (about -L_pose: closer to 0 is a better guess)
  bool has_value = false;  // false for PoseRegression
  // dP as a pose (depth_camera_from_true_camera): P_i = P_d * delta().
  Pose delta() const { return Pose::FromRotationVector(delta_r_rad, delta_t_m); }
};

class PoseNet {
 public:
  // Reads a model file written by the trainer or by Save(). Rejects with a clear message a
  // missing file, a file that is not a camloc model (e.g. a checkpoint), an unsupported
  // format version, and weights that do not fit the config stored with them.
  static Result<PoseNet> Load(const std::string& path);
  // A network with freshly initialised weights (from config.seed); for tests and tools.
  static Result<PoseNet> Create(const ModelConfig& config);

  PoseNet(PoseNet&&) noexcept;
  PoseNet& operator=(PoseNet&&) noexcept;
  ~PoseNet();

  // One prediction per depth image, all paired with the same colour image. `rgb` is
  // CV_8UC3 (BGR), each depth CV_32FC1 metres (0 = no return); any sizes, resized to the
  // network input (so all images must share the camera's field of view). A model with
  // intensity_input also needs, per depth image, the map intensity rendered with it
  // (CV_32FC1, the depth's size); others ignore `intensities`. Throws CheckError on other
  // image types or missing intensity. May be called from several threads.
  std::vector<Prediction> Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                  const std::vector<cv::Mat>& intensities = {}) const;
  Prediction Predict(const cv::Mat& rgb, const cv::Mat& depth, const cv::Mat& intensity = cv::Mat()) const;
  // True when the model takes the map intensity (ModelConfig::intensity_input).
  bool takes_intensity() const { return config().intensity_input; }

  Status Save(const std::string& path) const;
  const ModelConfig& config() const;
  int64_t parameter_count() const;

 private:
  struct Impl;
  explicit PoseNet(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Sets LibTorch's thread count for training and inference (<= 0: all hardware threads).
// LibTorch here starts with 1 thread; PoseNet::Load/Create set all hardware threads once
// unless this was called before. Either also keeps freed memory in the process
// (RetainFreedMemory, core/base/memory.h), which makes LibTorch calls here several times
// faster.
void SetComputeThreads(int threads);

}  // namespace camloc::model
