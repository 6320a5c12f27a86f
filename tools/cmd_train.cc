// `camloc-cli train`: trains EnforceNet or PoseRegression on pairs rendered on the fly from
// a generated data set (see core/dataset/pair_sampler.h and core/model/trainer.h).
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/progress.h"
#include "core/dataset/dataset.h"
#include "core/dataset/training_set.h"
#include "core/io/io_util.h"
#include "core/model/trainer.h"
#include "tools/command.h"

namespace fs = std::filesystem;

namespace camloc::cli {
namespace {

CancelFlag g_cancel;
void OnSigint(int) { g_cancel.Cancel(); }

struct TrainArgs {
  std::string data, setting = "SPDT-mix", out, arch = "enforcenet", resume, init_from, range = "paper", eval_part = "val";
  std::string export_checkpoint, trunk = "stacked", input = "160x120", colour_from = "image";
  int epochs = 20, threads = 0, workers = 1, batch = 16, stage2 = -1, base_channels = 16;
  int64_t steps = 500, val_pairs = 256, checkpoint_every = 500, stop_after = 0;
  int pairs_per_keyframe = 50;
  double final_lr_fraction = 1.0;
  double lr = 1e-3;
  double loss_rot = 100.0, loss_trans = 1.0, loss_value = 0.1;  // the paper's a1, a2, a3
  uint64_t seed = 1;
  bool intensity = false;
  int splat = 0;
  double ambiguous = 0;                         // share of ambiguous guesses (PairSamplerOptions)
  std::vector<double> ambiguous_depth{3, 15};   // their depths, MIN MAX metres
};

// "paper", "cmrnet" or "T,R": +-T metres on every axis and +-R degrees on every angle.
Result<PerturbationRange> ParseRange(const std::string& text) {
  if (text == "paper") return PerturbationRange::Paper();
  if (text == "cmrnet") return PerturbationRange::Cmrnet();
  const auto fields = io::internal::SplitCsv(text);
  double t = 0, r = 0;
  if (fields.size() == 2 && io::internal::ParseDouble(fields[0], &t) && io::internal::ParseDouble(fields[1], &r) &&
      std::isfinite(t) && std::isfinite(r) && t >= 0 && r >= 0 && t <= 10 && r <= 45 && (t > 0 || r > 0))
    return PerturbationRange::Symmetric(t, r);
  return Result<PerturbationRange>::Error("--range must be paper, cmrnet or METRES,DEGREES (0-10 m, 0-45 deg, "
                                          "not both 0), got '" + text + "'");
}

// "WxH": the network input size (width and height even, 32..1280 x 24..960).
Status ParseInputSize(const std::string& text, int* w, int* h) {
  const std::string_view t(text);
  const size_t x = t.find('x');
  int64_t pw = 0, ph = 0;
  if (x == std::string_view::npos || !io::internal::ParseInt64(t.substr(0, x), &pw) ||
      !io::internal::ParseInt64(t.substr(x + 1), &ph) || pw < 32 || pw > 1280 || ph < 24 || ph > 960 || pw % 2 ||
      ph % 2)
    return Status::Error("--input must be WIDTHxHEIGHT, even, 32-1280 x 24-960 (e.g. 320x240), got " +
                         io::internal::Quote(text));
  *w = static_cast<int>(pw);
  *h = static_cast<int>(ph);
  return Status::Ok();
}

int RunExport(const TrainArgs& a) {
  if (Status s = model::ExportCheckpointAsModel(a.export_checkpoint, a.out); !s.ok()) return Fail(s.message());
  std::printf("model %s written from checkpoint %s\n", a.out.c_str(), a.export_checkpoint.c_str());
  return kExitOk;
}

int RunTrain(const TrainArgs& a) {
  if (!a.export_checkpoint.empty()) return RunExport(a);
  if (a.data.empty()) return Fail("--data is required (unless --export)");
  auto range = ParseRange(a.range);
  if (!range.ok()) return Fail(range.message());
  int input_w = 0, input_h = 0;
  if (Status s = ParseInputSize(a.input, &input_w, &input_h); !s.ok()) return Fail(s.message());
  auto dataset = dataset::Dataset::Open(a.data);
  if (!dataset.ok()) return Fail(dataset.message());
  dataset::MapCache maps(&*dataset);
  std::fprintf(stderr, "loading %s keyframes and maps...\n", a.setting.c_str());
  auto train_set = dataset::LoadKeyframes(*dataset, maps, a.setting, dataset::Part::kTrain);
  if (!train_set.ok()) return Fail(train_set.message());
  if (a.eval_part != "val" && a.eval_part != "test")
    return Fail("--eval-part must be val or test, got '" + a.eval_part + "'");
  auto val_set = dataset::LoadKeyframes(*dataset, maps, a.setting,
                                        a.eval_part == "test" ? dataset::Part::kTest : dataset::Part::kVal);
  if (!val_set.ok()) return Fail(val_set.message());

  dataset::PairSamplerOptions po;
  po.width = input_w;
  po.height = input_h;
  po.range = *range;
  po.seed = a.seed;
  po.workers = a.workers;
  po.pairs_per_keyframe = a.pairs_per_keyframe;
  po.render.intensity = a.intensity;
  po.render.splat_radius_px = a.splat;
  po.colour_from_true_depth = a.colour_from == "true-depth";
  po.ambiguous_share = a.ambiguous;
  if (a.ambiguous_depth.size() != 2)
    return Fail("--ambiguous-depth: expected MIN,MAX in metres, got " + std::to_string(a.ambiguous_depth.size()) +
                " values");
  po.ambiguous_depth_min_m = a.ambiguous_depth[0];
  po.ambiguous_depth_max_m = a.ambiguous_depth[1];
  if (Status s = po.Check(); !s.ok()) return Fail("--ambiguous/--ambiguous-depth: " + s.message());
  dataset::PairSamplerOptions vo = po;
  vo.seed = a.seed + 1000003;  // validation pairs differ from training pairs
  vo.augmentation.enabled = false;
  vo.workers = 0;

  model::TrainOptions o;
  auto arch = model::ParseArchitecture(a.arch);
  if (!arch.ok()) return Fail(arch.message());
  o.model.arch = *arch;
  o.model.input_width = po.width;
  o.model.input_height = po.height;
  o.model.base_channels = a.base_channels;
  auto trunk = model::ParseTrunk(a.trunk);
  if (!trunk.ok()) return Fail(trunk.message());
  o.model.trunk = *trunk;
  o.model.intensity_input = a.intensity;
  o.model.depth_splat_px = a.splat;
  o.model.seed = a.seed;
  o.batch_size = a.batch;
  o.epochs = a.epochs;
  o.steps_per_epoch = a.steps;
  o.stage2_start_epoch = a.stage2;
  o.threads = a.threads;
  o.val_pairs = a.val_pairs;
  o.checkpoint_every_steps = a.checkpoint_every;
  o.stop_after_steps = a.stop_after;
  o.resume_from = a.resume;
  o.init_from = a.init_from;
  o.final_learning_rate_fraction = a.final_lr_fraction;
  o.learning_rate = a.lr;
  o.loss.rotation = a.loss_rot;
  o.loss.translation = a.loss_trans;
  o.loss.value = a.loss_value;
  o.output_dir = a.out + ".train";
  std::string description = train_set->description + "; perturbation " + a.range + "; seed " +
                            std::to_string(a.seed);
  if (a.intensity) description += "; with map intensity";
  if (o.model.trunk != model::Trunk::kStacked) description += "; " + a.trunk + " trunk";
  if (a.splat > 0) description += "; depth splats " + std::to_string(a.splat) + " px";
  if (input_w != 160 || input_h != 120)
    description += "; input " + std::to_string(input_w) + "x" + std::to_string(input_h);
  if (po.colour_from_true_depth) description += "; colour input = map depth at the true pose (diagnostic)";
  if (po.ambiguous_share > 0) {
    char amb[128];
    std::snprintf(amb, sizeof amb, "; ambiguous guesses %g (depths %g-%g m)", po.ambiguous_share,
                  po.ambiguous_depth_min_m, po.ambiguous_depth_max_m);
    description += amb;
  }
  if (!a.init_from.empty()) description += "; fine-tuned from " + fs::path(a.init_from).filename().string();
  if (a.loss_rot != 100.0 || a.loss_trans != 1.0 || a.loss_value != 0.1) {
    char w[96];
    std::snprintf(w, sizeof w, "; loss weights %g %g %g", a.loss_rot, a.loss_trans, a.loss_value);
    description += w;
  }
  o.model.training_data = description;
  if (Status s = o.Check(); !s.ok()) return Fail(s.message());
  if (Status s = po.Check(); !s.ok()) return Fail(s.message());

  dataset::PairSampler train(train_set->keyframes, train_set->maps, po, description);
  dataset::PairSampler val(val_set->keyframes, val_set->maps, vo, val_set->description);
  std::fprintf(stderr, "%s\n%s\ntraining %s, %d epochs x %lld steps, batch %d; output in %s\n",
               train_set->description.c_str(), val_set->description.c_str(), a.arch.c_str(), a.epochs,
               static_cast<long long>(a.steps), a.batch, o.output_dir.c_str());

  g_cancel.Reset();
  std::signal(SIGINT, OnSigint);
  std::signal(SIGTERM, OnSigint);
  ConsoleProgress progress(&g_cancel, 1.0);
  auto summary = model::Train(o, train, &val, &progress);
  progress.Finish();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!summary.ok()) return Fail(summary.message());
  for (const auto& w : summary->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (summary->cancelled) {
    std::fprintf(stderr, "interrupted at step %lld; checkpoint %s (resume with --resume %s)\n",
                 static_cast<long long>(summary->steps_done), summary->checkpoint_path.c_str(),
                 summary->checkpoint_path.c_str());
    return kExitInterrupted;
  }
  std::error_code ec;
  fs::copy_file(summary->model_path, a.out, fs::copy_options::overwrite_existing, ec);
  if (ec) return Fail("cannot write " + a.out + ": " + ec.message());
  if (summary->stopped_early) {
    std::fprintf(stderr, "stopped after step %lld of %lld (--stop-after); checkpoint %s continues it (--resume)\n",
                 static_cast<long long>(summary->steps_done), static_cast<long long>(o.TotalSteps()),
                 summary->checkpoint_path.c_str());
  }
  std::printf("model %s (%lld parameters), %lld steps in %.0f s, %.1f samples/s\n", a.out.c_str(),
              static_cast<long long>(summary->parameters), static_cast<long long>(summary->steps_done),
              summary->train_seconds, summary->samples_per_s);
  if (!summary->epochs.empty()) {
    const auto& e = summary->epochs.back();
    std::printf("validation (last epoch): median translation error %.4f m, median rotation error %.3f deg\n",
                e.median_trans_err_m, e.median_rot_err_deg);
  }
  return kExitOk;
}

CommandRegistrar registrar("train", 40, [](CLI::App& app) {
  app.description("Train EnforceNet (or the PoseRegression baseline) on pairs rendered from a data set");
  auto a = std::make_shared<TrainArgs>();
  app.add_option("--data", a->data, "Data set root (camloc-cli generate); required unless --export");
  app.add_option("--setting", a->setting, "Training setting: SPST|SPDT|SPDTDC|DPDT|ALL - pure|mix")
      ->capture_default_str();
  app.add_option("--out", a->out, "Model file to write (training files go to OUT.train/)")->required();
  app.add_option("--arch", a->arch, "enforcenet | poseregression")->capture_default_str();
  app.add_option("--epochs", a->epochs, "Epochs")->capture_default_str();
  app.add_option("--steps", a->steps, "Optimizer steps per epoch")->capture_default_str();
  app.add_option("--batch", a->batch, "Batch size (the paper: 16)")->capture_default_str();
  app.add_option("--stage2-epoch", a->stage2, "First epoch training the value head too (-1: half way)")
      ->capture_default_str();
  app.add_option("--trunk", a->trunk,
                 "stacked (the paper's: colour and depth as input planes of one ConvNet) | correlation "
                 "(separate encoders and a correlation layer, CMRNet-like)")
      ->capture_default_str();
  app.add_option("--base-channels", a->base_channels, "Channels of the first convolution")->capture_default_str();
  app.add_option("--input", a->input,
                 "Network input size WIDTHxHEIGHT (images and depth are resized to it; the camera's aspect "
                 "ratio should match)")
      ->capture_default_str();
  app.add_option("--lr", a->lr, "RMSProp learning rate (the paper: 1e-3)")->capture_default_str();
  app.add_option("--loss-rot", a->loss_rot, "Loss weight a1 on |dr - dr^| (radians; the paper: 100)")->capture_default_str();
  app.add_option("--loss-trans", a->loss_trans, "Loss weight a2 on |dt - dt^| (metres; the paper: 1)")->capture_default_str();
  app.add_option("--loss-value", a->loss_value, "Loss weight a3 on |S - V| (the paper: 0.1)")->capture_default_str();
  app.add_option("--final-lr-fraction", a->final_lr_fraction,
                 "Learning rate decays linearly to this fraction of --lr (1: constant, as in the paper)")
      ->capture_default_str();
  app.add_flag("--intensity", a->intensity,
               "Give the network the map's LiDAR intensity as a fifth input plane (the map must have "
               "intensity; with --init-from a 4-plane model, its weights for the new plane start at zero)");
  app.add_option("--splat", a->splat,
                 "Render the depth images with point splats of this radius in pixels (0: one pixel a point); "
                 "stored in the model, the localizer renders the same way")
      ->capture_default_str()
      ->check(CLI::Range(0, 32));
  app.add_option("--colour-from", a->colour_from,
                 "Colour input: image (the camera image) or true-depth (diagnostic: the map's depth at the true "
                 "pose as grey, so both inputs are depth; such a model cannot localize a camera image)")
      ->capture_default_str()
      ->check(CLI::IsMember({"image", "true-depth"}));
  app.add_option("--resume", a->resume, "Checkpoint to continue from");
  app.add_option("--init-from", a->init_from,
                 "Model file to start from (fine-tuning: its weights, a fresh optimizer and step count)");
  app.add_option("--threads", a->threads, "LibTorch threads (0: all cores)")->capture_default_str();
  app.add_option("--workers", a->workers, "Pair rendering threads")->capture_default_str();
  app.add_option("--pairs-per-keyframe", a->pairs_per_keyframe, "Pairs per keyframe in an epoch of the sampler")
      ->capture_default_str();
  app.add_option("--range", a->range, "Perturbation range: paper (0.5 m, 5 deg) | cmrnet | T,R (+-T m, +-R deg)")->capture_default_str();
  app.add_option("--ambiguous", a->ambiguous,
                 "Share (0-1) of guesses whose sideways and vertical shift is paired with the turn that keeps "
                 "the scene at one depth in place, so that only parallax tells them from the truth (the "
                 "direction a localizer's errors are left in)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--ambiguous-depth", a->ambiguous_depth,
                 "MIN,MAX: the depths (m) that --ambiguous guesses keep in place, drawn uniformly")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  app.add_option("--export", a->export_checkpoint,
                 "Write the network of this checkpoint (e.g. of an interrupted run) to --out as a model file, "
                 "and do not train");
  app.add_option("--val-pairs", a->val_pairs, "Validation pairs per epoch")->capture_default_str();
  app.add_option("--eval-part", a->eval_part,
                 "Split evaluated after each epoch into validation.csv: val | test (test: the ablation's "
                 "test-pose-loss curve)")
      ->capture_default_str();
  app.add_option("--checkpoint-every", a->checkpoint_every, "Steps between checkpoints")->capture_default_str();
  app.add_option("--stop-after", a->stop_after,
                 "Stop after this step and write the model, keeping the learning-rate schedule of all "
                 "epochs (repeats the first steps of the full run; 0: all steps)")
      ->capture_default_str();
  app.add_option("--seed", a->seed, "Seed of weights, pairs and augmentation")->capture_default_str();
  return [a] { return RunTrain(*a); };
});

}  // namespace
}  // namespace camloc::cli
