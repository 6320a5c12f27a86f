// Localizing the frames of a sequence: one after the other, or several at once.
//
// With `workers` > 1 frames are localized concurrently, each on one thread. The localizer
// must then have been built for one thread (LearnedLocalizerOptions::threads = 1 and its
// render threads 1, NmiLocalizerOptions::render.threads = 1, and LibTorch set to one
// thread by model::SetComputeThreads(1)): each frame is then computed exactly as with one
// thread in all, so the results do not depend on how many frames run at once, nor on the
// machine's core count. Within-frame threading (LibTorch's and the renderer's) sums in an
// order that depends on the thread count, and the stages amplify those float differences
// to centimetres (docs/accuracy.md, "How far the figures move between runs").
//
// Frames whose initial guess is the previous frame's estimate depend on each other and
// run one at a time.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/geometry/perturb.h"
#include "core/geometry/pose.h"
#include "core/localize/localizer.h"
#include "core/localize/trace_io.h"

namespace camloc::localize {

struct SequenceOptions {
  int workers = 1;             // frames localized at once (>= 1)
  bool from_previous = false;  // a frame starts from the estimate of the one before: workers must be 1
  std::string label = "localize";  // what the progress reports say
  // Names frame i in the message of a failed localization ("frame i" when not set); the
  // loader's and the initial guess's messages are kept as they are.
  std::function<std::string(int)> frame_name;
  Status Check() const;
};

// The gt-noise initial guess of frame `frame`: its ground truth perturbed within `range`
// (core/geometry/perturb.h), seeded by `seed` and the frame index alone. So a sub-range of
// frames draws the same guesses as the whole sequence, frames localized at once draw the
// same as one at a time, and the GUI draws what camloc-cli localize --init gt-noise draws
// for the same --seed.
Pose GroundTruthNoiseGuess(const Pose& truth, uint64_t seed, int64_t frame, const PerturbationRange& range);

// Frame i of the sequence (image, camera, index, stamp); errors name the file.
using SequenceFrameLoader = std::function<Result<Frame>(int)>;
// The initial guess of frame i (with from_previous: of the first frame only).
using SequenceInitialGuess = std::function<Result<Pose>(int)>;

struct SequenceRun {
  std::vector<FrameTrace> done;  // every frame localized, in frame order
  std::vector<Pose> initials;    // the guess each of them started from
  std::string failure;           // the failure of the first frame (in frame order) that failed; empty if none
  bool cancelled = false;        // the progress asked to stop
};

// Localizes frames [first, last). After a failure or a cancel no further frame is begun;
// the frames already done are kept (with several workers, frames after the failed one may
// be among them). A frame interrupted by a cancel is dropped. `progress` gets one report a
// frame ("label", frames done, frames in all), from whichever thread finished it.
SequenceRun LocalizeSequence(const Localizer& localizer, int first, int last, const SequenceFrameLoader& load,
                             const SequenceInitialGuess& initial_of, const SequenceOptions& options,
                             Progress* progress = nullptr);

}  // namespace camloc::localize
