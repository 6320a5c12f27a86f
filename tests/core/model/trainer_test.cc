#include "core/model/trainer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "core/base/timer.h"
#include "core/model/pose_net.h"
#include "core/model/synthetic_pairs.h"
#include "tests/testing/testing.h"

namespace camloc::model {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Cancels once a step >= `after` was reported.
class CancelAfter : public Progress {
 public:
  explicit CancelAfter(int64_t after) : after_(after) {}
  void Report(int64_t done, int64_t, const std::string& what) override {
    last_done_ = done;
    if (what.rfind("stage", 0) == 0) last_text_ = what;
  }
  bool Cancelled() const override { return last_done_.load() >= after_; }
  std::string last_text_;

 private:
  int64_t after_;
  std::atomic<int64_t> last_done_{0};
};

// Fails after `ok_calls` successful calls.
class FailingSource : public PairSource {
 public:
  explicit FailingSource(int ok_calls) : inner_(MakeSyntheticPairs(4, 1, {40, 30})), ok_calls_(ok_calls) {}
  Status Next(int batch, std::vector<TrainingPair>* pairs) override {
    if (ok_calls_-- <= 0) return Status::Error("renderer crashed");
    return inner_.Next(batch, pairs);
  }

 private:
  InMemoryPairSource inner_;
  int ok_calls_;
};

ModelConfig SmallConfig() {
  ModelConfig c;
  c.input_width = 40;
  c.input_height = 30;
  c.base_channels = 4;
  c.hidden_units = 32;
  c.seed = 5;
  return c;
}

class TrainerTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = camloc::testing::MakeTempDir("trainer_test"); }
  void TearDown() override { fs::remove_all(dir_); }
  TrainOptions Options(const std::string& name) const {
    TrainOptions o;
    o.model = SmallConfig();
    o.batch_size = 4;
    o.epochs = 3;
    o.steps_per_epoch = 2;
    o.stage2_start_epoch = 2;
    o.threads = 1;
    o.output_dir = dir_ + "/" + name;
    o.checkpoint_every_steps = 0;
    o.val_pairs = 8;
    return o;
  }
  std::string dir_;
};

TEST_F(TrainerTest, OptionsCheckNamesTheField) {
  TrainOptions o = Options("x");
  EXPECT_TRUE(o.Check().ok());
  o.batch_size = 0;
  EXPECT_THAT(o.Check().message(), HasSubstr("batch_size"));
  o = Options("x");
  o.output_dir.clear();
  EXPECT_THAT(o.Check().message(), HasSubstr("output_dir"));
  o = Options("x");
  o.stage2_start_epoch = 7;
  EXPECT_THAT(o.Check().message(), HasSubstr("stage2_start_epoch"));
  o = Options("x");
  o.model.input_height = 2;
  EXPECT_THAT(o.Check().message(), HasSubstr("input_height"));
  o = Options("x");
  o.stage2_start_epoch = -1;
  EXPECT_EQ(o.ResolvedStage2Epoch(), 1);  // epochs / 2
  o.model.arch = Architecture::kPoseRegression;
  EXPECT_EQ(o.ResolvedStage2Epoch(), o.epochs);  // never
  InMemoryPairSource src(MakeSyntheticPairs(2, 1, {40, 30}));
  o.batch_size = -3;
  auto r = Train(o, src, nullptr, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("batch_size"));
}

// A handful of fixed pairs, whose label is a function of the images, must be learned: the
// pose loss of the trained model (eval mode, through the model file) falls at least 10x
// below the untrained network's.
TEST_F(TrainerTest, OverfitsAHandfulOfPairs) {
  const auto pairs = MakeSyntheticPairs(8, 21, {40, 30});
  InMemoryPairSource src(pairs, "8 synthetic pairs"), val(pairs);
  TrainOptions o = Options("overfit");
  o.batch_size = 8;
  o.epochs = 2;
  o.steps_per_epoch = 150;
  o.stage2_start_epoch = 1;
  o.val_pairs = 8;
  o.model.hidden_units = 64;
  // The paper's rate, falling to 2 % of it: with a constant rate the L2-norm loss jitters
  // at a floor proportional to the rate instead of settling.
  o.final_learning_rate_fraction = 0.02;
  auto pose_loss = [&](const PoseNet& net) {
    double sum = 0;
    for (const auto& p : pairs) {
      const Prediction pr = net.Predict(p.rgb, p.depth);
      sum += o.loss.rotation * (pr.delta_r_rad - p.delta_r_rad).norm() +
             o.loss.translation * (pr.delta_t_m - p.delta_t_m).norm();
    }
    return sum / pairs.size();
  };
  auto untrained = PoseNet::Create(o.model);
  ASSERT_TRUE(untrained.ok());
  const double before = pose_loss(*untrained);
  Timer timer;
  auto summary = Train(o, src, &val, nullptr);
  ASSERT_TRUE(summary.ok()) << summary.message();
  auto trained = PoseNet::Load(summary->model_path);
  ASSERT_TRUE(trained.ok()) << trained.message();
  const double after = pose_loss(*trained);
  std::printf("pose loss %.4f -> %.4f (last training step %.4f) in %.1f s (%.0f samples/s)\n",
              before, after, summary->steps.back().pose_loss, timer.Seconds(), summary->samples_per_s);
  EXPECT_LT(after, before / 10);
  EXPECT_EQ(trained->config().trained_steps, 300);
  EXPECT_EQ(trained->config().training_data, "8 synthetic pairs");
  // The validation metrics (same pairs) fall too, and the value head learned that these
  // guesses are good: V approaches S = -L_pose.
  ASSERT_EQ(summary->epochs.size(), 2u);
  EXPECT_LT(summary->epochs[1].median_trans_err_m, summary->epochs[0].median_trans_err_m + 1e-9);
  EXPECT_EQ(summary->epochs[1].stage, 2);
  const Prediction pr = trained->Predict(pairs[0].rgb, pairs[0].depth);
  EXPECT_TRUE(pr.has_value);
  EXPECT_LT(std::abs(pr.value), before);
}

TEST_F(TrainerTest, ResumeGivesTheSameStepsAsUninterruptedTraining) {
  const auto pairs = MakeSyntheticPairs(6, 3, {40, 30});
  // Uninterrupted: 3 epochs of 2 steps, stage 2 from epoch 2 (steps 5, 6).
  // Validation reads its own source: sharing one would move the training stream.
  InMemoryPairSource src_a(pairs), val_a(pairs);
  auto full = Train(Options("full"), src_a, &val_a, nullptr);
  ASSERT_TRUE(full.ok()) << full.message();
  ASSERT_EQ(full->steps.size(), 6u);

  // Interrupted after step 3 (mid-epoch, before the stage switch), then resumed.
  InMemoryPairSource src_b(pairs), val_b(pairs);
  CancelAfter cancel(3);
  TrainOptions ob = Options("split");
  auto first = Train(ob, src_b, &val_b, &cancel);
  ASSERT_TRUE(first.ok()) << first.message();
  EXPECT_TRUE(first->cancelled);
  EXPECT_EQ(first->steps_done, 3);
  EXPECT_TRUE(first->model_path.empty());
  ASSERT_TRUE(fs::exists(ob.CheckpointPath()));
  EXPECT_THAT(cancel.last_text_, HasSubstr("stage 1 epoch 2/3 step 3"));
  EXPECT_THAT(cancel.last_text_, HasSubstr("samples/s"));

  InMemoryPairSource src_c(pairs), val_c(pairs);  // fresh sources: the trainer seeks them
  ob.resume_from = ob.CheckpointPath();
  auto second = Train(ob, src_c, &val_c, nullptr);
  ASSERT_TRUE(second.ok()) << second.message();
  EXPECT_TRUE(second->warnings.empty());
  EXPECT_EQ(second->start_step, 3);
  ASSERT_EQ(second->steps.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const StepRecord& a = full->steps[3 + i];
    const StepRecord& b = second->steps[i];
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.stage, b.stage);
    EXPECT_DOUBLE_EQ(a.loss, b.loss) << "step " << a.step;
    EXPECT_DOUBLE_EQ(a.value_loss, b.value_loss) << "step " << a.step;
  }
  EXPECT_GT(second->steps[2].value_loss, 0.0);  // stage 2 reached after the resume
  // The validation rows of the epochs finished after the resume match too.
  ASSERT_EQ(second->epochs.size(), 2u);
  EXPECT_DOUBLE_EQ(second->epochs[1].median_rot_err_deg, full->epochs[2].median_rot_err_deg);
  EXPECT_DOUBLE_EQ(second->epochs[0].train_loss, full->epochs[1].train_loss);

  // Both final models predict the same.
  auto ma = PoseNet::Load(full->model_path);
  auto mb = PoseNet::Load(second->model_path);
  ASSERT_TRUE(ma.ok() && mb.ok());
  const auto pa = ma->Predict(pairs[0].rgb, pairs[1].depth);
  const auto pb = mb->Predict(pairs[0].rgb, pairs[1].depth);
  EXPECT_EQ(pa.delta_t_m, pb.delta_t_m);
  EXPECT_EQ(pa.value, pb.value);

  // validation.csv of the split run: header + 3 epochs, no duplicates.
  std::ifstream csv(ob.output_dir + "/validation.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 4);
}

// A run stopped with stop_after_steps repeats the first steps of the full run (the learning
// rate follows the full schedule), writes a model, and its checkpoint continues it exactly.
TEST_F(TrainerTest, StopAfterRepeatsTheFullRunAndItsCheckpointContinuesIt) {
  const auto pairs = MakeSyntheticPairs(6, 4, {40, 30});
  TrainOptions of = Options("full");
  of.final_learning_rate_fraction = 0.1;  // a falling rate: a shorter schedule would differ
  InMemoryPairSource src_a(pairs), val_a(pairs);
  auto full = Train(of, src_a, &val_a, nullptr);
  ASSERT_TRUE(full.ok()) << full.message();
  ASSERT_EQ(full->steps.size(), 6u);
  EXPECT_FALSE(full->stopped_early);

  TrainOptions os = of;
  os.output_dir = dir_ + "/stopped";
  os.stop_after_steps = 3;  // mid-epoch: the last checkpoint before it is at step 2
  InMemoryPairSource src_b(pairs), val_b(pairs);
  auto stopped = Train(os, src_b, &val_b, nullptr);
  ASSERT_TRUE(stopped.ok()) << stopped.message();
  EXPECT_TRUE(stopped->stopped_early);
  EXPECT_FALSE(stopped->cancelled);
  EXPECT_EQ(stopped->steps_done, 3);
  ASSERT_EQ(stopped->steps.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(stopped->steps[i].loss, full->steps[i].loss) << i;
  ASSERT_TRUE(fs::exists(stopped->model_path));
  auto model = PoseNet::Load(stopped->model_path);
  ASSERT_TRUE(model.ok()) << model.message();
  EXPECT_EQ(model->config().trained_steps, 3);

  // Its checkpoint is at step 3, so resuming it without the stop gives the full run's steps 4-6.
  TrainOptions orr = os;
  orr.stop_after_steps = 0;
  orr.resume_from = os.CheckpointPath();
  InMemoryPairSource src_c(pairs), val_c(pairs);
  auto rest = Train(orr, src_c, &val_c, nullptr);
  ASSERT_TRUE(rest.ok()) << rest.message();
  EXPECT_EQ(rest->start_step, 3);
  ASSERT_EQ(rest->steps.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(rest->steps[i].loss, full->steps[3 + i].loss) << i;

  // A stop at or before the checkpoint's step, or beyond the schedule, is an error.
  orr.stop_after_steps = 2;
  orr.resume_from = of.CheckpointPath();  // the full run's, at step 6
  auto early = Train(orr, src_c, &val_c, nullptr);
  ASSERT_FALSE(early.ok());
  EXPECT_THAT(early.message(), HasSubstr("not beyond the checkpoint's step 6"));
  os.stop_after_steps = 7;
  EXPECT_THAT(os.Check().message(), HasSubstr("stop_after_steps must be in [0, epochs x steps_per_epoch = 6]"));
}

TEST_F(TrainerTest, ResumeWithOtherOptionsIsRejected) {
  const auto pairs = MakeSyntheticPairs(4, 3, {40, 30});
  InMemoryPairSource src(pairs);
  TrainOptions o = Options("mismatch");
  o.epochs = 1;
  o.stage2_start_epoch = 1;
  ASSERT_TRUE(Train(o, src, nullptr, nullptr).ok());
  TrainOptions other = o;
  other.resume_from = o.CheckpointPath();
  other.epochs = 2;
  other.batch_size = 2;
  auto r = Train(other, src, nullptr, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("batch_size = 4"));
  other = o;
  other.resume_from = o.CheckpointPath();
  other.model.base_channels = 8;
  r = Train(other, src, nullptr, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("base_channels 4 vs 8"));
  // A model file is not a checkpoint.
  other = o;
  other.resume_from = o.ModelPath();
  r = Train(other, src, nullptr, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("expected a camloc-checkpoint"));
}

// Fine-tuning starts from the given model's weights: one step at a negligible rate leaves
// its predictions nearly as they were, while a fresh network predicts something else.
TEST_F(TrainerTest, InitFromStartsAtTheGivenModelsWeights) {
  const auto pairs = MakeSyntheticPairs(4, 9, {40, 30});
  InMemoryPairSource src(pairs);
  TrainOptions a = Options("base");
  a.model.seed = 11;
  ASSERT_TRUE(Train(a, src, nullptr, nullptr).ok());
  auto base = PoseNet::Load(a.ModelPath());
  ASSERT_TRUE(base.ok()) << base.message();

  TrainOptions tune = Options("tuned");
  tune.model.seed = 12;  // other fresh weights, so "fresh" and "tuned" cannot agree by chance
  tune.epochs = 1;
  tune.steps_per_epoch = 1;
  tune.stage2_start_epoch = 1;
  tune.learning_rate = 1e-12;
  TrainOptions fresh = tune;
  fresh.output_dir = dir_ + "/fresh";
  tune.init_from = a.ModelPath();
  tune.loss.translation = 10;  // fine-tuning may change the loss weights
  ASSERT_TRUE(Train(tune, src, nullptr, nullptr).ok());
  ASSERT_TRUE(Train(fresh, src, nullptr, nullptr).ok());
  auto tuned = PoseNet::Load(tune.ModelPath());
  auto other = PoseNet::Load(fresh.ModelPath());
  ASSERT_TRUE(tuned.ok() && other.ok());
  double d_tuned = 0, d_fresh = 0;
  for (const auto& p : pairs) {
    const Prediction b = base->Predict(p.rgb, p.depth);
    d_tuned += (tuned->Predict(p.rgb, p.depth).delta_t_m - b.delta_t_m).norm();
    d_fresh += (other->Predict(p.rgb, p.depth).delta_t_m - b.delta_t_m).norm();
  }
  EXPECT_LT(d_tuned, 0.2 * d_fresh) << "tuned " << d_tuned << " vs fresh " << d_fresh;
  EXPECT_EQ(tuned->config().trained_steps, 1);  // the step count starts afresh

  // Another input size is fine: the layers are convolutions up to the adaptive pooling.
  const auto larger = MakeSyntheticPairs(4, 9, {48, 36});
  InMemoryPairSource larger_src(larger);
  TrainOptions resized = tune;
  resized.output_dir = dir_ + "/resized";
  resized.model.input_width = 48;
  resized.model.input_height = 36;
  ASSERT_TRUE(Train(resized, larger_src, nullptr, nullptr).ok());
  auto at48 = PoseNet::Load(resized.ModelPath());
  ASSERT_TRUE(at48.ok()) << at48.message();
  EXPECT_EQ(at48->config().input_width, 48);

  // The network must match; a checkpoint to resume from is another thing.
  TrainOptions wide = tune;
  wide.output_dir = dir_ + "/wide";
  wide.model.base_channels = 8;
  auto r = Train(wide, src, nullptr, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr(a.ModelPath()));
  EXPECT_THAT(r.message(), HasSubstr("base_channels"));
  TrainOptions both = tune;
  both.resume_from = a.CheckpointPath();
  EXPECT_THAT(both.Check().message(), HasSubstr("init_from"));
}

// A 4-plane model widened to take intensity predicts about what it did (the new plane's
// weights start at zero; the one step moves only the batch-norm statistics), whatever the
// intensity; the reverse, narrowing, is refused. (NetworkTest checks the exact copy.)
TEST_F(TrainerTest, InitFromAddsTheIntensityPlaneWithZeroWeights) {
  auto pairs = MakeSyntheticPairs(4, 9, {40, 30});
  InMemoryPairSource src(pairs);
  TrainOptions a = Options("base4");
  ASSERT_TRUE(Train(a, src, nullptr, nullptr).ok());
  auto base = PoseNet::Load(a.ModelPath());
  ASSERT_TRUE(base.ok()) << base.message();

  for (auto& p : pairs) {
    p.intensity = cv::Mat(p.depth.size(), CV_32FC1);
    cv::randu(p.intensity, 0.0f, 255.0f);
  }
  InMemoryPairSource src5(pairs);
  TrainOptions wide = Options("wide5");
  wide.model.intensity_input = true;
  wide.epochs = 1;
  wide.steps_per_epoch = 1;
  wide.stage2_start_epoch = 1;
  wide.learning_rate = 1e-12;
  wide.init_from = a.ModelPath();
  auto r = Train(wide, src5, nullptr, nullptr);
  ASSERT_TRUE(r.ok()) << r.message();
  auto widened = PoseNet::Load(wide.ModelPath());
  ASSERT_TRUE(widened.ok()) << widened.message();
  EXPECT_TRUE(widened->takes_intensity());
  double diff = 0, scale = 0;
  for (const auto& p : pairs) {
    const Prediction b = base->Predict(p.rgb, p.depth);
    diff += (widened->Predict(p.rgb, p.depth, p.intensity).delta_t_m - b.delta_t_m).norm();
    scale += b.delta_t_m.norm();
  }
  EXPECT_LT(diff, 0.05 * scale) << "widened " << diff << " vs base " << scale;
  EXPECT_THROW(widened->Predict(pairs[0].rgb, pairs[0].depth), CheckError);  // needs intensity

  TrainOptions narrow = Options("narrow");
  narrow.init_from = wide.ModelPath();
  auto n = Train(narrow, src, nullptr, nullptr);
  ASSERT_FALSE(n.ok());
  EXPECT_THAT(n.message(), HasSubstr("intensity_input true vs false"));
}

TEST_F(TrainerTest, CheckpointIsNotAModelUntilExported) {
  InMemoryPairSource src(MakeSyntheticPairs(4, 3, {40, 30}));
  TrainOptions o = Options("export");
  CancelAfter cancel(1);
  auto r = Train(o, src, nullptr, &cancel);
  ASSERT_TRUE(r.ok()) << r.message();
  auto as_model = PoseNet::Load(o.CheckpointPath());
  ASSERT_FALSE(as_model.ok());
  EXPECT_THAT(as_model.message(), HasSubstr("camloc-checkpoint, expected a camloc-model"));
  const std::string exported = dir_ + "/exported.pt";
  ASSERT_TRUE(ExportCheckpointAsModel(o.CheckpointPath(), exported).ok());
  auto loaded = PoseNet::Load(exported);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_EQ(loaded->config().trained_steps, 1);
}

TEST_F(TrainerTest, SourceFailuresAreErrorsThatKeepTheWork) {
  TrainOptions o = Options("failing");
  FailingSource failing(2);
  auto r = Train(o, failing, nullptr, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("renderer crashed"));
  EXPECT_THAT(r.message(), HasSubstr("checkpoint saved"));

  auto pairs = MakeSyntheticPairs(4, 3, {40, 30});
  pairs[2].depth = cv::Mat(30, 40, CV_16UC1, cv::Scalar(0));
  InMemoryPairSource bad(pairs);
  r = Train(Options("bad"), bad, nullptr, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), HasSubstr("pair 2: depth image must be"));
}

TEST_F(TrainerTest, UnseekableSourceResumesWithAWarning) {
  struct Unseekable : PairSource {
    InMemoryPairSource inner{MakeSyntheticPairs(4, 3, {40, 30})};
    Status Next(int b, std::vector<TrainingPair>* p) override { return inner.Next(b, p); }
  };
  Unseekable src;
  TrainOptions o = Options("unseekable");
  CancelAfter cancel(2);
  ASSERT_TRUE(Train(o, src, nullptr, &cancel).ok());
  o.resume_from = o.CheckpointPath();
  auto r = Train(o, src, nullptr, nullptr);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_THAT(r->warnings[0], HasSubstr("cannot seek"));
  EXPECT_EQ(r->steps_done, 6);
}

}  // namespace
}  // namespace camloc::model
