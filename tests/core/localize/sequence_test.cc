#include "core/localize/sequence.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "tests/testing/testing.h"

namespace camloc::localize {
namespace {

using camloc::testing::PoseNear;
using ::testing::HasSubstr;

Pose At(double x) { return Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, 0, 0)); }

// Moves the guess by the frame index (in y), after a short wait; counts how many frames are
// under way at once. Fails, throws or cancels on the frame it is told to.
class IndexShift : public Localizer {
 public:
  int fail_at = -1, throw_at = -1;
  std::chrono::milliseconds wait{5};
  mutable std::atomic<int> in_flight{0}, most_in_flight{0}, calls{0};

  Result<LocalizationResult> Localize(const Frame& frame, const Pose& initial, Progress* progress) const override {
    ++calls;
    const int now = ++in_flight;
    for (int seen = most_in_flight.load(); now > seen && !most_in_flight.compare_exchange_weak(seen, now);) {
    }
    std::this_thread::sleep_for(wait);
    --in_flight;
    if (frame.index == fail_at) return Result<LocalizationResult>::Error("rendering failed");
    if (frame.index == throw_at) throw std::runtime_error("out of memory");
    LocalizationResult r;
    r.method = "shift";
    r.initial = initial;
    if (progress && progress->Cancelled()) {
      r.stop_reason = StopReason::kCancelled;
      return r;
    }
    r.world_from_camera = initial * Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, frame.index, 0));
    r.value = -static_cast<double>(frame.index);
    return r;
  }
  std::string name() const override { return "shift"; }
};

SequenceFrameLoader Loader(int bad = -1) {
  return [bad](int i) -> Result<Frame> {
    if (i == bad) return Result<Frame>::Error("images/" + std::to_string(i) + ".png: cannot be read");
    Frame f;
    f.index = i;
    f.stamp_s = 0.1 * i;
    return f;
  };
}
Result<Pose> Guess(int i) { return At(i); }

// Records the reports; cancels after `cancel_after` of them (< 0: never).
class Recorder : public Progress {
 public:
  explicit Recorder(int cancel_after = -1) : cancel_after_(cancel_after) {}
  void Report(int64_t done, int64_t total, const std::string& what) override {
    std::lock_guard<std::mutex> lock(mu_);
    reports.push_back(done);
    last_total = total;
    last_what = what;
  }
  bool Cancelled() const override {
    std::lock_guard<std::mutex> lock(mu_);
    return cancel_after_ >= 0 && static_cast<int>(reports.size()) > cancel_after_;
  }
  std::vector<int64_t> reports;
  int64_t last_total = -1;
  std::string last_what;

 private:
  int cancel_after_;
  mutable std::mutex mu_;
};

TEST(LocalizeSequence, SeveralWorkersGiveWhatOneGivesInFrameOrder) {
  IndexShift loc;
  SequenceOptions one;
  one.label = "localize shift";
  Recorder p1;
  const SequenceRun a = LocalizeSequence(loc, 2, 12, Loader(), Guess, one, &p1);
  EXPECT_EQ(loc.most_in_flight.load(), 1);
  IndexShift loc3;
  SequenceOptions three = one;
  three.workers = 3;
  Recorder p3;
  const SequenceRun b = LocalizeSequence(loc3, 2, 12, Loader(), Guess, three, &p3);
  EXPECT_GE(loc3.most_in_flight.load(), 2);  // frames did run at once
  EXPECT_LE(loc3.most_in_flight.load(), 3);
  ASSERT_TRUE(a.failure.empty() && b.failure.empty()) << a.failure << b.failure;
  ASSERT_EQ(a.done.size(), 10u);
  ASSERT_EQ(b.done.size(), 10u);
  ASSERT_EQ(b.initials.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(b.done[k].frame, 2 + k);
    EXPECT_DOUBLE_EQ(b.done[k].stamp_s, 0.1 * (2 + k));
    EXPECT_THAT(b.initials[k], PoseNear(At(2 + k), 1e-9, 1e-12));
    EXPECT_THAT(b.done[k].result.world_from_camera, PoseNear(a.done[k].result.world_from_camera, 1e-9, 1e-12));
    EXPECT_THAT(b.done[k].result.world_from_camera,
                PoseNear(Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(2 + k, 2 + k, 0)), 1e-9, 1e-12));
  }
  EXPECT_FALSE(a.cancelled || b.cancelled);
  // One report before the first frame and one a frame, the last of them "all done".
  for (const Recorder* p : {&p1, &p3}) {
    ASSERT_EQ(p->reports.size(), 11u);
    EXPECT_EQ(p->reports.front(), 0);
    EXPECT_EQ(p->reports.back(), 10);
    EXPECT_EQ(p->last_total, 10);
    EXPECT_EQ(p->last_what, "localize shift");
  }
}

TEST(LocalizeSequence, FromThePreviousEstimateChainsTheFrames) {
  IndexShift loc;
  SequenceOptions o;
  o.from_previous = true;
  const SequenceRun r = LocalizeSequence(loc, 0, 4, Loader(), Guess, o);
  ASSERT_EQ(r.done.size(), 4u);
  EXPECT_THAT(r.initials[0], PoseNear(At(0), 1e-9, 1e-12));  // the first frame from its guess
  double y = 0;
  for (int k = 1; k < 4; ++k) {
    EXPECT_THAT(r.initials[k], PoseNear(r.done[k - 1].result.world_from_camera, 1e-9, 1e-12)) << k;
    y += k;
  }
  EXPECT_THAT(r.done[3].result.world_from_camera,
              PoseNear(Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, y, 0)), 1e-9, 1e-12));
}

TEST(LocalizeSequence, BadOptionsAreRefused) {
  IndexShift loc;
  SequenceOptions o;
  o.workers = 0;
  EXPECT_THAT(LocalizeSequence(loc, 0, 4, Loader(), Guess, o).failure, HasSubstr("workers must be >= 1"));
  o.workers = 2;
  o.from_previous = true;
  const SequenceRun r = LocalizeSequence(loc, 0, 4, Loader(), Guess, o);
  EXPECT_THAT(r.failure, HasSubstr("one at a time"));
  EXPECT_TRUE(r.done.empty());
  EXPECT_EQ(loc.calls.load(), 0);
}

TEST(LocalizeSequence, AFailureStopsTheRunAndKeepsWhatIsDone) {
  for (int workers : {1, 3}) {
    IndexShift loc;
    loc.fail_at = 5;
    SequenceOptions o;
    o.workers = workers;
    o.frame_name = [](int i) { return "images/" + std::to_string(i) + ".png"; };
    const SequenceRun r = LocalizeSequence(loc, 0, 40, Loader(), Guess, o);
    EXPECT_EQ(r.failure, "images/5.png: rendering failed") << workers;
    // Every frame before the failed one is done; no frame is begun after it is known.
    ASSERT_GE(r.done.size(), 5u) << workers;
    for (int k = 0; k < 5; ++k) EXPECT_EQ(r.done[k].frame, k);
    for (const auto& f : r.done) EXPECT_NE(f.frame, 5);
    EXPECT_LE(loc.calls.load(), 6 + 2 * (workers - 1)) << workers;
    if (workers == 1) EXPECT_EQ(r.done.size(), 5u);
  }
}

TEST(LocalizeSequence, LoaderFailuresAndExceptionsAreReportedNotThrown) {
  for (int workers : {1, 2}) {
    IndexShift loc;
    SequenceOptions o;
    o.workers = workers;
    SequenceRun r = LocalizeSequence(loc, 0, 6, Loader(/*bad=*/3), Guess, o);
    EXPECT_EQ(r.failure, "images/3.png: cannot be read") << workers;  // the loader's message as it is
    EXPECT_GE(r.done.size(), 3u);

    loc.throw_at = 2;
    r = LocalizeSequence(loc, 0, 6, Loader(), Guess, o);
    EXPECT_EQ(r.failure, "frame 2: out of memory") << workers;

    const auto no_guess = [](int i) -> Result<Pose> {
      if (i == 1) return Result<Pose>::Error("est.tum: no pose for frame 1");
      return At(i);
    };
    r = LocalizeSequence(loc, 0, 2, Loader(), no_guess, o);
    EXPECT_EQ(r.failure, "est.tum: no pose for frame 1") << workers;
  }
}

TEST(LocalizeSequence, ACancelStopsBeginningFramesAndDropsTheInterruptedOnes) {
  for (int workers : {1, 2}) {
    IndexShift loc;
    SequenceOptions o;
    o.workers = workers;
    Recorder p(/*cancel_after=*/3);  // cancels once the first report and three frames' are in
    const SequenceRun r = LocalizeSequence(loc, 0, 50, Loader(), Guess, o, &p);
    EXPECT_TRUE(r.cancelled);
    EXPECT_TRUE(r.failure.empty());
    // The three that reported, and at most one more a further worker had under way.
    EXPECT_GE(r.done.size(), 3u) << workers;
    EXPECT_LE(r.done.size(), 3u + workers - 1) << workers;
    EXPECT_LE(loc.calls.load(), 3 + 2 * workers) << workers;
    for (size_t k = 1; k < r.done.size(); ++k) EXPECT_LT(r.done[k - 1].frame, r.done[k].frame);
  }
}

TEST(LocalizeSequence, AnEmptyRangeDoesNothing) {
  IndexShift loc;
  SequenceOptions o;
  o.workers = 4;
  Recorder p;
  const SequenceRun r = LocalizeSequence(loc, 3, 3, Loader(), Guess, o, &p);
  EXPECT_TRUE(r.done.empty());
  EXPECT_TRUE(r.failure.empty());
  EXPECT_EQ(loc.calls.load(), 0);
  ASSERT_EQ(p.reports.size(), 1u);
  EXPECT_EQ(p.last_total, 0);
}

TEST(GroundTruthNoiseGuess, SeededByTheFrameAloneAndWithinTheRange) {
  const Pose truth = Pose::FromRollPitchYaw(0.1, -0.2, 1.3, Eigen::Vector3d(4, -2, 1.5));
  const PerturbationRange range = PerturbationRange::Symmetric(0.5, 5.0);
  // The same seed and frame: the same guess, however many others were drawn before.
  const Pose a = GroundTruthNoiseGuess(truth, 7, 12, range);
  for (int f = 0; f < 12; ++f) GroundTruthNoiseGuess(truth, 7, f, range);
  EXPECT_THAT(GroundTruthNoiseGuess(truth, 7, 12, range), PoseNear(a, 1e-6, 1e-12));
  // Other frames and other seeds draw other guesses, all within the range of the truth.
  double moved_sum = 0;
  for (int f = 0; f < 50; ++f)
    for (uint64_t seed : {7u, 8u}) {
      const Pose g = GroundTruthNoiseGuess(truth, seed, f, range);
      if (f != 12 || seed != 7) EXPECT_GT((g.translation() - a.translation()).norm(), 1e-9) << f << " " << seed;
      const Pose delta = truth.Inverse() * g;  // the guess in the truth's frame
      EXPECT_LE(delta.translation().cwiseAbs().maxCoeff(), 0.5 + 1e-12);
      const Eigen::Vector3d rpy = RollPitchYawFromQuaternion(delta.rotation()) * (180.0 / M_PI);
      EXPECT_LE(rpy.cwiseAbs().maxCoeff(), 5.0 + 1e-9);
      moved_sum += delta.translation().norm();
    }
  EXPECT_GT(moved_sum / 100, 0.2);  // not all at the truth
  // No range: the truth itself.
  EXPECT_THAT(GroundTruthNoiseGuess(truth, 7, 3, PerturbationRange::Symmetric(0, 0)), PoseNear(truth, 1e-6, 1e-12));
}

}  // namespace
}  // namespace camloc::localize
