// The learned localizer with the bundled model (resources/models/enforcenet.pt) and then its
// two bundled refine stages (resources/models/enforcenet-refine.pt, then enforcenet-refine2.pt,
// one plain-regression iteration each), the Manhattan stage and the bundled translation stages
// (enforcenet-translate320.pt, then enforcenet-translate320-fine.pt, -finer.pt three times
// and enforcenet-translate480.pt three times, their translation alone) and the forward stage
// (enforcenet-forward640.pt, the forward part of its translation alone),
// as the GUI runs them, on a garage the
// models never saw: a demo-size one
// generated here with another seed, imaged by the paper preset's forward camera at half
// resolution (the same field of view). Seeded and bounded: 16 frames, initial guesses
// within +-0.5 m / +-5 deg per axis.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "core/dataset/dataset.h"
#include "core/eval/statistics.h"
#include "core/geometry/perturb.h"
#include "core/localize/learned_localizer.h"
#include "core/localize/manhattan.h"
#include "core/localize/pose_predictor.h"
#include "core/model/pose_net.h"
#include "tests/core/localize/demo_garage.h"
#include "tests/testing/testing.h"

namespace camloc::localize {
namespace {

// The unseen garage (generated once for the suite), a renderer of its map, and the bundled
// models by file name.
class BundledModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model::SetComputeThreads(0);
    garage_ = new camloc::testing::DemoGarage(11);  // not the bundled model's data set (seed 1)
    if (!garage_->status().ok()) return;
    auto seq = garage_->OpenSequence();
    auto map = garage_->LoadMap();
    if (!seq.ok() || !map.ok()) return;
    seq_ = new dataset::Sequence(std::move(*seq));
    renderer_ = new std::shared_ptr<const render::DepthRenderer>(
        std::make_shared<const render::DepthRenderer>(std::move(*map)));
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete seq_;
    delete garage_;
    renderer_ = nullptr;
    seq_ = nullptr;
    garage_ = nullptr;
  }
  void SetUp() override {
    ASSERT_TRUE(garage_->status().ok()) << garage_->status().message();
    ASSERT_NE(seq_, nullptr) << "the demo garage's sequence or map could not be read";
  }
  // resources/models/NAME as a predictor; nullptr (and a failure) when it cannot be read.
  static std::shared_ptr<PoseNetPredictor> Predictor(const std::string& name) {
    auto net = model::PoseNet::Load(std::string(CAMLOC_SOURCE_DIR) + "/resources/models/" + name);
    if (!net.ok()) {
      ADD_FAILURE() << net.message();
      return nullptr;
    }
    return std::make_shared<PoseNetPredictor>(std::make_shared<const model::PoseNet>(std::move(*net)));
  }

  static camloc::testing::DemoGarage* garage_;
  static dataset::Sequence* seq_;
  static std::shared_ptr<const render::DepthRenderer>* renderer_;
};
camloc::testing::DemoGarage* BundledModel::garage_ = nullptr;
dataset::Sequence* BundledModel::seq_ = nullptr;
std::shared_ptr<const render::DepthRenderer>* BundledModel::renderer_ = nullptr;

TEST_F(BundledModel, LearnedLocalizerImprovesPosesOnAnUnseenGarage) {
  const auto predictor = Predictor("enforcenet.pt"), refine_net = Predictor("enforcenet-refine.pt"),
             refine2_net = Predictor("enforcenet-refine2.pt");
  ASSERT_TRUE(predictor && refine_net && refine2_net);
  auto translate_net = model::PoseNet::Load(std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-translate320.pt");
  ASSERT_TRUE(translate_net.ok()) << translate_net.message();
  auto fine_net = model::PoseNet::Load(std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-translate320-fine.pt");
  ASSERT_TRUE(fine_net.ok()) << fine_net.message();
  auto finer_net = model::PoseNet::Load(std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-translate320-finer.pt");
  ASSERT_TRUE(finer_net.ok()) << finer_net.message();
  auto net480 = model::PoseNet::Load(std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-translate480.pt");
  ASSERT_TRUE(net480.ok()) << net480.message();
  auto net640 = model::PoseNet::Load(std::string(CAMLOC_SOURCE_DIR) + "/resources/models/enforcenet-forward640.pt");
  ASSERT_TRUE(net640.ok()) << net640.message();
  const auto& renderer = *renderer_;
  const dataset::Sequence* seq = seq_;

  const LearnedLocalizer localizer(renderer, predictor, LearnedLocalizerOptions());
  // camloc-cli localize --refine-model's stage, 1 iteration.
  const LearnedLocalizer refine(renderer, refine_net, LearnedLocalizerOptions().RefineStage(1));
  // The second refine stage (resources/models/enforcenet-refine2.pt) from the first's estimate.
  const LearnedLocalizer refine2(renderer, refine2_net, LearnedLocalizerOptions().RefineStage(1, 1, /*stage=*/1));
  // Then the Manhattan stage and the translation stage (its translation alone), as the GUI.
  const ManhattanLocalizer manhattan;
  // (averaged over the image and its mirror image, the default).
  const LearnedLocalizer translate(renderer,
                                   MakeTranslationPredictor(std::make_shared<const model::PoseNet>(std::move(*translate_net))),
                                   LearnedLocalizerOptions().TranslationStage(/*stage=*/2, /*last=*/false));
  // The fine translation stage after it (trained on guesses within +-0.12 m / +-0.2 deg).
  const LearnedLocalizer fine(renderer,
                              MakeTranslationPredictor(std::make_shared<const model::PoseNet>(std::move(*fine_net))),
                              LearnedLocalizerOptions().TranslationStage(/*stage=*/3, /*last=*/false));
  // And the finer one (guesses within +-0.06 m / +-0.1 deg), three times.
  const auto finer_predictor = MakeTranslationPredictor(std::make_shared<const model::PoseNet>(std::move(*finer_net)));
  const LearnedLocalizer finer(renderer, finer_predictor, LearnedLocalizerOptions().TranslationStage(/*stage=*/4, false));
  const LearnedLocalizer finer2(renderer, finer_predictor, LearnedLocalizerOptions().TranslationStage(5, false));
  const LearnedLocalizer finer3(renderer, finer_predictor, LearnedLocalizerOptions().TranslationStage(6, false));
  // Then the 480x360 one (the finer one fine-tuned at 480x360), three times.
  const auto predictor480 = MakeTranslationPredictor(std::make_shared<const model::PoseNet>(std::move(*net480)));
  const LearnedLocalizer at480(renderer, predictor480, LearnedLocalizerOptions().TranslationStage(7, false));
  const LearnedLocalizer at480_2(renderer, predictor480, LearnedLocalizerOptions().TranslationStage(8, false));
  const LearnedLocalizer at480_3(renderer, predictor480, LearnedLocalizerOptions().TranslationStage(9, false));
  // Then the forward stage (the 480x360 one fine-tuned at 640x480), once.
  const LearnedLocalizer forward(renderer,
                                 MakeTranslationPredictor(std::make_shared<const model::PoseNet>(std::move(*net640))),
                                 LearnedLocalizerOptions().ForwardStage(10));

  const Trajectory& gt = seq->world_from_camera();
  // Each stage from the estimate of the one before; errors [0] of the guess, [k] after stage k.
  const Localizer* stages[] = {&localizer, &refine, &refine2, &manhattan, &translate, &fine,
                               &finer,     &finer2, &finer3,  &at480,     &at480_2,   &at480_3, &forward};
  constexpr int kStages = 13;
  std::vector<double> trans[kStages + 1], rot[kStages + 1];
  for (int i = 0; i < seq->size(); ++i) {
    auto image = seq->LoadImage(i);
    ASSERT_TRUE(image.ok()) << image.message();
    const Pose truth = gt.poses[i];
    PoseSampler sampler(FrameSeed(5, i));
    Pose pose = sampler.Perturb(truth, PerturbationRange::Paper());
    const Frame frame{*image, seq->calibration().camera, i, gt.stamps[i]};
    for (int k = 0; k <= kStages; ++k) {
      if (k > 0) {
        auto r = stages[k - 1]->Localize(frame, pose);
        ASSERT_TRUE(r.ok()) << "stage " << k << ": " << r.message();
        ASSERT_TRUE(r->world_from_camera.IsFinite());
        pose = r->world_from_camera;
      }
      double t, deg;
      PoseStep(truth, pose, &t, &deg);
      trans[k].push_back(t);
      rot[k].push_back(deg);
    }
  }
  using eval::Median;
  const double mt0 = Median(trans[0]), mr0 = Median(rot[0]), mt1 = Median(trans[1]), mr1 = Median(rot[1]);
  const double mt2 = Median(trans[2]), mr2 = Median(rot[2]), mt3 = Median(trans[3]), mr3 = Median(rot[3]);
  const double mt4 = Median(trans[4]), mr4 = Median(rot[4]), mt5 = Median(trans[5]), mr5 = Median(rot[5]);
  const double mt6 = Median(trans[6]), mr6 = Median(rot[6]), mt7 = Median(trans[7]), mr7 = Median(rot[7]);
  const double mt9 = Median(trans[9]), mr9 = Median(rot[9]);  // after the finer stage's third pass
  const double mt12 = Median(trans[12]), mr12 = Median(rot[12]);  // after the 480x360 stage's third
  const double mt13 = Median(trans[13]), mr13 = Median(rot[13]);  // after the forward stage
  std::printf("bundled model, unseen demo-size garage, %zu frames: median E_trans %.3f m -> %.3f m, E_rot %.2f -> %.2f deg; "
              "refined %.3f m, %.2f deg; second refine stage %.3f m, %.2f deg; Manhattan stage %.3f m, %.2f deg; "
              "translation stage %.3f m, %.2f deg; fine translation stage %.3f m, %.2f deg; finer %.3f m, %.2f deg; "
              "finer three times %.3f m, %.2f deg; 480x360 three times %.3f m, %.2f deg; forward %.3f m, %.2f deg\n",
              trans[0].size(), mt0, mt1, mr0, mr1, mt2, mr2, mt3, mr3, mt4, mr4, mt5, mr5, mt6, mr6, mt7, mr7, mt9, mr9,
              mt12, mr12, mt13, mr13);
  RecordProperty("median_trans_before_m", std::to_string(mt0));
  RecordProperty("median_trans_after_m", std::to_string(mt1));
  RecordProperty("median_rot_before_deg", std::to_string(mr0));
  RecordProperty("median_rot_after_deg", std::to_string(mr1));
  RecordProperty("median_trans_refined_m", std::to_string(mt2));
  RecordProperty("median_rot_refined_deg", std::to_string(mr2));
  RecordProperty("median_trans_refined2_m", std::to_string(mt3));
  RecordProperty("median_rot_refined2_deg", std::to_string(mr3));
  // On the paper garages' test frames (README) the bundled model cuts the rotation error to
  // about a quarter and the translation error by a fifth. On this garage, over perturbation
  // seeds 1-5 (changed here by hand): rotation 0.35-0.50x, translation 0.75-0.91x. So: the
  // rotation error must fall to below 0.6x, and the translation error must fall (the model
  // does not reach the paper's cm-level translation; see the README).
  EXPECT_LT(mr1, 0.60 * mr0);
  EXPECT_LT(mt1, 1.00 * mt0);
  // The refine stage (trained for translation) after it, over the same seeds 1-5:
  // translation 0.81-0.96x of the first stage's (0.82-0.955x on an earlier build machine),
  // rotation 0.95-1.07x. So: translation must fall below 0.97x, and rotation must not grow
  // by more than 15 %.
  EXPECT_LT(mt2, 0.97 * mt1);
  EXPECT_LT(mr2, 1.15 * mr1);
  // The second refine stage (trained on guesses within +-0.25 m / +-1 deg, half of them along
  // the parallax-only direction) helps on the paper garages (README: over three perturbation
  // seeds, SPDT-mix and DPDT mean 0.246 -> 0.199 m and 0.253 -> 0.202 m, rotation to
  // 1.00 / 0.94 deg), less here: over seeds 1-5 translation 0.86-1.14x of the first refine
  // stage's, rotation 0.76-1.01x. So this guards against it breaking: translation must stay
  // below 1.20x, rotation below 1.08x.
  EXPECT_LT(mt3, 1.20 * mt2);
  EXPECT_LT(mr3, 1.08 * mr2);
  // The Manhattan stage turns and does not move: over seeds 1-5 rotation 0.33-0.58x of the
  // second refine stage's (0.49-0.63x over seeds 5, 1, 2, 3 with segments weighted by their
  // length alone; it may turn 1.5 deg at most, and this garage's guesses are still 1.6-2.3
  // deg off). So: below 0.70x, translation exactly the same.
  EXPECT_LT(mr4, 0.70 * mr3);
  EXPECT_DOUBLE_EQ(mt4, mt3);
  // The translation stage moves and does not turn: over seeds 1-5 translation 0.78-0.89x
  // of its input (the 320x240 stage, averaged over the mirror image; the former 160x120
  // stage, enforcenet-translate.pt: 0.74-0.91x, 0.72-0.94x after the Manhattan stage with
  // segments weighted by their length alone, 0.87-0.96x over seeds 5, 1, 2, 3 without the
  // mirror). So: translation below 0.97x, rotation exactly the same.
  EXPECT_LT(mt5, 0.97 * mt4);
  EXPECT_DOUBLE_EQ(mr5, mr4);
  // The fine translation stage after it: over seeds 1-5 translation 0.89-0.99x of the
  // 320x240 stage's (0.99x with this test's seed 5; on the paper garages it takes the
  // three-seed medians from 0.084 to 0.073 m and 0.141 to 0.127 m: README). So this guards
  // against it breaking: translation below 1.02x, rotation exactly the same.
  EXPECT_LT(mt6, 1.02 * mt5);
  EXPECT_DOUBLE_EQ(mr6, mr5);
  // The finer translation stage after that: over seeds 1-5 translation 0.94-0.98x of the
  // fine stage's (0.98x with seed 5; 0.86-0.98x with the finer file of eight garages). So:
  // translation must fall, rotation exactly the same.
  EXPECT_LT(mt7, 1.00 * mt6);
  EXPECT_DOUBLE_EQ(mr7, mr6);
  // The finer stage twice more (the default chain's): on the paper garages it takes the
  // three-seed medians from 0.063 to 0.059 m and 0.086 to 0.074 m (README); here, where the
  // estimates are still about 0.25 m off (far outside the +-0.06 m it was trained on), over
  // seeds 1-5 translation 0.93-1.03x of one pass's (0.99x with seed 5). So this guards
  // against it breaking: translation below 1.06x, rotation exactly the same.
  EXPECT_LT(mt9, 1.06 * mt7);
  EXPECT_DOUBLE_EQ(mr9, mr7);
  // The 480x360 stage three times after it (the default chain's; on the paper garages the
  // three-seed medians 0.059 -> 0.047 m and 0.074 -> 0.069 m: README): over seeds 1-5
  // translation 0.80-1.09x of the finer stage's three passes (0.89x with seed 5; these
  // estimates are still about 0.25 m off, far outside its training guesses). So this guards
  // against it breaking: translation below 1.12x, rotation exactly the same.
  EXPECT_LT(mt12, 1.12 * mt9);
  EXPECT_DOUBLE_EQ(mr12, mr9);
  // The forward stage after it (the default chain's last; on the paper garages the
  // three-seed medians 0.042 -> 0.038 m and 0.057 -> 0.053 m: README): over seeds 1-5
  // translation 0.94-1.05x of the 480x360 stage's (1.05x with seed 5; the estimates here
  // are about 0.1 m off). So this guards against it breaking: translation below 1.10x,
  // rotation exactly the same (it moves the camera along its optical axis alone).
  EXPECT_LT(mt13, 1.10 * mt12);
  EXPECT_DOUBLE_EQ(mr13, mr12);
}

// The bundled wide first stage (resources/models/enforcenet-wide.pt, trained on guesses
// within +-2 m / +-10 deg) followed by the two bundled refine stages, as the README's
// far-guess chain runs them, against the bundled first stage alone and against the bundled
// first stage run after the wide one, from guesses within +-2 m / +-10 deg per axis on the
// same unseen garage: 16 frames, three perturbation seeds, pooled.
TEST_F(BundledModel, WideStageBringsFarGuessesIn) {
  const auto wide_net = Predictor("enforcenet-wide.pt"), first = Predictor("enforcenet.pt");
  const auto refine = Predictor("enforcenet-refine.pt"), refine2 = Predictor("enforcenet-refine2.pt");
  ASSERT_TRUE(wide_net && first && refine && refine2);
  const auto& renderer = *renderer_;
  const dataset::Sequence* seq = seq_;
  // The far-guess chain's learned stages (docs/accuracy.md, "A first stage for far guesses"):
  // camloc-cli localize --model enforcenet-wide.pt --candidates 1 --refine-model
  // enforcenet-refine.pt --refine-model enforcenet-refine2.pt --refine-iterations 3 3.
  LearnedLocalizerOptions wide_options;
  wide_options.num_candidates = 1;
  const LearnedLocalizer wide(renderer, wide_net, wide_options);
  const LearnedLocalizer refine1(renderer, refine, wide_options.RefineStage(3, 1, /*stage=*/0, /*last=*/false));
  const LearnedLocalizer refine2_stage(renderer, refine2, wide_options.RefineStage(3, 1, /*stage=*/1));
  // Against: the first stage alone, and the first stage as it was handed the wide stage's
  // estimate before (--refine-model enforcenet.pt --refine-iterations 3 --refine-candidates 4).
  const LearnedLocalizer alone(renderer, first, LearnedLocalizerOptions());
  const LearnedLocalizer first_after_wide(renderer, first, LearnedLocalizerOptions().RefineStage(3, 4, /*stage=*/0));

  const Trajectory& gt = seq->world_from_camera();
  std::vector<double> guess_m, alone_m, wide_m, first_m, chain_m, guess_deg, chain_deg;
  for (const uint64_t seed : {5, 6, 7}) {
    for (int i = 0; i < seq->size(); ++i) {
      auto image = seq->LoadImage(i);
      ASSERT_TRUE(image.ok()) << image.message();
      const Pose truth = gt.poses[i];
      PoseSampler sampler(FrameSeed(seed, i));
      const Pose guess = sampler.Perturb(truth, PerturbationRange::Symmetric(2.0, 10.0));
      const Frame frame{*image, seq->calibration().camera, i, gt.stamps[i]};
      auto a = alone.Localize(frame, guess);
      ASSERT_TRUE(a.ok()) << a.message();
      auto w = wide.Localize(frame, guess);
      ASSERT_TRUE(w.ok()) << w.message();
      auto f = first_after_wide.Localize(frame, w->world_from_camera);
      ASSERT_TRUE(f.ok()) << f.message();
      auto r = refine1.Localize(frame, w->world_from_camera);
      ASSERT_TRUE(r.ok()) << r.message();
      auto c = refine2_stage.Localize(frame, r->world_from_camera);
      ASSERT_TRUE(c.ok()) << c.message();
      double t, deg;
      PoseStep(truth, guess, &t, &deg);
      guess_m.push_back(t);
      guess_deg.push_back(deg);
      PoseStep(truth, a->world_from_camera, &t, &deg);
      alone_m.push_back(t);
      PoseStep(truth, w->world_from_camera, &t, &deg);
      wide_m.push_back(t);
      PoseStep(truth, f->world_from_camera, &t, &deg);
      first_m.push_back(t);
      PoseStep(truth, c->world_from_camera, &t, &deg);
      chain_m.push_back(t);
      chain_deg.push_back(deg);
    }
  }
  using eval::Median;
  const double g = Median(guess_m), a = Median(alone_m), w = Median(wide_m), f = Median(first_m),
               c = Median(chain_m);
  std::printf("from +-2 m / +-10 deg, %zu guesses: median E_trans %.3f m; first stage alone %.3f m; wide stage %.3f m, "
              "then the first stage %.3f m, or the two refine stages %.3f m (E_rot %.2f -> %.2f deg)\n",
              guess_m.size(), g, a, w, f, c, Median(guess_deg), Median(chain_deg));
  // On the paper garages the far-guess chain takes SPDT-mix from 0.998 to 0.322 m mean.
  // Here, over seeds 5-7, 1-3 and 8-10 (changed by hand): the wide stage 0.56-0.62x of the
  // guesses' median; the refine stages after it 0.20-0.29x of the first stage alone and
  // 0.30-0.38x of the first stage after the wide one (which hardly moves it: 1.03-1.15x of
  // the wide stage's); rotation 0.15-0.21x of the guesses'. So: below 0.80x, 0.45x, 0.55x,
  // 0.35x.
  EXPECT_LT(w, 0.80 * g);
  EXPECT_LT(c, 0.45 * a);
  EXPECT_LT(c, 0.55 * f);
  EXPECT_LT(Median(chain_deg), 0.35 * Median(guess_deg));
}

}  // namespace
}  // namespace camloc::localize
