#include "core/dataset/pair_sampler.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "core/base/mix64.h"
#include "core/io/image_io.h"

namespace camloc::dataset {

namespace {

// Seed of stream `salt` of pair `index`.
uint64_t PairSeed(uint64_t seed, int64_t index, uint64_t salt) {
  return Mix64(Mix64(Mix64(seed) ^ static_cast<uint64_t>(index)) ^ salt);
}

void Augment(const PhotometricAugmentation& a, uint64_t seed, cv::Mat* bgr) {
  if (!a.enabled) return;
  PoseSampler rng(seed);  // its Uniform() is platform-independent
  const double brightness = rng.Uniform(-a.brightness, a.brightness);
  const double contrast = rng.Uniform(1.0 - a.contrast, 1.0 + a.contrast);
  const double g = rng.Uniform(0.0, 1.0);
  const double gamma = std::exp(std::log(1.0 / (1.0 + a.gamma)) * (1 - g) + std::log(1.0 + a.gamma) * g);
  const double sigma = rng.Uniform(0.0, a.noise_sigma);
  const cv::Scalar mean = cv::mean(*bgr);
  const double m = (mean[0] + mean[1] + mean[2]) / 3.0;
  uint8_t lut[256];
  for (int v = 0; v < 256; ++v) {
    double x = std::pow(v / 255.0, gamma) * 255.0;
    x = (x - m) * contrast + m + brightness;
    lut[v] = cv::saturate_cast<uint8_t>(x);
  }
  for (int y = 0; y < bgr->rows; ++y) {
    uint8_t* p = bgr->ptr<uint8_t>(y);
    for (int x = 0; x < bgr->cols * 3; ++x) p[x] = lut[p[x]];
  }
  if (sigma > 0) {
    // Box–Muller on the platform-independent uniform generator.
    for (int y = 0; y < bgr->rows; ++y) {
      uint8_t* p = bgr->ptr<uint8_t>(y);
      for (int x = 0; x < bgr->cols * 3; ++x) {
        const double u1 = std::max(1e-12, rng.Uniform(0, 1)), u2 = rng.Uniform(0, 1);
        const double n = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
        p[x] = cv::saturate_cast<uint8_t>(p[x] + sigma * n);
      }
    }
  }
}

}  // namespace

cv::Mat TrueDepthAsColour(const cv::Mat& depth) {
  CAMLOC_CHECK(depth.type() == CV_32FC1, "TrueDepthAsColour needs a CV_32FC1 depth image");
  cv::Mat grey(depth.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    uint8_t* g = grey.ptr<uint8_t>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (d[x] > 0 && std::isfinite(d[x])) g[x] = static_cast<uint8_t>(std::min(255.0, std::round(510.0 / d[x])));
  }
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

Pose AmbiguousDelta(const Eigen::Vector3d& shift_m, double depth_m, const Eigen::Vector3d& extra_rpy_rad) {
  // The point lies at depth d - sz in front of the shifted camera (at least a tenth of d).
  const double ahead = std::max(depth_m - shift_m.z(), 0.1 * depth_m);
  const double roll = std::atan2(shift_m.y(), ahead) + extra_rpy_rad[0];
  const double pitch = -std::atan2(shift_m.x(), ahead) + extra_rpy_rad[1];
  return Pose::FromRollPitchYaw(roll, pitch, extra_rpy_rad[2], shift_m);
}

Status PairSamplerOptions::Check() const {
  CAMLOC_RETURN_IF_ERROR(range.Check());
  if (!(ambiguous_share >= 0 && ambiguous_share <= 1))
    return Status::Error("pair sampler: ambiguous_share must be in [0, 1]");
  if (!(ambiguous_depth_min_m > 0 && ambiguous_depth_min_m <= ambiguous_depth_max_m &&
        std::isfinite(ambiguous_depth_max_m)))
    return Status::Error("pair sampler: ambiguous depths must satisfy 0 < min <= max (finite)");
  if (width <= 0 || height <= 0)
    return Status::Error("pair sampler: network input size must be positive, got " + std::to_string(width) +
                         "x" + std::to_string(height));
  if (pairs_per_keyframe <= 0) return Status::Error("pair sampler: pairs_per_keyframe must be positive");
  if (workers < 0) return Status::Error("pair sampler: workers must be >= 0");
  if (prefetch < 1) return Status::Error("pair sampler: prefetch must be >= 1");
  return render.Check();
}

PairSampler::PairSampler(std::vector<Keyframe> keyframes,
                         std::vector<std::shared_ptr<const render::DepthRenderer>> maps,
                         PairSamplerOptions options, std::string description)
    : keyframes_(std::move(keyframes)), maps_(std::move(maps)), options_(std::move(options)),
      description_(std::move(description)) {}

PairSampler::~PairSampler() { StopWorkers(); }

int64_t PairSampler::Size() const {
  return static_cast<int64_t>(keyframes_.size()) * options_.pairs_per_keyframe;
}

Pose PairSampler::Guess(int64_t index, int* keyframe) const {
  const int k = static_cast<int>(PairSeed(options_.seed, index, 0) % keyframes_.size());
  if (keyframe) *keyframe = k;
  PoseSampler sampler(PairSeed(options_.seed, index, 1));
  const Pose delta = sampler.SampleDelta(options_.range);
  if (options_.ambiguous_share > 0) {
    // Its own generator: pairs that stay ordinary are the same as without the option.
    PoseSampler a(PairSeed(options_.seed, index, 4));
    if (a.Uniform(0, 1) < options_.ambiguous_share) {
      const PerturbationRange& r = options_.range;
      const double d = a.Uniform(options_.ambiguous_depth_min_m, options_.ambiguous_depth_max_m);
      Eigen::Vector3d extra;
      for (int i = 0; i < 3; ++i) extra[i] = 0.2 * DegToRad(a.Uniform(r.rot_min_deg[i], r.rot_max_deg[i]));
      return keyframes_[k].world_from_camera * AmbiguousDelta(delta.translation(), d, extra);
    }
  }
  return keyframes_[k].world_from_camera * delta;
}

Result<cv::Mat> PairSampler::SmallImage(int k) const {
  {
    std::lock_guard<std::mutex> lock(image_mu_);
    auto it = images_.find(k);
    if (it != images_.end()) return it->second;
  }
  const Keyframe& kf = keyframes_[k];
  auto img = io::ReadColorImage(kf.image_path);
  if (!img.ok()) return img.status();
  if (img->cols != kf.camera.width || img->rows != kf.camera.height) {
    std::ostringstream s;
    s << kf.image_path << ": image is " << img->cols << "x" << img->rows << " but its camera is "
      << kf.camera.width << "x" << kf.camera.height;
    return Result<cv::Mat>::Error(s.str());
  }
  cv::Mat small;
  cv::resize(*img, small, cv::Size(options_.width, options_.height), 0, 0, cv::INTER_AREA);
  std::lock_guard<std::mutex> lock(image_mu_);
  images_[k] = small;
  return small;
}

Result<model::TrainingPair> PairSampler::MakePair(int64_t index) const {
  if (keyframes_.empty()) return Result<model::TrainingPair>::Error("pair sampler: no keyframes");
  int k = 0;
  const Pose world_from_guess = Guess(index, &k);
  const Keyframe& kf = keyframes_[k];
  if (kf.map_index < 0 || kf.map_index >= static_cast<int>(maps_.size()) || !maps_[kf.map_index])
    return Result<model::TrainingPair>::Error("pair sampler: keyframe " + kf.image_path + " has no map");
  const PinholeCamera cam = kf.camera.Rescaled(options_.width, options_.height);
  auto r = maps_[kf.map_index]->Render(cam, world_from_guess.Inverse(), options_.render);
  if (!r.ok()) return Result<model::TrainingPair>::Error("pair sampler: " + kf.image_path + ": " + r.message());
  model::TrainingPair pair;
  if (options_.colour_from_true_depth) {
    render::RenderOptions depth_only = options_.render;
    depth_only.intensity = false;  // only its depth is used
    auto truth = maps_[kf.map_index]->Render(cam, kf.world_from_camera.Inverse(), depth_only);
    if (!truth.ok())
      return Result<model::TrainingPair>::Error("pair sampler: " + kf.image_path + ": " + truth.message());
    pair.rgb = TrueDepthAsColour(truth->depth);
  } else {
    auto small = SmallImage(k);
    if (!small.ok()) return small.status();
    pair.rgb = small->clone();
    Augment(options_.augmentation, PairSeed(options_.seed, index, 2), &pair.rgb);
  }
  pair.depth = r->depth;
  if (options_.render.intensity) {
    if (r->intensity.empty())
      return Result<model::TrainingPair>::Error("pair sampler: " + kf.image_path +
                                                ": intensity was asked for, but its map has none");
    pair.intensity = r->intensity;
  }
  // dP = P_d^-1 * P_i, in the guess (depth camera) frame.
  const Pose delta = world_from_guess.Inverse() * kf.world_from_camera;
  pair.delta_t_m = delta.translation();
  pair.delta_r_rad = delta.RotationVector();
  return pair;
}

void PairSampler::StartWorkers() {
  if (!workers_.empty() || options_.workers == 0) return;
  stop_ = false;
  for (int w = 0; w < options_.workers; ++w) workers_.emplace_back([this] { WorkerLoop(); });
}

void PairSampler::StopWorkers() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
}

void PairSampler::WorkerLoop() {
  for (;;) {
    int64_t index;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || next_produce_ < next_consume_ + options_.prefetch; });
      if (stop_) return;
      index = next_produce_++;
    }
    auto pair = MakePair(index);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (index >= next_consume_) ready_.emplace(index, std::move(pair));
    }
    cv_.notify_all();
  }
}

Status PairSampler::Next(int batch, std::vector<model::TrainingPair>* pairs) {
  CAMLOC_RETURN_IF_ERROR(options_.Check());
  if (keyframes_.empty()) return Status::Error("pair sampler: no keyframes");
  pairs->clear();
  pairs->reserve(batch);
  if (options_.workers == 0) {
    for (int b = 0; b < batch; ++b) {
      auto p = MakePair(next_consume_++);
      if (!p.ok()) return p.status();
      pairs->push_back(std::move(*p));
    }
    return Status::Ok();
  }
  StartWorkers();
  for (int b = 0; b < batch; ++b) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return ready_.count(next_consume_) > 0; });
    auto node = ready_.extract(next_consume_);
    ++next_consume_;
    lock.unlock();
    cv_.notify_all();
    if (!node.mapped().ok()) return node.mapped().status();
    pairs->push_back(std::move(*node.mapped()));
  }
  return Status::Ok();
}

Status PairSampler::Seek(int64_t index) {
  if (index < 0) return Status::Error("pair sampler: cannot seek to a negative index");
  StopWorkers();
  std::lock_guard<std::mutex> lock(mu_);
  ready_.clear();
  next_consume_ = next_produce_ = index;
  return Status::Ok();
}

}  // namespace camloc::dataset
