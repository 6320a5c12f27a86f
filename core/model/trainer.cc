#include "core/base/json_int.h"
#include "core/model/trainer.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/base/timer.h"
#include "core/geometry/pose.h"
#include "core/model/internal/network.h"
#include "core/model/pose_net.h"

namespace camloc::model {

namespace fs = std::filesystem;
using nlohmann::json;

Status TrainOptions::Check() const {
  auto bad = [](const std::string& field, const std::string& what) {
    return Status::Error("train options: " + field + " " + what);
  };
  CAMLOC_RETURN_IF_ERROR(model.Check());
  if (batch_size < 1 || batch_size > 4096) return bad("batch_size", "must be in [1, 4096]");
  if (epochs < 1) return bad("epochs", "must be >= 1");
  if (steps_per_epoch < 1) return bad("steps_per_epoch", "must be >= 1");
  if (stage2_start_epoch < -1 || stage2_start_epoch > epochs)
    return bad("stage2_start_epoch", "must be -1 (half of epochs) or in [0, epochs]");
  if (!(learning_rate > 0) || !std::isfinite(learning_rate))
    return bad("learning_rate", "must be positive");
  if (!(final_learning_rate_fraction > 0) || final_learning_rate_fraction > 1)
    return bad("final_learning_rate_fraction", "must be in (0, 1]");
  if (!(loss.rotation >= 0) || !(loss.translation >= 0) || !(loss.value >= 0) ||
      !std::isfinite(loss.rotation + loss.translation + loss.value))
    return bad("loss weights", "must be finite and >= 0");
  if (output_dir.empty()) return bad("output_dir", "must be set");
  if (checkpoint_every_steps < 0) return bad("checkpoint_every_steps", "must be >= 0");
  if (val_pairs < 0) return bad("val_pairs", "must be >= 0");
  if (stop_after_steps < 0 || stop_after_steps > TotalSteps())
    return bad("stop_after_steps", "must be in [0, epochs x steps_per_epoch = " +
                                       std::to_string(TotalSteps()) + "]");
  if (!init_from.empty() && !resume_from.empty())
    return bad("init_from", "cannot be combined with resume_from (a checkpoint has its own weights)");
  return Status::Ok();
}

int TrainOptions::ResolvedStage2Epoch() const {
  if (!model.has_value_head()) return epochs;
  return stage2_start_epoch < 0 ? epochs / 2 : stage2_start_epoch;
}

std::string TrainOptions::CheckpointDir() const {
  return checkpoint_dir.empty() ? (fs::path(output_dir) / "checkpoints").string() : checkpoint_dir;
}
std::string TrainOptions::CheckpointPath() const {
  return (fs::path(CheckpointDir()) / "checkpoint.pt").string();
}
std::string TrainOptions::ModelPath() const { return (fs::path(output_dir) / "model.pt").string(); }

namespace {

using internal::PoseNetwork;

// The options a checkpoint must agree with to resume exactly.
json ResumeFields(const TrainOptions& o) {
  json j{{"batch_size", o.batch_size},
              {"steps_per_epoch", o.steps_per_epoch},
              {"learning_rate", o.learning_rate},
              {"final_learning_rate_fraction", o.final_learning_rate_fraction},
              {"loss_rotation", o.loss.rotation},
              {"loss_translation", o.loss.translation},
              {"loss_value", o.loss.value},
           {"stage2_start_epoch", o.ResolvedStage2Epoch()}};
  // A falling learning rate depends on the total step count.
  if (o.final_learning_rate_fraction != 1.0) j["epochs"] = o.epochs;
  return j;
}

struct TrainState {
  int64_t step = 0;
  double epoch_loss_sum = 0;  // of the current epoch's steps so far
  int64_t epoch_loss_count = 0;
};

std::unique_ptr<torch::optim::RMSprop> MakeOptimizer(PoseNetwork& net, const TrainOptions& o) {
  return std::make_unique<torch::optim::RMSprop>(
      net->parameters(), torch::optim::RMSpropOptions(o.learning_rate).alpha(0.99).eps(1e-8));
}

Status SaveCheckpoint(const std::string& path, PoseNetwork& net, torch::optim::RMSprop& optimizer,
                      ModelConfig config, const TrainOptions& options, const TrainState& state) {
  config.trained_steps = state.step;
  torch::serialize::OutputArchive archive;
  internal::WriteHeader(archive, internal::kCheckpointKind, config);
  internal::WriteNetwork(archive, net);
  torch::serialize::OutputArchive opt_archive;
  optimizer.save(opt_archive);
  archive.write("camloc_optimizer", opt_archive);
  json train = ResumeFields(options);
  train["step"] = state.step;
  train["epoch_loss_sum"] = state.epoch_loss_sum;
  train["epoch_loss_count"] = state.epoch_loss_count;
  archive.write("camloc_train", c10::IValue(train.dump()));
  // torch's CPU generator: seeded for initialisation; saved so that any randomness used
  // later continues where it stopped.
  archive.write("camloc_rng", at::detail::getDefaultCPUGenerator().get_state());
  return internal::SaveArchive(archive, path);
}

// Loads a checkpoint into `net` / `optimizer` (already built from options.model).
Status LoadCheckpoint(const std::string& path, const TrainOptions& options, PoseNetwork& net,
                      torch::optim::RMSprop& optimizer, ModelConfig* config, TrainState* state) {
  auto archive = internal::OpenArchive(path);
  if (!archive) return archive.status();
  auto stored = internal::ReadHeader(**archive, internal::kCheckpointKind, path);
  if (!stored) return stored.status();
  std::string diff;
  if (!SameNetwork(*stored, options.model, &diff)) {
    return Status::Error(path + ": checkpoint network differs from the options (" + diff +
                         ", checkpoint vs options)");
  }
  CAMLOC_RETURN_IF_ERROR(internal::ReadNetwork(**archive, net, path));
  c10::IValue train_text;
  if (!(*archive)->try_read("camloc_train", train_text) || !train_text.isString())
    return Status::Error(path + ": checkpoint lacks 'camloc_train'");
  json train;
  try {
    train = json::parse(train_text.toStringRef());
  } catch (const std::exception& e) {
    return Status::Error(path + ": 'camloc_train' is not valid JSON: " + e.what());
  }
  const json want = ResumeFields(options);
  for (auto it = want.begin(); it != want.end(); ++it) {
    if (!train.contains(it.key()) || train[it.key()] != it.value()) {
      return Status::Error(path + ": checkpoint was written with " + it.key() + " = " +
                           (train.contains(it.key()) ? train[it.key()].dump() : "(none)") +
                           ", the options ask for " + it.value().dump() +
                           " (resuming exactly needs the same value)");
    }
  }
  try {
    state->step = JsonInt<int64_t>(train.at("step"));
    state->epoch_loss_sum = train.at("epoch_loss_sum").get<double>();
    state->epoch_loss_count = JsonInt<int64_t>(train.at("epoch_loss_count"));
    torch::serialize::InputArchive opt_archive;
    (*archive)->read("camloc_optimizer", opt_archive);
    optimizer.load(opt_archive);
    torch::Tensor rng;
    (*archive)->read("camloc_rng", rng);
    auto gen = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(gen.mutex());
    gen.set_state(rng);
  } catch (const std::exception& e) {
    std::string why = e.what();
    return Status::Error(path + ": broken checkpoint: " + why.substr(0, why.find('\n')));
  }
  if (state->step < 0 || state->step > options.TotalSteps()) {
    return Status::Error(path + ": checkpoint step " + std::to_string(state->step) +
                         " is beyond the " + std::to_string(options.TotalSteps()) +
                         " steps the options ask for");
  }
  *config = *stored;
  return Status::Ok();
}

Status CheckPairs(const std::vector<TrainingPair>& pairs, int expected, const char* source,
                  int64_t step) {
  const std::string where = std::string(source) + " source, step " + std::to_string(step + 1);
  if (static_cast<int>(pairs.size()) != expected) {
    return Status::Error(where + ": got " + std::to_string(pairs.size()) + " pairs, asked for " +
                         std::to_string(expected));
  }
  for (size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const std::string at = where + ", pair " + std::to_string(i) + ": ";
    if (p.rgb.empty() || p.rgb.type() != CV_8UC3)
      return Status::Error(at + "colour image must be a non-empty CV_8UC3 image");
    if (p.depth.empty() || p.depth.type() != CV_32FC1)
      return Status::Error(at + "depth image must be a non-empty CV_32FC1 image (metres)");
    if (!p.delta_t_m.allFinite() || !p.delta_r_rad.allFinite())
      return Status::Error(at + "label dP is not finite");
  }
  return Status::Ok();
}

// Keeps the header and the rows whose first column (a step) is <= max_step; creates the
// file with `header` when missing or when max_step is 0.
Status PrepareCsv(const std::string& path, const std::string& header, int64_t max_step,
                  int step_column) {
  std::vector<std::string> keep{header};
  if (max_step > 0) {
    std::ifstream in(path);
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
      if (first) {
        first = false;
        continue;
      }
      std::stringstream s(line);
      std::string cell;
      for (int c = 0; c <= step_column && std::getline(s, cell, ','); ++c) {
      }
      try {
        if (std::stoll(cell) <= max_step) keep.push_back(line);
      } catch (const std::exception&) {
      }
    }
  }
  std::ofstream out(path, std::ios::trunc);
  for (const auto& l : keep) out << l << '\n';
  if (!out) return Status::Error("cannot write " + path);
  return Status::Ok();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  return m;
}

// Validation metrics of the network (in eval mode) on up to n pairs of `val`.
Status Validate(PoseNetwork& net, PairSource& val, int64_t n, const TrainOptions& options,
                int stage, EpochMetrics* m, std::vector<std::string>* warnings, bool* warned_seek) {
  if (val.Size() > 0) n = std::min(n, val.Size());
  if (n <= 0) return Status::Ok();
  const Status seek = val.Seek(0);
  if (!seek.ok() && !*warned_seek) {
    warnings->push_back("validation source cannot seek, each epoch sees other pairs: " + seek.message());
    *warned_seek = true;
  }
  net->eval();
  std::vector<double> trans_err, rot_err;
  double pose_loss_sum = 0, value_err_sum = 0;
  std::vector<TrainingPair> pairs;
  for (int64_t done = 0; done < n;) {
    const int k = static_cast<int>(std::min<int64_t>(32, n - done));
    Status s = val.Next(k, &pairs);
    if (s.ok()) s = CheckPairs(pairs, k, "validation", m->step - 1);
    if (!s.ok()) {
      net->train();
      return s;
    }
    torch::NoGradGuard no_grad;
    const auto out = net->forward(internal::InputFromPairs(pairs, options.model));
    const auto terms = internal::ComputeLoss(out, internal::TargetFromPairs(pairs),
                                             options.model.has_value_head(), options.loss);
    const auto pose = out.pose.to(torch::kFloat64);
    const auto p = pose.accessor<double, 2>();
    for (int i = 0; i < k; ++i) {
      const Eigen::Vector3d t_hat(p[i][0], p[i][1], p[i][2]);
      const Eigen::Vector3d r_hat(p[i][3], p[i][4], p[i][5]);
      trans_err.push_back((t_hat - pairs[i].delta_t_m).norm());
      const Eigen::Matrix3d r_err = ExpSO3(r_hat).transpose() * ExpSO3(pairs[i].delta_r_rad);
      rot_err.push_back(RadToDeg(LogSO3(r_err).norm()));
    }
    pose_loss_sum += terms.pose.item<double>() * k;
    if (options.model.has_value_head())
      value_err_sum += (terms.value_label - out.value.squeeze(1)).abs().sum().item<double>();
    done += k;
  }
  net->train();
  m->val_pairs = n;
  m->median_trans_err_m = Median(trans_err);
  m->median_rot_err_deg = Median(rot_err);
  m->mean_pose_loss = pose_loss_sum / n;
  m->mean_value_err = value_err_sum / n;
  (void)stage;
  return Status::Ok();
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

Result<TrainSummary> Train(const TrainOptions& options, PairSource& train, PairSource* val,
                           Progress* progress) {
  CAMLOC_RETURN_IF_ERROR(options.Check());
  NullProgress null_progress;
  if (!progress) progress = &null_progress;
  std::error_code ec;
  for (const auto& dir : {options.output_dir, options.CheckpointDir()}) {
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir)) return Status::Error("cannot create directory " + dir);
  }
  SetComputeThreads(options.threads);

  TrainSummary summary;
  TrainState state;
  ModelConfig config = options.model;
  if (config.training_data.empty()) config.training_data = train.Description();
  PoseNetwork net(nullptr);
  std::unique_ptr<torch::optim::RMSprop> optimizer;
  if (!options.resume_from.empty()) {
    net = PoseNetwork(options.model);
    optimizer = MakeOptimizer(net, options);
    CAMLOC_RETURN_IF_ERROR(LoadCheckpoint(options.resume_from, options, net, *optimizer, &config, &state));
    summary.start_step = state.step;
    const Status seek = train.Seek(state.step * options.batch_size);
    if (!seek.ok()) {
      summary.warnings.push_back("training source cannot seek: resumed with other pairs than an "
                                 "uninterrupted run would see (" + seek.message() + ")");
    }
  } else if (!options.init_from.empty()) {
    net = PoseNetwork(options.model);
    CAMLOC_RETURN_IF_ERROR(internal::InitFromModel(options.init_from, options.model, net));
    optimizer = MakeOptimizer(net, options);
  } else {
    net = internal::MakeNetwork(config);
    optimizer = MakeOptimizer(net, options);
  }
  net->train();
  summary.parameters = internal::CountParameters(net);
  summary.steps_done = state.step;
  const int64_t total = options.TotalSteps();
  const int64_t last_step = options.stop_after_steps > 0 ? options.stop_after_steps : total;
  if (state.step >= last_step && last_step < total) {
    return Status::Error("train options: stop_after_steps " + std::to_string(last_step) +
                         " is not beyond the checkpoint's step " + std::to_string(state.step) +
                         " (" + options.resume_from + ")");
  }

  const std::string val_csv = (fs::path(options.output_dir) / "validation.csv").string();
  const std::string log_csv = (fs::path(options.output_dir) / "train_log.csv").string();
  CAMLOC_RETURN_IF_ERROR(PrepareCsv(val_csv,
                                    "epoch,step,stage,train_loss,val_pairs,median_trans_err_m,"
                                    "median_rot_err_deg,mean_pose_loss,mean_value_err",
                                    state.step, 1));
  CAMLOC_RETURN_IF_ERROR(PrepareCsv(log_csv, "step,epoch,stage,loss,pose_loss,value_loss,samples_s",
                                    state.step, 0));
  std::ofstream log(log_csv, std::ios::app);
  std::ofstream val_out(val_csv, std::ios::app);

  const std::string ckpt_path = options.CheckpointPath();
  int64_t checkpoint_step = -1;  // the step of the last checkpoint written by this run
  auto checkpoint = [&]() -> Status {
    log.flush();
    val_out.flush();
    CAMLOC_RETURN_IF_ERROR(SaveCheckpoint(ckpt_path, net, *optimizer, config, options, state));
    summary.checkpoint_path = ckpt_path;
    checkpoint_step = state.step;
    return Status::Ok();
  };

  const int stage2_epoch = options.ResolvedStage2Epoch();
  const int batch = options.batch_size;
  bool warned_seek = false;
  std::vector<TrainingPair> pairs;
  double train_seconds = 0;
  int64_t samples = 0;
  while (state.step < last_step) {
    if (progress->Cancelled()) {
      CAMLOC_RETURN_IF_ERROR(checkpoint());
      summary.cancelled = true;
      break;
    }
    const int epoch = static_cast<int>(state.step / options.steps_per_epoch);
    const int stage = epoch >= stage2_epoch ? 2 : 1;
    Status s = train.Next(batch, &pairs);
    if (s.ok()) s = CheckPairs(pairs, batch, "training", state.step);
    if (!s.ok()) {
      const Status saved = checkpoint();
      return Status::Error(s.message() + (saved.ok() ? " (checkpoint saved to " + ckpt_path + ")" : ""));
    }
    const double progress_fraction = static_cast<double>(state.step) / total;
    const double lr = options.learning_rate *
                      (1.0 - (1.0 - options.final_learning_rate_fraction) * progress_fraction);
    for (auto& group : optimizer->param_groups())
      static_cast<torch::optim::RMSpropOptions&>(group.options()).lr(lr);
    Timer step_timer;
    const auto input = internal::InputFromPairs(pairs, options.model);
    const auto target = internal::TargetFromPairs(pairs);
    const auto out = net->forward(input);
    const auto terms = internal::ComputeLoss(out, target, stage == 2, options.loss);
    optimizer->zero_grad();
    terms.total.backward();
    optimizer->step();
    train_seconds += step_timer.Seconds();
    samples += batch;

    StepRecord rec;
    rec.step = state.step + 1;
    rec.epoch = epoch;
    rec.stage = stage;
    rec.loss = terms.total.item<double>();
    rec.pose_loss = terms.pose.item<double>();
    rec.value_loss = terms.value.item<double>();
    if (!std::isfinite(rec.loss)) {
      return Status::Error("training diverged: loss is " + std::to_string(rec.loss) + " at step " +
                           std::to_string(rec.step) + " (last checkpoint: " +
                           (summary.checkpoint_path.empty() ? "none" : summary.checkpoint_path) + ")");
    }
    summary.steps.push_back(rec);
    state.step = rec.step;
    state.epoch_loss_sum += rec.loss;
    ++state.epoch_loss_count;
    summary.steps_done = state.step;
    const double rate = train_seconds > 0 ? samples / train_seconds : 0;
    log << rec.step << ',' << rec.epoch << ',' << rec.stage << ',' << rec.loss << ',' << rec.pose_loss
        << ',' << rec.value_loss << ',' << Fixed(rate, 1) << '\n';
    progress->Report(state.step, total,
                     "stage " + std::to_string(stage) + " epoch " + std::to_string(epoch + 1) + "/" +
                         std::to_string(options.epochs) + " step " + std::to_string(state.step) +
                         " loss " + Fixed(rec.loss, 4) + " (pose " + Fixed(rec.pose_loss, 4) +
                         ", value " + Fixed(rec.value_loss, 4) + ") " + Fixed(rate, 1) + " samples/s");

    const bool epoch_end = state.step % options.steps_per_epoch == 0;
    if (epoch_end) {
      EpochMetrics m;
      m.epoch = epoch;
      m.step = state.step;
      m.stage = stage;
      m.train_loss = state.epoch_loss_count > 0 ? state.epoch_loss_sum / state.epoch_loss_count : 0;
      if (val && options.val_pairs > 0) {
        progress->Report(state.step, total, "validating epoch " + std::to_string(epoch + 1));
        CAMLOC_RETURN_IF_ERROR(
            Validate(net, *val, options.val_pairs, options, stage, &m, &summary.warnings, &warned_seek));
      }
      val_out << m.epoch << ',' << m.step << ',' << m.stage << ',' << m.train_loss << ',' << m.val_pairs
              << ',' << m.median_trans_err_m << ',' << m.median_rot_err_deg << ',' << m.mean_pose_loss
              << ',' << m.mean_value_err << '\n';
      summary.epochs.push_back(m);
      state.epoch_loss_sum = 0;
      state.epoch_loss_count = 0;
    }
    if (epoch_end || (options.checkpoint_every_steps > 0 &&
                      state.step % options.checkpoint_every_steps == 0)) {
      CAMLOC_RETURN_IF_ERROR(checkpoint());
    }
  }
  summary.train_seconds = train_seconds;
  summary.samples_per_s = train_seconds > 0 ? samples / train_seconds : 0;
  if (!summary.cancelled) {
    summary.stopped_early = state.step < total;
    if (checkpoint_step != state.step) CAMLOC_RETURN_IF_ERROR(checkpoint());
    config.trained_steps = state.step;
    net->eval();
    CAMLOC_RETURN_IF_ERROR(internal::SaveModel(net, config, options.ModelPath()));
    summary.model_path = options.ModelPath();
  }
  log.flush();
  val_out.flush();
  if (!log || !val_out) return Status::Error("cannot write the logs in " + options.output_dir);
  return summary;
}

Status ExportCheckpointAsModel(const std::string& checkpoint_path, const std::string& model_path) {
  auto archive = internal::OpenArchive(checkpoint_path);
  if (!archive) return archive.status();
  auto config = internal::ReadHeader(**archive, internal::kCheckpointKind, checkpoint_path);
  if (!config) return config.status();
  PoseNetwork net(*config);
  CAMLOC_RETURN_IF_ERROR(internal::ReadNetwork(**archive, net, checkpoint_path));
  return internal::SaveModel(net, *config, model_path);
}

}  // namespace camloc::model
