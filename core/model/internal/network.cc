#include "core/model/internal/network.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/base/memory.h"
#include "core/base/parallel.h"
#include "core/model/preprocess.h"

namespace camloc::model::internal {

namespace fs = std::filesystem;

ConvBnImpl::ConvBnImpl(int in, int out, int stride) {
  conv = register_module(
      "conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).stride(stride).padding(1).bias(false)));
  bn = register_module("bn", torch::nn::BatchNorm2d(out));
}

torch::Tensor ConvBnImpl::forward(const torch::Tensor& x) { return bn->forward(conv->forward(x)); }

PoseNetworkImpl::PoseNetworkImpl(const ModelConfig& c) : config(c) {
  const int ch = c.base_channels;
  // Layers 1-5 (stacked trunk) and the two encoders (correlation trunk) share one shape.
  auto encoder = [&](const std::string& p, int in, ConvBn* e1, ConvBn* e2, ConvBn* e3, ConvBn* e4, ConvBn* e5) {
    *e1 = register_module(p + "1", ConvBn(in, ch, 2));
    *e2 = register_module(p + "2", ConvBn(ch, 2 * ch, 2));
    *e3 = register_module(p + "3", ConvBn(2 * ch, 2 * ch, 1));
    *e4 = register_module(p + "4", ConvBn(2 * ch, 4 * ch, 2));
    *e5 = register_module(p + "5", ConvBn(4 * ch, 4 * ch, 1));
  };
  if (c.trunk == Trunk::kStacked) {
    encoder("l", c.input_channels(), &l1, &l2, &l3, &l4, &l5);
    l6 = register_module("l6", ConvBn(4 * ch, 8 * ch, 2));
  } else {
    encoder("r", 3, &r1, &r2, &r3, &r4, &r5);
    encoder("d", c.input_channels() - 3, &d1, &d2, &d3, &d4, &d5);
    const int side = 2 * c.correlation_radius + 1;
    l6 = register_module("l6", ConvBn(side * side + 4 * ch, 8 * ch, 2));
  }
  l7 = register_module("l7", ConvBn(8 * ch, 8 * ch, 1));
  pool = register_module(
      "pool", torch::nn::AdaptiveAvgPool2d(torch::nn::AdaptiveAvgPool2dOptions({c.pool_height, c.pool_width})));
  const int64_t flat = static_cast<int64_t>(8) * ch * c.pool_height * c.pool_width;
  fc = register_module("fc", torch::nn::Linear(flat, c.hidden_units));
  pose_head = register_module("pose_head", torch::nn::Linear(c.hidden_units, 6));
  if (c.has_value_head()) value_head = register_module("value_head", torch::nn::Linear(c.hidden_units, 1));
  // Small output layers: an untrained network predicts dP close to 0 (the identity), so
  // the first losses are those of "no correction" rather than of random outputs.
  torch::NoGradGuard no_grad;
  pose_head->weight.mul_(0.01);
  pose_head->bias.zero_();
  if (value_head) {
    value_head->weight.mul_(0.01);
    value_head->bias.zero_();
  }
}

torch::Tensor Correlation(const torch::Tensor& a, const torch::Tensor& b, int radius) {
  CAMLOC_CHECK(a.dim() == 4 && a.sizes() == b.sizes(), "correlation needs two N x C x H x W maps of one shape");
  CAMLOC_CHECK(radius >= 0);
  const int64_t n = a.size(0), c = a.size(1), h = a.size(2), w = a.size(3);
  const int64_t s = 2 * radius + 1, wp = w + 2 * radius;
  // One batched matrix product rather than a product and a sum per displacement: for each
  // row y, the C-vectors of a's row against those of b's padded rows y - r .. y + r
  // (N*H x W x C times N*H x C x S*Wp); the wanted displacements are the band
  // x' = x + dx of the result, read through a strided view. It computes 3.7x the products
  // needed (whole rows), yet with it the trunk's training rate rose from 0.45x to about
  // 0.7x the stacked trunk's (camloc-bench-model, README): the per-displacement slices'
  // gradients were each scattered into a padded zero map.
  const auto padded = torch::constant_pad_nd(b, {radius, radius, radius, radius}, 0.0);
  const auto rows = padded.unfold(2, s, 1).permute({0, 2, 1, 4, 3}).reshape({n * h, c, s * wp});
  const auto cols = a.permute({0, 2, 3, 1}).reshape({n * h, w, c});
  const auto m = torch::bmm(cols, rows);  // N*H x W x S*Wp
  const auto band = m.as_strided({n * h, w, s, s}, {w * s * wp, s * wp + 1, wp, 1}, m.storage_offset());
  return band.reshape({n, h, w, s * s}).permute({0, 3, 1, 2}).div(static_cast<double>(c));
}

namespace {
// Layers 1-5 of the stacked trunk, or one encoder of the correlation trunk.
torch::Tensor Encode(const torch::Tensor& in, ConvBn& e1, ConvBn& e2, ConvBn& e3, ConvBn& e4, ConvBn& e5) {
  auto f = torch::relu(e1->forward(in));
  f = torch::relu(e2->forward(f));
  f = torch::relu(e3->forward(f) + f);
  f = torch::relu(e4->forward(f));
  return torch::relu(e5->forward(f) + f);
}
}  // namespace

NetOutput PoseNetworkImpl::forward(const torch::Tensor& x) {
  if (config.trunk == Trunk::kStacked) return tail(Encode(x, l1, l2, l3, l4, l5));
  return forward_with_colour(x, encode_colour(x.slice(1, 0, 3)));
}

torch::Tensor PoseNetworkImpl::encode_colour(const torch::Tensor& colour) {
  CAMLOC_CHECK(config.trunk == Trunk::kCorrelation, "only the correlation trunk has a colour encoder");
  return Encode(colour, r1, r2, r3, r4, r5);
}

NetOutput PoseNetworkImpl::forward_with_colour(const torch::Tensor& x, const torch::Tensor& colour_features) {
  CAMLOC_CHECK(config.trunk == Trunk::kCorrelation, "only the correlation trunk takes colour features");
  const auto fd = Encode(x.slice(1, 3, x.size(1)), d1, d2, d3, d4, d5);
  CAMLOC_CHECK(colour_features.dim() == 4 && (colour_features.size(0) == 1 || colour_features.size(0) == x.size(0)) &&
                   colour_features.sizes().slice(1) == fd.sizes().slice(1),
               "colour features must be 1 or N x C x H x W of the depth encoder's shape");
  CAMLOC_CHECK(colour_features.size(0) == x.size(0) || !is_training(),
               "shared colour features are for inference: batch norm must be in eval mode");
  const auto fr = colour_features.expand_as(fd);
  return tail(torch::cat({Correlation(fr, fd, config.correlation_radius), fr}, 1));
}

NetOutput PoseNetworkImpl::tail(torch::Tensor h) {
  h = torch::relu(l6->forward(h));
  h = torch::relu(l7->forward(h) + h);
  h = pool->forward(h).flatten(1);
  h = torch::relu(fc->forward(h));
  NetOutput out;
  out.pose = pose_head->forward(h);
  if (value_head) out.value = value_head->forward(h);
  return out;
}

PoseNetwork MakeNetwork(const ModelConfig& config) {
  torch::manual_seed(config.seed);
  return PoseNetwork(config);
}

int64_t CountParameters(PoseNetwork& net) {
  int64_t n = 0;
  for (const auto& p : net->parameters()) n += p.numel();
  return n;
}

LossTerms ComputeLoss(const NetOutput& out, const torch::Tensor& target, bool with_value,
                      const LossWeights& w) {
  CAMLOC_CHECK(out.pose.dim() == 2 && out.pose.size(1) == 6);
  CAMLOC_CHECK(target.sizes() == out.pose.sizes(), "target must be N x 6");
  // LibTorch's norm has a zero (not NaN) subgradient where the error is exactly zero
  // (LossTest.ZeroErrorGivesFiniteZeroGradient checks it).
  auto norm = [](const torch::Tensor& e) { return torch::linalg::vector_norm(e, 2, {1}, false, c10::nullopt); };
  const auto t_err = norm(out.pose.slice(1, 0, 3) - target.slice(1, 0, 3));
  const auto r_err = norm(out.pose.slice(1, 3, 6) - target.slice(1, 3, 6));
  LossTerms terms;
  terms.pose_per_sample = w.rotation * r_err + w.translation * t_err;
  terms.pose = terms.pose_per_sample.mean();
  if (with_value) {
    CAMLOC_CHECK(out.value.defined(), "value loss needs a value head");
    // The state value of a pair is how good the pose guess is: S = -L_pose. It is a label,
    // so no gradient flows back through it.
    terms.value_label = -terms.pose_per_sample.detach();
    terms.value = w.value * (terms.value_label - out.value.squeeze(1)).abs().mean();
    terms.total = terms.pose + terms.value;
  } else {
    terms.value = torch::zeros({}, out.pose.options());
    terms.total = terms.pose;
  }
  return terms;
}

namespace {

void CheckImages(const cv::Mat& rgb, const cv::Mat& depth) {
  CAMLOC_CHECK(!rgb.empty() && rgb.type() == CV_8UC3, "colour image must be CV_8UC3");
  CAMLOC_CHECK(!depth.empty() && depth.type() == CV_32FC1, "depth image must be CV_32FC1 metres");
}

void CheckIntensity(const cv::Mat& depth, const cv::Mat& intensity) {
  CAMLOC_CHECK(!intensity.empty(), "the model takes map intensity, but a depth image came without it");
  CAMLOC_CHECK(intensity.type() == CV_32FC1 && intensity.size() == depth.size(),
               "intensity image must be CV_32FC1 of the depth image's size");
}

// The planes of one sample at `out`.
void WriteSample(const cv::Mat& color, const cv::Mat& depth, const cv::Mat* intensity, const ModelConfig& config,
                 float* out) {
  if (!config.intensity_input) {
    WritePlanes(color, EncodeDepth(depth, config), out);
    return;
  }
  cv::Mat d, i;
  EncodeDepthIntensity(depth, *intensity, config, &d, &i);
  WritePlanes(color, d, out, i);
}

int WorkerThreads(int64_t n) {
  return static_cast<int>(std::min<int64_t>(n, std::max(1, torch::get_num_threads())));
}

}  // namespace

torch::Tensor InputFromPairs(const std::vector<TrainingPair>& pairs, const ModelConfig& config) {
  const int64_t n = static_cast<int64_t>(pairs.size());
  const int64_t c = config.input_channels(), h = config.input_height, w = config.input_width;
  auto input = torch::empty({n, c, h, w}, torch::kFloat32);
  float* data = input.data_ptr<float>();
  for (const auto& p : pairs) {
    CheckImages(p.rgb, p.depth);
    if (config.intensity_input) CheckIntensity(p.depth, p.intensity);
  }
  ParallelFor(n, WorkerThreads(n), [&](int64_t b, int64_t e, int) {
    for (int64_t i = b; i < e; ++i)
      WriteSample(EncodeColor(pairs[i].rgb, config), pairs[i].depth, &pairs[i].intensity, config, data + i * c * h * w);
  });
  return input;
}

torch::Tensor InputFromImages(const cv::Mat& rgb, const std::vector<cv::Mat>& depths,
                              const ModelConfig& config, const std::vector<cv::Mat>& intensities) {
  const int64_t n = static_cast<int64_t>(depths.size());
  const int64_t c = config.input_channels(), h = config.input_height, w = config.input_width;
  auto input = torch::empty({n, c, h, w}, torch::kFloat32);
  float* data = input.data_ptr<float>();
  for (const auto& d : depths) CheckImages(rgb, d);
  if (config.intensity_input) {
    CAMLOC_CHECK(intensities.size() == depths.size(), "the model takes map intensity: one intensity image per depth image");
    for (size_t i = 0; i < depths.size(); ++i) CheckIntensity(depths[i], intensities[i]);
  }
  if (n == 0) return input;
  const cv::Mat color = EncodeColor(rgb, config);
  ParallelFor(n, WorkerThreads(n), [&](int64_t b, int64_t e, int) {
    for (int64_t i = b; i < e; ++i)
      WriteSample(color, depths[i], config.intensity_input ? &intensities[i] : nullptr, config, data + i * c * h * w);
  });
  return input;
}

torch::Tensor TargetFromPairs(const std::vector<TrainingPair>& pairs) {
  const int64_t n = static_cast<int64_t>(pairs.size());
  auto target = torch::empty({n, 6}, torch::kFloat32);
  auto a = target.accessor<float, 2>();
  for (int64_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      a[i][k] = static_cast<float>(pairs[i].delta_t_m[k]);
      a[i][3 + k] = static_cast<float>(pairs[i].delta_r_rad[k]);
    }
  }
  return target;
}

// --- files -------------------------------------------------------------------------------

namespace {

std::string ArchiveKey(const std::string& name) {
  std::string key = "net__";
  for (char c : name) {
    if (c == '.') key += "__";
    else key += c;
  }
  return key;
}

std::string ShapeText(const torch::Tensor& t) {
  std::ostringstream s;
  s << t.sizes();
  return s.str();
}

// Every parameter and buffer of the network, by its dotted name.
std::vector<std::pair<std::string, torch::Tensor>> NamedTensors(PoseNetwork& net, std::vector<bool>* is_buffer) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : net->named_parameters()) {
    out.emplace_back(p.key(), p.value());
    if (is_buffer) is_buffer->push_back(false);
  }
  for (const auto& b : net->named_buffers()) {
    out.emplace_back(b.key(), b.value());
    if (is_buffer) is_buffer->push_back(true);
  }
  return out;
}

}  // namespace

void WriteHeader(torch::serialize::OutputArchive& archive, const std::string& kind,
                 const ModelConfig& config) {
  archive.write("camloc_kind", c10::IValue(kind));
  archive.write("camloc_format", c10::IValue(static_cast<int64_t>(kModelFormatVersion)));
  archive.write("camloc_config", c10::IValue(ModelConfigToJson(config)));
}

void WriteNetwork(torch::serialize::OutputArchive& archive, PoseNetwork& net) {
  std::vector<bool> is_buffer;
  const auto tensors = NamedTensors(net, &is_buffer);
  for (size_t i = 0; i < tensors.size(); ++i) {
    archive.write(ArchiveKey(tensors[i].first), tensors[i].second.detach(), is_buffer[i]);
  }
}

Status SaveArchive(torch::serialize::OutputArchive& archive, const std::string& path) {
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  const std::string tmp = path + ".tmp";
  try {
    archive.save_to(tmp);
  } catch (const std::exception& e) {
    return Status::Error("cannot write " + tmp + ": " + std::string(e.what()).substr(0, 300));
  }
  fs::rename(tmp, path, ec);
  if (ec) return Status::Error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  return Status::Ok();
}

Result<std::shared_ptr<torch::serialize::InputArchive>> OpenArchive(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return Result<std::shared_ptr<torch::serialize::InputArchive>>::Error(path + ": no such file");
  }
  auto archive = std::make_shared<torch::serialize::InputArchive>();
  try {
    archive->load_from(path);
  } catch (const std::exception& e) {
    std::string why = e.what();
    why = why.substr(0, why.find('\n'));
    return Result<std::shared_ptr<torch::serialize::InputArchive>>::Error(
        path + ": not a camloc model file (not a readable torch archive: " + why + ")");
  }
  return archive;
}

Result<ModelConfig> ReadHeader(torch::serialize::InputArchive& archive,
                               const std::string& expected_kind, const std::string& path) {
  c10::IValue kind, format, config;
  if (!archive.try_read("camloc_kind", kind) || !kind.isString()) {
    return Result<ModelConfig>::Error(path + ": not a camloc model file (torch archive without a "
                                      "'camloc_kind' entry)");
  }
  if (kind.toStringRef() != expected_kind) {
    std::string hint;
    if (kind.toStringRef() == kCheckpointKind) hint = " (export a model from it first)";
    return Result<ModelConfig>::Error(path + ": file is a " + kind.toStringRef() + ", expected a " +
                                      expected_kind + hint);
  }
  if (!archive.try_read("camloc_format", format) || !format.isInt()) {
    return Result<ModelConfig>::Error(path + ": entry 'camloc_format' missing");
  }
  if (format.toInt() != kModelFormatVersion) {
    return Result<ModelConfig>::Error(path + ": file format version " + std::to_string(format.toInt()) +
                                      " is not supported (expected " +
                                      std::to_string(kModelFormatVersion) + ")");
  }
  if (!archive.try_read("camloc_config", config) || !config.isString()) {
    return Result<ModelConfig>::Error(path + ": entry 'camloc_config' missing");
  }
  return ModelConfigFromJson(config.toStringRef(), path + " (camloc_config)");
}

Status ReadNetwork(torch::serialize::InputArchive& archive, PoseNetwork& net, const std::string& path) {
  std::vector<bool> is_buffer;
  const auto tensors = NamedTensors(net, &is_buffer);
  std::set<std::string> expected;
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < tensors.size(); ++i) {
    const auto& [name, tensor] = tensors[i];
    const std::string key = ArchiveKey(name);
    expected.insert(key);
    torch::Tensor stored;
    bool found = false;
    try {
      found = archive.try_read(key, stored, is_buffer[i]);
    } catch (const std::exception&) {
      found = false;
    }
    if (!found || !stored.defined()) {
      return Status::Error(path + ": tensor '" + name + "' is missing: the weights do not match the "
                           "config stored with them (" + ArchitectureName(net->config.arch) + ")");
    }
    if (stored.sizes() != tensor.sizes() || stored.scalar_type() != tensor.scalar_type()) {
      return Status::Error(path + ": tensor '" + name + "' has shape " + ShapeText(stored) +
                           " in the file, but the stored config builds " + ShapeText(tensor) +
                           ": the config does not match the weights");
    }
    tensor.copy_(stored);
  }
  for (const auto& key : archive.keys()) {
    if (key.rfind("net__", 0) == 0 && !expected.count(key)) {
      return Status::Error(path + ": unexpected tensor '" + key.substr(5) +
                           "': the weights do not match the config stored with them (" +
                           ArchitectureName(net->config.arch) + ")");
    }
  }
  return Status::Ok();
}

Status SaveModel(PoseNetwork& net, const ModelConfig& config, const std::string& path) {
  torch::serialize::OutputArchive archive;
  WriteHeader(archive, kModelKind, config);
  WriteNetwork(archive, net);
  return SaveArchive(archive, path);
}

Result<PoseNetwork> LoadModel(const std::string& path, ModelConfig* config_out) {
  auto archive = OpenArchive(path);
  if (!archive) return archive.status();
  auto config = ReadHeader(**archive, kModelKind, path);
  if (!config) return config.status();
  PoseNetwork net(*config);
  CAMLOC_RETURN_IF_ERROR(ReadNetwork(**archive, net, path));
  net->eval();
  if (config_out) *config_out = *config;
  return net;
}

Status InitFromModel(const std::string& path, const ModelConfig& config, PoseNetwork& net) {
  ModelConfig stored;
  auto loaded = LoadModel(path, &stored);
  if (!loaded) return loaded.status();
  // What fine-tuning may change: the splat radius, the input size (every layer is
  // convolutional up to the adaptive pooling, so the weights fit any size), and the
  // intensity plane added.
  ModelConfig bridged = stored;
  bridged.depth_splat_px = config.depth_splat_px;
  bridged.input_width = config.input_width;
  bridged.input_height = config.input_height;
  if (!stored.intensity_input && config.intensity_input) {
    bridged.intensity_input = true;
    bridged.normalization.intensity_scale = config.normalization.intensity_scale;
  }
  std::string diff;
  if (!SameNetwork(bridged, config, &diff))
    return Status::Error(path + ": its network differs from the one to train (" + diff + ")");
  const bool widen = !stored.intensity_input && config.intensity_input;
  std::map<std::string, torch::Tensor> source;
  for (const auto& [name, tensor] : NamedTensors(*loaded, nullptr)) source.emplace(name, tensor);
  torch::NoGradGuard no_grad;
  for (auto& [name, tensor] : NamedTensors(net, nullptr)) {
    auto it = source.find(name);
    if (it == source.end()) return Status::Error(path + ": tensor '" + name + "' is missing");
    const torch::Tensor& from = it->second;
    if (from.sizes() == tensor.sizes()) {
      tensor.copy_(from);
    } else if (widen && (name == "l1.conv.weight" || name == "d1.conv.weight") && from.dim() == 4 &&
               tensor.dim() == 4 && from.size(1) + 1 == tensor.size(1)) {
      // The first convolution that sees the depth: the intensity plane's weights start at 0.
      tensor.zero_();
      tensor.slice(1, 0, from.size(1)).copy_(from);
    } else {
      return Status::Error(path + ": tensor '" + name + "' has shape " + ShapeText(from) + ", the network to train " +
                           ShapeText(tensor));
    }
  }
  return Status::Ok();
}

void SetThreads(int threads) {
  // Every call allocates and frees the activations; keeping the freed memory avoids
  // page-faulting them in anew each time (core/base/memory.h).
  RetainFreedMemory();
  torch::set_num_threads(threads <= 0 ? HardwareThreads() : threads);
}

}  // namespace camloc::model::internal
