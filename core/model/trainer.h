// Training of EnforceNet / PoseRegression on pairs from a PairSource, with validation per
// epoch, checkpoints that resume exactly, and cancellation that saves a checkpoint.
//
// Files written (all under TrainOptions::output_dir unless said otherwise):
//   model.pt        the final model (PoseNet::Load reads it), written when training ends
//   validation.csv  one row per epoch: median translation / rotation error on the
//                   validation source (see EpochMetrics)
//   train_log.csv   one row per step: step, epoch, stage, losses
//   <checkpoint_dir>/checkpoint.pt   the latest checkpoint (weights, optimizer state,
//                   step, RNG state, training options)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/model/model_config.h"
#include "core/model/pair_source.h"

namespace camloc::model {

// Weights of the loss terms (paper: a1 = 100, a2 = 1, a3 = 0.1).
struct LossWeights {
  double rotation = 100.0;    // a1, on |dr - dr^|_2 (radians)
  double translation = 1.0;   // a2, on |dt - dt^|_2 (metres)
  double value = 0.1;         // a3, on |S - V|, S = -L_pose (EnforceNet only)
};

struct TrainOptions {
  ModelConfig model;  // architecture, input size, normalisation, seed
  int batch_size = 16;
  int epochs = 20;
  int64_t steps_per_epoch = 500;
  // First epoch (0-based) of stage 2, where the value head trains with the pose head;
  // earlier epochs train the trunk and pose head alone. -1: epochs / 2. Ignored for
  // PoseRegression (always stage 1). epochs means none.
  int stage2_start_epoch = -1;
  double learning_rate = 1e-3;  // RMSProp (alpha 0.99, eps 1e-8)
  // The learning rate falls linearly from learning_rate to learning_rate * this over all
  // steps; 1 keeps it constant (the paper). A falling rate lets the L2-norm loss, whose
  // gradient does not shrink near the optimum, settle instead of jittering at ~lr.
  double final_learning_rate_fraction = 1.0;
  LossWeights loss;
  int threads = 0;  // LibTorch intra-op threads; <= 0: all hardware threads
  std::string output_dir;      // required; created if missing
  std::string checkpoint_dir;  // "" = <output_dir>/checkpoints
  int64_t checkpoint_every_steps = 500;  // 0: only at the end of each epoch and on cancel
  // A checkpoint to continue from ("" = start afresh). Its network config, batch size,
  // steps per epoch, learning rate, loss weights and stage switch must match these options
  // (epochs may grow).
  std::string resume_from;
  // A model file whose weights the network starts from instead of fresh ones (fine-tuning,
  // e.g. with other loss weights); the optimizer and the step count start afresh. Its
  // network config must match `model`, or lack only the intensity plane that `model` adds
  // (its weights for it start at zero). Not together with resume_from.
  std::string init_from;
  int64_t val_pairs = 256;  // validation pairs per epoch (at most the source's Size())
  // Stops after this many steps (counted from step 0, also when resumed) as if the run had
  // been interrupted there, but writes the model and a checkpoint at that step; the
  // learning-rate schedule stays that of all epochs x steps_per_epoch, so a run stopped at
  // step N repeats the first N steps of the full run exactly, and resuming its checkpoint
  // continues it. 0: run all steps.
  int64_t stop_after_steps = 0;

  Status Check() const;
  int ResolvedStage2Epoch() const;
  int64_t TotalSteps() const { return static_cast<int64_t>(epochs) * steps_per_epoch; }
  std::string CheckpointDir() const;
  std::string CheckpointPath() const;  // <checkpoint dir>/checkpoint.pt
  std::string ModelPath() const;       // <output_dir>/model.pt
};

struct StepRecord {
  int64_t step = 0;  // 1-based: the number of optimizer steps done after this one
  int epoch = 0;     // 0-based
  int stage = 1;
  double loss = 0, pose_loss = 0, value_loss = 0;
};

struct EpochMetrics {
  int epoch = 0;   // 0-based
  int64_t step = 0;
  int stage = 1;
  double train_loss = 0;              // mean total loss of the epoch's steps
  int64_t val_pairs = 0;              // 0 when there is no validation source
  double median_trans_err_m = 0;      // median |dt - dt^| on the validation pairs
  double median_rot_err_deg = 0;      // median angle of R(dr^)^T R(dr)
  double mean_pose_loss = 0;          // L_pose on the validation pairs
  double mean_value_err = 0;          // mean |S - V| (EnforceNet)
};

struct TrainSummary {
  int64_t start_step = 0;  // > 0 when resumed
  int64_t steps_done = 0;  // step count reached (of TotalSteps())
  bool stopped_early = false;  // stopped at stop_after_steps before TotalSteps()
  bool cancelled = false;  // stopped by Progress::Cancelled(); a checkpoint was saved
  double train_seconds = 0;
  double samples_per_s = 0;  // training throughput, validation and saving excluded
  int64_t parameters = 0;
  std::string model_path;       // "" when cancelled
  std::string checkpoint_path;  // the last checkpoint written
  std::vector<StepRecord> steps;      // the steps of this run
  std::vector<EpochMetrics> epochs;   // the epochs finished in this run
  std::vector<std::string> warnings;  // e.g. the training source could not seek on resume
};

// Trains on `train` (batches of options.batch_size), validating on `val` (may be null)
// after each epoch. Progress reports carry the stage, epoch, step, loss and samples/s in
// `what`; done/total count steps. Returns an error for bad options, an unusable checkpoint,
// a failing source or unwritable files; cancellation is not an error.
Result<TrainSummary> Train(const TrainOptions& options, PairSource& train, PairSource* val,
                           Progress* progress);

// Writes the network of a checkpoint as a model file (e.g. after a cancelled run).
Status ExportCheckpointAsModel(const std::string& checkpoint_path, const std::string& model_path);

}  // namespace camloc::model
