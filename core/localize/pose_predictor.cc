#include "core/localize/pose_predictor.h"

#include <utility>

#include "core/base/status.h"

namespace camloc::localize {

PoseNetPredictor::PoseNetPredictor(std::shared_ptr<const model::PoseNet> net) : net_(std::move(net)) {
  CAMLOC_CHECK(net_ != nullptr, "PoseNetPredictor needs a network");
}

int PoseNetPredictor::input_width() const { return net_->config().input_width; }
int PoseNetPredictor::input_height() const { return net_->config().input_height; }
bool PoseNetPredictor::has_value() const { return net_->config().has_value_head(); }
std::string PoseNetPredictor::name() const { return model::ArchitectureName(net_->config().arch); }

bool PoseNetPredictor::wants_intensity() const { return net_->takes_intensity(); }
int PoseNetPredictor::depth_splat_px() const { return net_->config().depth_splat_px; }

std::vector<Prediction> PoseNetPredictor::Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                                  const std::vector<cv::Mat>& intensities,
                                                  const std::vector<Pose>& /*world_from_guess*/) const {
  return net_->Predict(rgb, depths, intensities);
}

}  // namespace camloc::localize
