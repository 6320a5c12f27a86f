// The network part of the learned localizer, behind an interface so that the iteration can
// be tested with an oracle and run with any model (EnforceNet, PoseRegression).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/geometry/camera.h"
#include "core/geometry/pose.h"
#include "core/model/pose_net.h"

namespace camloc::localize {

using model::Prediction;

class PosePredictor {
 public:
  virtual ~PosePredictor() = default;

  // Input size of the network (pixels): the localizer renders depth at this size.
  virtual int input_width() const = 0;
  virtual int input_height() const = 0;
  // True when predictions carry a value (EnforceNet's value head).
  virtual bool has_value() const = 0;
  virtual std::string name() const = 0;
  // True when predictions need the map intensity rendered with each depth image.
  virtual bool wants_intensity() const { return false; }
  // Splat radius (pixels) the depth images must be rendered with (the model's training).
  virtual int depth_splat_px() const { return 0; }

  // One prediction per depth image, all paired with `rgb` (CV_8UC3 BGR, already at the input
  // size). depths[i] (CV_32FC1 metres, 0 = no return, input size) was rendered at
  // world_from_guess[i]; a network ignores the poses, an oracle uses them. `intensities`
  // is empty unless wants_intensity(); then intensities[i] (CV_32FC1) was rendered with
  // depths[i]. `camera` is the camera at the input size, the one the depths were rendered
  // with. Must be callable from several threads at once.
  virtual std::vector<Prediction> Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                          const std::vector<cv::Mat>& intensities,
                                          const std::vector<Pose>& world_from_guess,
                                          const PinholeCamera& camera) const = 0;
};

// A trained (or freshly initialised) model::PoseNet as a predictor. Defined only when
// camloc is built with core/model (LibTorch).
class PoseNetPredictor : public PosePredictor {
 public:
  explicit PoseNetPredictor(std::shared_ptr<const model::PoseNet> net);
  int input_width() const override;
  int input_height() const override;
  bool has_value() const override;
  std::string name() const override;  // "enforcenet" or "poseregression"
  bool wants_intensity() const override;
  int depth_splat_px() const override;
  std::vector<Prediction> Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                  const std::vector<cv::Mat>& intensities, const std::vector<Pose>& world_from_guess,
                                  const PinholeCamera& camera) const override;
  const model::PoseNet& net() const { return *net_; }

 private:
  std::shared_ptr<const model::PoseNet> net_;
};

// A predictor that averages another's predictions over transformed inputs: it has the
// inner predictor's input size, value head, name and depth needs (`inner` must not be null).
class WrappingPredictor : public PosePredictor {
 public:
  int input_width() const override { return inner_->input_width(); }
  int input_height() const override { return inner_->input_height(); }
  bool has_value() const override { return inner_->has_value(); }
  std::string name() const override { return inner_->name(); }
  bool wants_intensity() const override { return inner_->wants_intensity(); }
  int depth_splat_px() const override { return inner_->depth_splat_px(); }

 protected:
  explicit WrappingPredictor(std::shared_ptr<const PosePredictor> inner);
  std::shared_ptr<const PosePredictor> inner_;
};

// Test-time mirroring: every prediction is the mean of the inner predictor's on the inputs
// and on the inputs flipped left to right, mirrored back (a view of the mirrored world,
// x -> -x in the camera frame: translation (-x, y, z), rotation vector (x, -y, -z)). A
// network's error that belongs to the view, not to the guess, differs between the two, so
// that part of it averages down. The mirror is taken about the principal point, not the
// image centre: the inputs are flipped and then shifted by round(2 cx - (width - 1))
// pixels (depth and intensity filled with 0 = no return, colour with its edge), so that
// they are what the same camera would see of the mirrored world, to half a pixel; for a
// centred principal point that is the plain flip. Values are averaged too. Twice the
// network's work. The second call gets the guesses mirrored too (x -> -x in the world and
// in every camera frame) and the same camera; a predictor that also knows the true pose
// (an oracle) must mirror it likewise.
class MirrorAveragingPredictor : public WrappingPredictor {
 public:
  explicit MirrorAveragingPredictor(std::shared_ptr<const PosePredictor> inner);
  std::vector<Prediction> Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                  const std::vector<cv::Mat>& intensities, const std::vector<Pose>& world_from_guess,
                                  const PinholeCamera& camera) const override;
};

// Test-time shifting: every prediction is the mean of the inner predictor's on the inputs
// moved by each of `shifts` (whole pixels of the input; content at (u, v) goes to
// (u + dx, v + dy), depth and intensity filled with 0 = no return, colour with its edge).
// Moving both images so is what the same cameras turned by one rotation R (the optical axis
// to the ray through (cx + dx, cy + dy)) would see, to first order; a network that reads the
// pose difference off the pair predicts it in the turned frames, so each prediction is
// turned back (translation and rotation vector by R^T) before the mean. A convolutional
// network's error depends on where the structure falls on its strides, so that part of it
// averages down. (0, 0) in `shifts` is the unshifted input. Values are averaged too.
// shifts.size() times the network's work; the guesses passed on are turned with the cameras.
class ShiftAveragingPredictor : public WrappingPredictor {
 public:
  ShiftAveragingPredictor(std::shared_ptr<const PosePredictor> inner, std::vector<cv::Point> shifts);
  std::vector<Prediction> Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                  const std::vector<cv::Mat>& intensities, const std::vector<Pose>& world_from_guess,
                                  const PinholeCamera& camera) const override;
  const std::vector<cv::Point>& shifts() const { return shifts_; }

 private:
  std::vector<cv::Point> shifts_;
};

// The shifts of a pattern: "h" (0, 0), (s, 0), (-s, 0); "hv" those and (0, s), (0, -s).
Result<std::vector<cv::Point>> ShiftPattern(const std::string& pattern, int shift_px);

// The translation stage's predictor (camloc-cli localize --translation-model, the GUI, the
// benchmark): the network, averaged over the mirror image unless `mirror` is false, and
// over `shifts` (each with its mirror) when there are more than the unshifted input.
std::shared_ptr<const PosePredictor> MakeTranslationPredictor(std::shared_ptr<const model::PoseNet> net,
                                                              bool mirror = true,
                                                              std::vector<cv::Point> shifts = {});

}  // namespace camloc::localize
