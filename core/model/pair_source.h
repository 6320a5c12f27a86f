// Training pairs and where the trainer gets them from. A pair is a colour image taken at
// the true pose P_i and a depth image of the map rendered at a perturbed pose P_d, with the
// label dP = P_d^-1 * P_i expressed in the depth camera's frame (so P_i = P_d * dP).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/base/status.h"

namespace camloc::model {

struct TrainingPair {
  cv::Mat rgb;    // CV_8UC3, OpenCV BGR order, any size (resized to the network input)
  cv::Mat depth;  // CV_32FC1, metres, 0 = no return, same field of view as rgb
  // CV_32FC1 map intensity rendered with `depth` (its size); needed only by models with
  // ModelConfig::intensity_input, empty otherwise.
  cv::Mat intensity;
  Eigen::Vector3d delta_t_m{0, 0, 0};    // translation of dP, metres, depth camera frame
  Eigen::Vector3d delta_r_rad{0, 0, 0};  // rotation vector of dP, radians
};

// A stream of training pairs. Next() need not be thread-safe (the trainer calls it from one
// thread); an implementation may prepare pairs with worker threads behind it.
class PairSource {
 public:
  virtual ~PairSource() = default;
  // Replaces *pairs with the next `batch` pairs of the stream.
  virtual Status Next(int batch, std::vector<TrainingPair>* pairs) = 0;
  // Moves so that the next pair is the `index`-th pair of the stream (0 = the start). A
  // source that is a deterministic function of its position lets a resumed training run
  // see exactly the pairs an uninterrupted run would have. The default returns an error
  // (the trainer then resumes with whatever pairs come next, and says so).
  virtual Status Seek(int64_t index);
  // Pairs in one pass (a validation set), or -1 for an endless stream.
  virtual int64_t Size() const { return -1; }
  // Free text for the model file (what the pairs are, perturbation ranges).
  virtual std::string Description() const { return {}; }
};

// Cycles over a fixed list of pairs (tests, benchmarks, small validation sets). Seekable.
class InMemoryPairSource : public PairSource {
 public:
  explicit InMemoryPairSource(std::vector<TrainingPair> pairs, std::string description = {});
  Status Next(int batch, std::vector<TrainingPair>* pairs) override;
  Status Seek(int64_t index) override;
  int64_t Size() const override { return static_cast<int64_t>(pairs_.size()); }
  std::string Description() const override { return description_; }

 private:
  std::vector<TrainingPair> pairs_;
  std::string description_;
  int64_t next_ = 0;
};

}  // namespace camloc::model
