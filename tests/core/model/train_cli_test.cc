// End to end: `camloc-cli generate --preset tiny`, `camloc-cli train` (loss weights, logs,
// resume checks) and `camloc-cli localize` with the model it wrote (candidate fusion,
// frames in parallel, several starts). The later stages of the chain (Manhattan,
// translation, forward, NMI polish): localize_chain_cli_test.cc.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <opencv2/core.hpp>

#include "core/geometry/pose.h"
#include "core/io/trajectory_io.h"
#include "core/localize/trace_io.h"
#include "core/model/pose_net.h"
#include "tests/testing/cli_fixture.h"
#include "tests/testing/testing.h"

namespace camloc {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class TrainCliTest : public testing::CliFixture<TrainCliTest> {
 public:
  static constexpr const char* kTempPrefix = "camloc-train-cli";

 protected:
  static int Lines(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) n += !line.empty() && line[0] != '#';  // data lines
    return n;
  }
  // The rows of a CSV file with a header line, as column -> text.
  static std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::string>> rows;
    auto split = [](const std::string& l) {
      std::vector<std::string> out;
      std::stringstream ss(l);
      std::string cell;
      while (std::getline(ss, cell, ',')) out.push_back(cell);
      return out;
    };
    if (std::getline(in, line)) header = split(line);
    while (std::getline(in, line)) {
      const auto cells = split(line);
      std::map<std::string, std::string> row;
      for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
      rows.push_back(std::move(row));
    }
    return rows;
  }
  static std::string Train(const std::string& out, const std::string& extra) {
    return "train --data " + *root_ + "/data --setting SPDT-mix --out " + out +
           " --epochs 2 --steps 3 --batch 2 --val-pairs 4 --threads 1 --base-channels 4 --seed 3 " + extra;
  }
};

TEST_F(TrainCliTest, InputSizeIsStoredAndTheLocalizerRendersAtIt) {
  const std::string model = *root_ + "/small-input.pt";
  ASSERT_EQ(Run(Train(model, "--input 48x36 --trunk correlation")), 0) << err_;
  auto net = model::PoseNet::Load(model);
  ASSERT_TRUE(net.ok()) << net.message();
  EXPECT_EQ(net->config().input_width, 48);
  EXPECT_EQ(net->config().input_height, 36);
  EXPECT_THAT(net->config().training_data, HasSubstr("input 48x36"));
  const std::string seq = *root_ + "/data/G0/T1_J0_K0", out = *root_ + "/est-small.tum";
  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --method enforcenet --iterations 2 --threads 1 "
                "--quiet --out " + out),
            0)
      << err_;
  EXPECT_EQ(Lines(out), 4);
  for (const std::string bad : {"48", "48x", "x36", "48xx36", "48x36x2", "47x36", "16x12", "48x-36", "ax36"}) {
    EXPECT_NE(Run(Train(*root_ + "/bad.pt", "--input " + bad)), 0) << bad;
    EXPECT_THAT(err_, HasSubstr("--input must be WIDTHxHEIGHT")) << bad;
  }
}

TEST_F(TrainCliTest, TrainsWithLossWeightsAndTheLocalizerUsesTheModel) {
  const std::string model = *root_ + "/m.pt";
  ASSERT_EQ(Run(Train(model, "--loss-trans 5")), 0) << err_;
  auto net = model::PoseNet::Load(model);
  ASSERT_TRUE(net.ok()) << net.message();
  EXPECT_THAT(net->config().training_data, HasSubstr("loss weights 100 5 0.1"));
  EXPECT_EQ(Lines(model + ".train/train_log.csv"), 1 + 6);   // header + one row a step
  EXPECT_EQ(Lines(model + ".train/validation.csv"), 1 + 2);  // header + one row an epoch

  // Resuming with other loss weights would silently change the objective: refused.
  EXPECT_NE(Run(Train(*root_ + "/m2.pt", "--resume " + model + ".train/checkpoints/checkpoint.pt")), 0);
  EXPECT_THAT(err_, HasSubstr("loss"));

  // The localizer runs the model with each candidate fusion.
  const std::string seq = *root_ + "/data/G0/T1_J0_K0";
  for (const std::string fusion : {"best", "mean", "weighted"}) {
    const std::string out = *root_ + "/est-" + fusion + ".tum";
    ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --method enforcenet --candidates 3 "
                  "--iterations 2 --threads 1 --quiet --fusion " + fusion + " --out " + out),
              0)
        << err_;
    EXPECT_EQ(Lines(out), 4) << fusion;  // the tiny sequences have 4 frames
    EXPECT_EQ(Lines(*root_ + "/est-" + fusion + ".errors.csv"), 1 + 4) << fusion;
  }
  // A second model refines the first one's estimate: its iterations follow in the trace.
  const std::string chained = *root_ + "/est-chained.tum", trace = *root_ + "/chained.json";
  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --method enforcenet --iterations 2 --threads 1 "
                "--quiet --refine-model " + model + " --refine-iterations 3 --out " + chained + " --trace " + trace),
            0)
      << err_;
  EXPECT_EQ(Lines(chained), 4);
  auto frames = localize::ReadTraceJson(trace);
  ASSERT_TRUE(frames.ok()) << frames.message();
  ASSERT_EQ(frames->size(), 4u);
  for (const auto& f : *frames) {
    EXPECT_EQ(f.result.method, "enforcenet+enforcenet");
    int first = 0, second = 0;
    for (const auto& it : f.result.iterations) (it.stage == 0 ? first : second) += 1;
    EXPECT_GE(first, 1);
    EXPECT_LE(first, 2);
    EXPECT_GE(second, 1);
    EXPECT_LE(second, 3);
  }
  // Two refine stages (a cascade), iterations given per stage: stages 0, 1, 2 in order.
  const std::string cascade = *root_ + "/est-cascade.tum", ctrace = *root_ + "/cascade.json";
  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --method enforcenet --iterations 1 --threads 1 "
                "--quiet --refine-model " + model + " --refine-model " + model +
                " --refine-iterations 1 --refine-iterations 2 --out " + cascade + " --trace " + ctrace),
            0)
      << err_;
  auto cframes = localize::ReadTraceJson(ctrace);
  ASSERT_TRUE(cframes.ok()) << cframes.message();
  ASSERT_EQ(cframes->size(), 4u);
  for (const auto& f : *cframes) {
    EXPECT_EQ(f.result.method, "enforcenet+enforcenet+enforcenet");
    std::vector<int> per_stage(3, 0);
    int last_stage = 0;
    for (const auto& it : f.result.iterations) {
      ASSERT_GE(it.stage, last_stage);  // stages in order
      ASSERT_LT(it.stage, 3);
      last_stage = it.stage;
      ++per_stage[it.stage];
    }
    EXPECT_EQ(per_stage[0], 1);
    EXPECT_EQ(per_stage[1], 1);
    EXPECT_GE(per_stage[2], 1);
    EXPECT_LE(per_stage[2], 2);
  }
  // Candidates given per stage, with the refine stages' own spread and fusion: the first
  // refine stage scores 3 candidates drawn within +-0.05 m / +-0.5 deg of its start (the
  // first stage keeps its default +-0.25 m / +-2.5 deg), the second runs plain regression.
  const std::string tta = *root_ + "/est-tta.tum", ttrace = *root_ + "/tta.json";
  ASSERT_EQ(Run("localize --data " + seq + " --model " + model + " --method enforcenet --iterations 1 --threads 1 "
                "--quiet --refine-model " + model + " --refine-model " + model +
                " --refine-iterations 1 --refine-candidates 3 --refine-candidates 1 --refine-fusion mean"
                " --refine-spread-trans 0.05 --refine-spread-rot 0.5 --out " + tta + " --trace " + ttrace),
            0)
      << err_;
  auto tframes = localize::ReadTraceJson(ttrace);
  ASSERT_TRUE(tframes.ok()) << tframes.message();
  ASSERT_EQ(tframes->size(), 4u);
  for (const auto& f : *tframes) {
    ASSERT_EQ(f.result.iterations.size(), 3u);
    const auto& first = f.result.iterations[0];
    const auto& refine1 = f.result.iterations[1];
    const auto& refine2 = f.result.iterations[2];
    EXPECT_EQ(first.candidates.size(), 4u);  // the first stage's default K
    EXPECT_DOUBLE_EQ(first.spread_trans_m, 0.25);
    ASSERT_EQ(refine1.candidates.size(), 3u);
    EXPECT_DOUBLE_EQ(refine1.spread_trans_m, 0.05);
    EXPECT_DOUBLE_EQ(refine1.spread_rot_deg, 0.5);
    for (const auto& c : refine1.candidates) {
      const PoseError d = ComputePoseError(c.world_from_camera, refine1.pose_before);
      EXPECT_LE(d.trans_xyz.cwiseAbs().maxCoeff(), 0.05 + 1e-6);
      EXPECT_LE(d.rot_deg(), 0.5 * std::sqrt(3.0) + 1e-6);
    }
    EXPECT_EQ(refine2.candidates.size(), 1u);
  }
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --refine-model " + model + " --refine-model " +
                model + " --refine-candidates 2 --refine-candidates 2 --refine-candidates 2 --out " + *root_ + "/x.tum"),
            0);
  EXPECT_THAT(err_, HasSubstr("--refine-candidates: expected one value for every --refine-model or one each (2), got 3"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --refine-model " + model +
                " --refine-fusion median --out " + *root_ + "/x.tum"),
            0);
  EXPECT_THAT(err_, HasSubstr("--refine-fusion: "));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --refine-model " + model +
                " --refine-candidates 2 --refine-spread-rot 100 --out " + *root_ + "/x.tum"),
            0);
  EXPECT_THAT(err_, HasSubstr("spread_rot_deg must be in [0, 90]"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --refine-model " + model + " --refine-model " +
                model + " --refine-iterations 1 --refine-iterations 2 --refine-iterations 3 --out " + *root_ + "/x.tum"),
            0);
  EXPECT_THAT(err_, HasSubstr("--refine-iterations: expected one value for every --refine-model or one each (2), got 3"));
  EXPECT_NE(Run("localize --data " + seq + " --method nmi --refine-model " + model + " --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("--refine-model needs a learned --method"));
  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --refine-model " + *root_ + "/missing.pt --out " +
                *root_ + "/x.tum"),
            0);
  EXPECT_THAT(err_, HasSubstr("--refine-model: "));

  EXPECT_NE(Run("localize --data " + seq + " --model " + model + " --fusion median --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("best, mean or weighted"));
}

TEST_F(TrainCliTest, CustomRangeAndExportOfAnInterruptedRunsCheckpoint) {
  const std::string model = *root_ + "/r.pt";
  // (--colour-from true-depth: the diagnostic's colour input, said in the description.)
  // (--stop-after: 4 of the 6 steps, the model written as at the end of a run.)
  // (--ambiguous: half the guesses along the parallax-only direction, said in the description.)
  ASSERT_EQ(Run(Train(model, "--range 0.25,1 --colour-from true-depth --stop-after 4 --ambiguous 0.5 "
                             "--ambiguous-depth 4,9")),
            0)
      << err_;
  EXPECT_THAT(err_, HasSubstr("stopped after step 4 of 6 (--stop-after)"));
  auto trained = model::PoseNet::Load(model);
  ASSERT_TRUE(trained.ok()) << trained.message();
  EXPECT_EQ(trained->config().trained_steps, 4);
  EXPECT_THAT(trained->config().training_data, HasSubstr("perturbation 0.25,1"));
  EXPECT_THAT(trained->config().training_data, HasSubstr("map depth at the true pose (diagnostic)"));
  EXPECT_THAT(trained->config().training_data, HasSubstr("ambiguous guesses 0.5 (depths 4-9 m)"));
  EXPECT_NE(Run(Train(*root_ + "/amb.pt", "--ambiguous 0.5 --ambiguous-depth 9,4")), 0);
  EXPECT_THAT(err_, HasSubstr("--ambiguous/--ambiguous-depth: "));
  EXPECT_NE(Run(Train(*root_ + "/amb.pt", "--ambiguous 1.5")), 0);

  // --export writes the checkpoint's network as a model file that loads and predicts like it.
  const std::string exported = *root_ + "/exported.pt";
  ASSERT_EQ(Run("train --export " + model + ".train/checkpoints/checkpoint.pt --out " + exported), 0) << err_;
  auto net = model::PoseNet::Load(exported);
  ASSERT_TRUE(net.ok()) << net.message();
  EXPECT_EQ(net->config().input_width, trained->config().input_width);
  EXPECT_EQ(net->config().base_channels, 4);
  cv::Mat rgb(48, 64, CV_8UC3), depth(48, 64, CV_32FC1);
  cv::randu(rgb, 0, 255);
  cv::randu(depth, 0.5f, 20.0f);
  const model::Prediction a = trained->Predict(rgb, depth), b = net->Predict(rgb, depth);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.delta_t_m[i], b.delta_t_m[i], 1e-6);
    EXPECT_NEAR(a.delta_r_rad[i], b.delta_r_rad[i], 1e-6);
  }
  EXPECT_NEAR(a.value, b.value, 1e-5);
  // A model file is not a checkpoint, and nothing is written then.
  EXPECT_NE(Run("train --export " + model + " --out " + *root_ + "/not.pt"), 0);
  EXPECT_THAT(err_, HasSubstr("expected a camloc-checkpoint"));
  EXPECT_FALSE(fs::exists(*root_ + "/not.pt"));

  for (const std::string bad : {"1", "0,0", "x,1", "1,-2", "0.5,5deg", "20,1"}) {
    EXPECT_EQ(Run(Train(*root_ + "/bad-range.pt", "--range " + bad)), 1) << bad;
    EXPECT_THAT(err_, HasSubstr("--range must be")) << bad;
  }
  EXPECT_NE(Run(Train(*root_ + "/bad-colour.pt", "--colour-from depth")), 0);
  EXPECT_THAT(err_, HasSubstr("--colour-from"));
  EXPECT_FALSE(fs::exists(*root_ + "/bad-colour.pt"));
  EXPECT_EQ(Run("train --out " + *root_ + "/no-data.pt"), 1);
  EXPECT_THAT(err_, HasSubstr("--data is required"));
}

// --intensity: a 4-plane model is widened to take the map intensity, and the localizer
// renders intensity for it.
TEST_F(TrainCliTest, IntensityPlaneFromAFourPlaneModel) {
  const std::string base = *root_ + "/base4.pt", wide = *root_ + "/wide5.pt";
  ASSERT_EQ(Run(Train(base, "")), 0) << err_;
  ASSERT_EQ(Run(Train(wide, "--intensity --init-from " + base)), 0) << err_;
  auto net = model::PoseNet::Load(wide);
  ASSERT_TRUE(net.ok()) << net.message();
  EXPECT_TRUE(net->takes_intensity());
  EXPECT_THAT(net->config().training_data, HasSubstr("with map intensity"));
  const std::string seq = *root_ + "/data/G0/T1_J0_K0", out = *root_ + "/est-int.tum";
  ASSERT_EQ(Run("localize --data " + seq + " --model " + wide + " --method enforcenet --candidates 2 "
                "--iterations 2 --threads 1 --quiet --out " + out),
            0)
      << err_;
  EXPECT_EQ(Lines(out), 4);
  // Resuming the widened run without --intensity names the difference.
  EXPECT_NE(Run(Train(*root_ + "/w2.pt", "--resume " + wide + ".train/checkpoints/checkpoint.pt")), 0);
  EXPECT_THAT(err_, HasSubstr("intensity_input"));
}

// Frames localized at once, each on one thread, give exactly what one thread gives: the
// results do not depend on the thread count (the whole chain, with the bundled models).
TEST_F(TrainCliTest, FramesInParallelGiveWhatOneThreadGives) {
  const std::string seq = *root_ + "/data/G0/T1_J0_K0";
  const std::string models = std::string(CAMLOC_SOURCE_DIR) + "/resources/models/";
  const std::string chain = "localize --data " + seq + " --model " + models + "enforcenet.pt --refine-model " + models +
                            "enforcenet-refine.pt --manhattan --translation-model " + models +
                            "enforcenet-translate320.pt --quiet --seed 4 ";
  const std::string one = *root_ + "/par-1", two = *root_ + "/par-2", three = *root_ + "/par-3";
  ASSERT_EQ(Run(chain + "--threads 1 --out " + one + ".tum"), 0) << err_;
  ASSERT_EQ(Run(chain + "--threads 2 --out " + two + ".tum"), 0) << err_;  // --parallel frames by default
  ASSERT_EQ(Run(chain + "--threads 3 --parallel frames --out " + three + ".tum"), 0) << err_;
  EXPECT_EQ(Lines(one + ".tum"), 4);
  for (const std::string ext : {".tum", ".init.txt", ".values.txt", ".iter1.tum", ".iter5.tum"}) {
    const std::string expected = testing::ReadTextFile(one + ext);
    ASSERT_FALSE(expected.empty()) << ext;
    EXPECT_EQ(testing::ReadTextFile(two + ext), expected) << ext;
    EXPECT_EQ(testing::ReadTextFile(three + ext), expected) << ext;
  }
  // One frame at a time on two threads runs, and so does --init previous (always so).
  ASSERT_EQ(Run(chain + "--threads 2 --parallel within --frames 0:2 --out " + *root_ + "/par-w.tum"), 0) << err_;
  EXPECT_EQ(Lines(*root_ + "/par-w.tum"), 2);
  ASSERT_EQ(Run(chain + "--threads 2 --init previous --frames 0:2 --out " + *root_ + "/par-p.tum"), 0) << err_;
  EXPECT_EQ(Lines(*root_ + "/par-p.tum"), 2);
  // Frames that depend on each other cannot run at once; bad values are named.
  EXPECT_NE(Run(chain + "--threads 2 --init previous --parallel frames --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("--init previous"));
  EXPECT_NE(Run(chain + "--parallel sometimes --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("--parallel: expected auto, frames or within, got 'sometimes'"));
}

TEST_F(TrainCliTest, StartsRunTheChainFromSeveralGuessesAndWriteTheirSpread) {
  const std::string seq = *root_ + "/data/G0/T1_J0_K0";
  const std::string models = std::string(CAMLOC_SOURCE_DIR) + "/resources/models/";
  const std::string chain = "localize --data " + seq + " --model " + models + "enforcenet.pt --refine-model " + models +
                            "enforcenet-refine.pt --quiet --seed 4 --frames 0:3 ";
  const std::string one = *root_ + "/st-1", three = *root_ + "/st-3", again = *root_ + "/st-3b";
  ASSERT_EQ(Run(chain + "--out " + one + ".tum"), 0) << err_;
  ASSERT_EQ(Run(chain + "--starts 3 --start-spread 0.3,3 --out " + three + ".tum"), 0) << err_;
  ASSERT_EQ(Run(chain + "--starts 3 --start-spread 0.3,3 --threads 1 --out " + again + ".tum"), 0) << err_;
  // Seeded: the same files on another thread count.
  for (const std::string ext : {".tum", ".spread.txt"})
    EXPECT_EQ(testing::ReadTextFile(three + ext), testing::ReadTextFile(again + ext)) << ext;
  EXPECT_FALSE(fs::exists(one + ".spread.txt"));
  EXPECT_EQ(Lines(three + ".spread.txt"), 3);  // the frames, after the comment line
  // errors.csv: the guess is the same as without --starts, three runs' evaluations, and
  // every frame's spread is that of .spread.txt.
  const auto single = ReadCsv(one + ".errors.csv"), multi = ReadCsv(three + ".errors.csv");
  ASSERT_EQ(single.size(), 3u);
  ASSERT_EQ(multi.size(), 3u);
  std::ifstream spread_file(three + ".spread.txt");
  std::string comment;
  std::getline(spread_file, comment);
  EXPECT_THAT(comment, HasSubstr("other 2 starts"));
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(multi[i].at("init_E_trans_m"), single[i].at("init_E_trans_m")) << i;
    EXPECT_EQ(single[i].at("agreeing_starts"), "0") << i;
    EXPECT_EQ(single[i].at("start_spread_m"), "nan") << i;
    const int agreeing = std::stoi(multi[i].at("agreeing_starts"));
    EXPECT_GE(agreeing, 1);
    EXPECT_LE(agreeing, 3);
    EXPECT_GE(std::stoi(multi[i].at("evaluations")), 3 * std::stoi(single[i].at("evaluations")) / 2) << i;
    double stamp = 0, spread = -1;
    spread_file >> stamp >> spread;
    EXPECT_NEAR(std::stod(multi[i].at("start_spread_m")), spread, 1e-5 * (1 + spread)) << i;
    EXPECT_GE(spread, 0.0);
  }
  // --start-fusion mean: where other ends agree with the chosen one, the estimate moves to
  // their mean, within the radius of the chosen end; where none does, it is the chosen end.
  const std::string wide = chain + "--starts 3 --start-spread 0.3,3 --start-radius 0.3 ";
  ASSERT_EQ(Run(wide + "--out " + *root_ + "/st-c.tum"), 0) << err_;
  ASSERT_EQ(Run(wide + "--start-fusion mean --out " + *root_ + "/st-m.tum"), 0) << err_;
  const auto chosen_poses = io::ReadTrajectory(*root_ + "/st-c.tum"), mean_poses = io::ReadTrajectory(*root_ + "/st-m.tum");
  ASSERT_TRUE(chosen_poses.ok() && mean_poses.ok());
  const auto mean_csv = ReadCsv(*root_ + "/st-m.errors.csv");
  ASSERT_EQ(mean_poses->size(), 3u);
  ASSERT_EQ(mean_csv.size(), 3u);
  int fused = 0;
  for (size_t i = 0; i < 3; ++i) {
    const double moved = (mean_poses->poses[i].translation() - chosen_poses->poses[i].translation()).norm();
    if (mean_csv[i].at("agreeing_starts") == "1") {
      EXPECT_EQ(moved, 0.0) << i;
    } else {
      ++fused;
      EXPECT_GT(moved, 0.0) << i;
      EXPECT_LT(moved, 0.3) << i;
    }
  }
  EXPECT_GE(fused, 1) << "no frame's starts agreed: the test would check nothing of the mean";
  // Bad values are named.
  EXPECT_NE(Run(chain + "--start-fusion mean --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("need --starts N"));
  EXPECT_NE(Run(chain + "--starts 3 --start-fusion median --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("median"));
  EXPECT_NE(Run(chain + "--start-spread 0.3,3 --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("need --starts N"));
  EXPECT_NE(Run(chain + "--start-radius 0.1 --out " + *root_ + "/x.tum"), 0);  // given, even at its default
  EXPECT_THAT(err_, HasSubstr("need --starts N"));
  EXPECT_NE(Run(chain + "--starts 3 --start-spread 0.3 --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("--start-spread: expected T,R"));
  EXPECT_NE(Run(chain + "--starts 99 --out " + *root_ + "/x.tum"), 0);
  EXPECT_THAT(err_, HasSubstr("starts must be in 1..64"));
}

TEST_F(TrainCliTest, BadLossWeightsAreRefused) {
  EXPECT_NE(Run(Train(*root_ + "/bad.pt", "--loss-rot -1")), 0);
  EXPECT_THAT(err_, HasSubstr("loss"));
  EXPECT_FALSE(fs::exists(*root_ + "/bad.pt"));
  EXPECT_NE(Run(Train(*root_ + "/bad.pt", "--stop-after 7")), 0);
  EXPECT_THAT(err_, HasSubstr("stop_after_steps must be in [0, epochs x steps_per_epoch = 6]"));
  EXPECT_FALSE(fs::exists(*root_ + "/bad.pt"));
}

}  // namespace
}  // namespace camloc
