#include "core/localize/pose_predictor.h"

#include <cmath>
#include <cstdlib>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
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

WrappingPredictor::WrappingPredictor(std::shared_ptr<const PosePredictor> inner) : inner_(std::move(inner)) {
  CAMLOC_CHECK(inner_ != nullptr, "an averaging predictor needs a predictor to average");
}

MirrorAveragingPredictor::MirrorAveragingPredictor(std::shared_ptr<const PosePredictor> inner)
    : WrappingPredictor(std::move(inner)) {}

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

ShiftAveragingPredictor::ShiftAveragingPredictor(std::shared_ptr<const PosePredictor> inner,
                                                 std::vector<cv::Point> shifts)
    : WrappingPredictor(std::move(inner)), shifts_(std::move(shifts)) {
  CAMLOC_CHECK(!shifts_.empty(), "ShiftAveragingPredictor needs at least one shift");
}

std::vector<Prediction> ShiftAveragingPredictor::Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                                         const std::vector<cv::Mat>& intensities,
                                                         const std::vector<Pose>& world_from_guess,
                                                         const PinholeCamera& camera) const {
  std::vector<Prediction> sum;
  for (const cv::Point& s : shifts_) {
    CAMLOC_CHECK(std::abs(s.x) < rgb.cols && std::abs(s.y) < rgb.rows, "shift (", s.x, ", ", s.y,
                 ") px does not fit the ", rgb.cols, "x", rgb.rows, " input");
    std::vector<Prediction> p;
    if (s.x == 0 && s.y == 0) {
      p = inner_->Predict(rgb, depths, intensities, world_from_guess, camera);
    } else {
      const cv::Mat t = (cv::Mat_<double>(2, 3) << 1, 0, s.x, 0, 1, s.y);
      const auto moved = [&t](const cv::Mat& m, bool colour) {
        cv::Mat out;
        cv::warpAffine(m, out, t, m.size(), cv::INTER_NEAREST, colour ? cv::BORDER_REPLICATE : cv::BORDER_CONSTANT,
                       cv::Scalar::all(0));
        return out;
      };
      std::vector<cv::Mat> md, mi;
      for (const cv::Mat& d : depths) md.push_back(moved(d, false));
      for (const cv::Mat& i : intensities) mi.push_back(moved(i, false));
      // R takes the optical axis to the ray of (cx + dx, cy + dy): X' = R X in both cameras.
      const Eigen::Matrix3d r =
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(),
                                             Eigen::Vector3d(s.x / camera.fx, s.y / camera.fy, 1.0))
              .toRotationMatrix();
      std::vector<Pose> turned;  // world_from_camera' = world_from_camera * R^T
      for (const Pose& g : world_from_guess)
        turned.emplace_back(Eigen::Matrix3d(g.rotation().toRotationMatrix() * r.transpose()), g.translation());
      p = inner_->Predict(moved(rgb, true), md, mi, turned, camera);
      for (Prediction& q : p) {
        q.delta_t_m = r.transpose() * q.delta_t_m;
        q.delta_r_rad = r.transpose() * q.delta_r_rad;
      }
    }
    if (sum.empty()) {
      sum = std::move(p);
      continue;
    }
    CAMLOC_CHECK(p.size() == sum.size(), "predictor returned ", p.size(), " predictions for ", sum.size());
    for (size_t i = 0; i < sum.size(); ++i) {
      sum[i].delta_t_m += p[i].delta_t_m;
      sum[i].delta_r_rad += p[i].delta_r_rad;
      sum[i].value += p[i].value;
    }
  }
  const double n = static_cast<double>(shifts_.size());
  for (Prediction& q : sum) {
    q.delta_t_m /= n;
    q.delta_r_rad /= n;
    q.value /= n;
  }
  return sum;
}

Result<std::vector<cv::Point>> ShiftPattern(const std::string& pattern, int shift_px) {
  if (shift_px <= 0) return Status::Error("the shift must be a positive number of pixels, not " + std::to_string(shift_px));
  std::vector<cv::Point> s = {{0, 0}, {shift_px, 0}, {-shift_px, 0}};
  if (pattern == "h") return s;
  if (pattern == "hv") {
    s.emplace_back(0, shift_px);
    s.emplace_back(0, -shift_px);
    return s;
  }
  return Status::Error("unknown shift pattern '" + pattern + "' (h or hv)");
}

std::shared_ptr<const PosePredictor> MakeTranslationPredictor(std::shared_ptr<const model::PoseNet> net, bool mirror,
                                                              std::vector<cv::Point> shifts) {
  std::shared_ptr<const PosePredictor> p = std::make_shared<const PoseNetPredictor>(std::move(net));
  if (mirror) p = std::make_shared<const MirrorAveragingPredictor>(p);
  if (shifts.size() > 1 || (shifts.size() == 1 && shifts[0] != cv::Point(0, 0)))
    p = std::make_shared<const ShiftAveragingPredictor>(p, std::move(shifts));
  return p;
}

}  // namespace camloc::localize
