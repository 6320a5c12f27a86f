#include "core/localize/pose_predictor.h"

#include <cmath>
#include <cstdlib>
#include <opencv2/core.hpp>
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
                                                  const std::vector<Pose>& /*world_from_guess*/,
                                                  const PinholeCamera& /*camera*/) const {
  return net_->Predict(rgb, depths, intensities);
}

MirrorAveragingPredictor::MirrorAveragingPredictor(std::shared_ptr<const PosePredictor> inner)
    : inner_(std::move(inner)) {
  CAMLOC_CHECK(inner_ != nullptr, "MirrorAveragingPredictor needs a predictor");
}

std::vector<Prediction> MirrorAveragingPredictor::Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                                          const std::vector<cv::Mat>& intensities,
                                                          const std::vector<Pose>& world_from_guess,
                                                          const PinholeCamera& camera) const {
  // Pixel u of the mirrored view shows what pixel 2 cx - u shows; the flip puts there what
  // pixel width - 1 - u shows, so the flip is moved right by 2 cx - (width - 1).
  const int shift = static_cast<int>(std::lround(2.0 * camera.cx - (rgb.cols - 1)));
  CAMLOC_CHECK(std::abs(shift) < rgb.cols, "principal point x ", camera.cx, " lies outside the ", rgb.cols,
               "-pixel-wide input");
  const auto flipped = [shift](const cv::Mat& m, bool fill_with_edge) {
    cv::Mat f;
    cv::flip(m, f, 1);
    if (shift == 0) return f;
    cv::Mat out(m.size(), m.type(), cv::Scalar::all(0));
    const int n = std::abs(shift), keep = m.cols - n;
    const cv::Rect src = shift > 0 ? cv::Rect(0, 0, keep, m.rows) : cv::Rect(n, 0, keep, m.rows);
    const cv::Rect dst = shift > 0 ? cv::Rect(n, 0, keep, m.rows) : cv::Rect(0, 0, keep, m.rows);
    f(src).copyTo(out(dst));
    if (fill_with_edge) {
      const int edge = shift > 0 ? n : keep - 1;  // the column next to the filled band
      const cv::Rect band = shift > 0 ? cv::Rect(0, 0, n, m.rows) : cv::Rect(keep, 0, n, m.rows);
      cv::repeat(out.col(edge), 1, n, out(band));
    }
    return out;
  };
  std::vector<cv::Mat> fd, fi;
  for (const cv::Mat& d : depths) fd.push_back(flipped(d, false));
  for (const cv::Mat& i : intensities) fi.push_back(flipped(i, false));
  // The guesses seen in the mirror: x -> -x in the world and in every camera frame.
  const Eigen::Matrix3d m = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  std::vector<Pose> mirrored_guess;
  for (const Pose& p : world_from_guess)
    mirrored_guess.emplace_back(Eigen::Matrix3d(m * p.rotation().toRotationMatrix() * m), m * p.translation());
  std::vector<Prediction> out = inner_->Predict(rgb, depths, intensities, world_from_guess, camera);
  const std::vector<Prediction> back = inner_->Predict(flipped(rgb, true), fd, fi, mirrored_guess, camera);
  CAMLOC_CHECK(out.size() == back.size(), "predictor returned ", back.size(), " predictions for ", out.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].delta_t_m = 0.5 * (out[i].delta_t_m + m * back[i].delta_t_m);
    out[i].delta_r_rad = 0.5 * (out[i].delta_r_rad - m * back[i].delta_r_rad);
    out[i].value = 0.5 * (out[i].value + back[i].value);
  }
  return out;
}

std::shared_ptr<const PosePredictor> MakeTranslationPredictor(std::shared_ptr<const model::PoseNet> net, bool mirror) {
  auto plain = std::make_shared<const PoseNetPredictor>(std::move(net));
  if (!mirror) return plain;
  return std::make_shared<const MirrorAveragingPredictor>(plain);
}

}  // namespace camloc::localize
