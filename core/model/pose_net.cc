#include "core/model/pose_net.h"

#include <atomic>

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

struct PoseNet::Impl {
  ModelConfig config;
  mutable internal::PoseNetwork net{nullptr};  // forward() is not const in LibTorch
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
  // One colour image against every depth view: the correlation trunk encodes it once.
  const auto result = impl_->net->forward(input, /*same_colour=*/true);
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
