#include "core/model/pose_net.h"

#include <atomic>
#include <cstring>
#include <deque>
#include <mutex>
#include <utility>

#include "core/model/internal/network.h"

namespace camloc::model {

namespace {
std::atomic<bool> threads_chosen{false};

void EnsureThreads() {
  if (!threads_chosen.exchange(true)) internal::SetThreads(0);
}
}  // namespace

void SetComputeThreads(int threads) {
  threads_chosen.store(true);
  internal::SetThreads(threads);
}

namespace {
bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  const size_t row = a.cols * a.elemSize();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), row) != 0) return false;
  return true;
}
}  // namespace

struct PoseNet::Impl {
  ModelConfig config;
  mutable internal::PoseNetwork net{nullptr};  // forward() is not const in LibTorch

  // Correlation trunk: the colour encoder's features of the last few images, compared by
  // content. The localizer calls Predict several times with one image (every iteration,
  // then the final score), so the image is encoded once a frame, not once a call. The
  // weights never change after Load/Create, so entries never go stale.
  static constexpr size_t kColourCacheSize = 4;  // a few frames localized in parallel
  mutable std::mutex cache_mu;
  mutable std::deque<std::pair<cv::Mat, torch::Tensor>> colour_cache;

  // `colour`: the 1 x 3 x H x W network input planes of `rgb`.
  torch::Tensor ColourFeatures(const cv::Mat& rgb, const torch::Tensor& colour) const {
    {
      std::lock_guard<std::mutex> lock(cache_mu);
      for (const auto& [image, features] : colour_cache)
        if (SameImage(image, rgb)) return features;
    }
    torch::Tensor features = net->encode_colour(colour);
    std::lock_guard<std::mutex> lock(cache_mu);
    colour_cache.emplace_front(rgb.clone(), features);
    if (colour_cache.size() > kColourCacheSize) colour_cache.pop_back();
    return features;
  }
};

PoseNet::PoseNet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PoseNet::PoseNet(PoseNet&&) noexcept = default;
PoseNet& PoseNet::operator=(PoseNet&&) noexcept = default;
PoseNet::~PoseNet() = default;

Result<PoseNet> PoseNet::Load(const std::string& path) {
  EnsureThreads();
  auto impl = std::make_unique<Impl>();
  auto net = internal::LoadModel(path, &impl->config);
  if (!net) return net.status();
  impl->net = *net;
  return PoseNet(std::move(impl));
}

Result<PoseNet> PoseNet::Create(const ModelConfig& config) {
  CAMLOC_RETURN_IF_ERROR(config.Check());
  EnsureThreads();
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  impl->net = internal::MakeNetwork(config);
  impl->net->eval();
  return PoseNet(std::move(impl));
}

std::vector<Prediction> PoseNet::Predict(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                                         const std::vector<cv::Mat>& intensities) const {
  std::vector<Prediction> out;
  if (depths.empty()) return out;
  c10::InferenceMode inference;
  const auto input = internal::InputFromImages(rgb, depths, impl_->config, intensities);
  // One colour image against every depth view: the correlation trunk encodes it once
  // (and reuses the features of an image it saw in an earlier call).
  const auto result =
      impl_->config.trunk == Trunk::kCorrelation
          ? impl_->net->forward_with_colour(input, impl_->ColourFeatures(rgb, input.slice(0, 0, 1).slice(1, 0, 3)))
          : impl_->net->forward(input);
  const auto pose = result.pose.to(torch::kFloat64).contiguous();
  const auto p = pose.accessor<double, 2>();
  torch::Tensor value;
  if (result.value.defined()) value = result.value.to(torch::kFloat64).contiguous();
  out.resize(depths.size());
  for (size_t i = 0; i < depths.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      out[i].delta_t_m[k] = p[i][k];
      out[i].delta_r_rad[k] = p[i][3 + k];
    }
    if (value.defined()) {
      out[i].value = value[static_cast<int64_t>(i)][0].item<double>();
      out[i].has_value = true;
    }
  }
  return out;
}

Prediction PoseNet::Predict(const cv::Mat& rgb, const cv::Mat& depth, const cv::Mat& intensity) const {
  if (intensity.empty()) return Predict(rgb, std::vector<cv::Mat>{depth}).front();
  return Predict(rgb, std::vector<cv::Mat>{depth}, std::vector<cv::Mat>{intensity}).front();
}

Status PoseNet::Save(const std::string& path) const {
  return internal::SaveModel(impl_->net, impl_->config, path);
}

const ModelConfig& PoseNet::config() const { return impl_->config; }

int64_t PoseNet::parameter_count() const { return internal::CountParameters(impl_->net); }

}  // namespace camloc::model
