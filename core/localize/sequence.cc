#include "core/localize/sequence.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "core/localize/learned_localizer.h"

namespace camloc::localize {

Status SequenceOptions::Check() const {
  if (workers < 1) return Status::Error("workers must be >= 1, got " + std::to_string(workers));
  if (from_previous && workers != 1)
    return Status::Error("frames that start from the previous frame's estimate run one at a time (workers = 1), got " +
                         std::to_string(workers) + " workers");
  return Status::Ok();
}

Pose GroundTruthNoiseGuess(const Pose& truth, uint64_t seed, int64_t frame, const PerturbationRange& range) {
  PoseSampler sampler(FrameSeed(seed ^ 0x5eedULL, frame));
  return sampler.Perturb(truth, range);
}

namespace {

// Forwards cancellation only: the per-iteration reports of a frame would garble the
// per-frame progress.
class CancelOnly : public Progress {
 public:
  explicit CancelOnly(const Progress* p) : p_(p) {}
  void Report(int64_t, int64_t, const std::string&) override {}
  bool Cancelled() const override { return p_ && p_->Cancelled(); }

 private:
  const Progress* p_;
};

struct Slot {
  bool done = false;
  FrameTrace trace;
  Pose initial;
  std::string failure;
};

}  // namespace

SequenceRun LocalizeSequence(const Localizer& localizer, int first, int last, const SequenceFrameLoader& load,
                             const SequenceInitialGuess& initial_of, const SequenceOptions& options,
                             Progress* progress) {
  SequenceRun run;
  if (const Status st = options.Check(); !st.ok()) {
    run.failure = st.message();
    return run;
  }
  const int n = std::max(0, last - first);
  std::vector<Slot> slots(static_cast<size_t>(n));
  CancelOnly cancel(progress);
  std::mutex mu;
  int finished = 0;
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  if (progress) progress->Report(0, n, options.label);

  const auto name_of = [&](int i) {
    return options.frame_name ? options.frame_name(i) : "frame " + std::to_string(i);
  };
  // Localizes frame first + k into slots[k]; false when the run must stop.
  const auto run_one = [&](int k, const std::optional<Pose>& previous) -> bool {
    const int i = first + k;
    Slot& slot = slots[static_cast<size_t>(k)];
    try {
      auto frame = load(i);
      if (!frame.ok()) {
        slot.failure = frame.message();
        return false;
      }
      Pose initial;
      if (previous) {
        initial = *previous;
      } else {
        auto p = initial_of(i);
        if (!p.ok()) {
          slot.failure = p.message();
          return false;
        }
        initial = *p;
      }
      const double stamp = frame->stamp_s;
      auto r = localizer.Localize(*frame, initial, &cancel);
      if (!r.ok()) {
        slot.failure = name_of(i) + ": " + r.message();
        return false;
      }
      if (r->stop_reason == StopReason::kCancelled) return false;  // an incomplete frame is dropped
      slot.initial = initial;
      slot.trace = {i, stamp, std::move(*r)};
      slot.done = true;
    } catch (const std::exception& e) {
      slot.failure = name_of(i) + ": " + e.what();
      return false;
    }
    if (progress) {
      std::lock_guard<std::mutex> lock(mu);
      progress->Report(++finished, n, options.label);
    }
    return true;
  };

  if (options.workers == 1 || n <= 1) {
    std::optional<Pose> previous;
    for (int k = 0; k < n && !cancel.Cancelled(); ++k) {
      if (!run_one(k, previous)) break;
      if (options.from_previous) previous = slots[static_cast<size_t>(k)].trace.result.world_from_camera;
    }
  } else {
    // Frames are claimed in order, so every frame before a failed one has been begun.
    const auto worker = [&] {
      while (!stop.load() && !cancel.Cancelled()) {
        const int k = next.fetch_add(1);
        if (k >= n) break;
        if (!run_one(k, std::nullopt)) stop.store(true);
      }
    };
    std::vector<std::thread> pool;
    const int workers = std::min(options.workers, n);
    for (int w = 1; w < workers; ++w) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
  }

  for (Slot& s : slots) {
    if (s.done) {
      run.initials.push_back(s.initial);
      run.done.push_back(std::move(s.trace));
    } else if (run.failure.empty() && !s.failure.empty()) {
      run.failure = std::move(s.failure);
    }
  }
  run.cancelled = progress && progress->Cancelled();
  return run;
}

}  // namespace camloc::localize
