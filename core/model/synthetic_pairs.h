// Synthetic training pairs whose label is a known function of the images: a scene of
// rectangles at several depths; the colour image shows the same rectangles shifted by
// (sx, sy) pixels, and the label is dP = (t = kTransPerPixel * (sx, sy, 0),
// r = kRotPerPixel * (sy, -sx, 0)). For tests, benchmarks and a quick self-check of
// training; not a model of any real camera.
#pragma once

#include <cstdint>
#include <vector>

#include "core/model/pair_source.h"

namespace camloc::model {

struct SyntheticPairOptions {
  int width = 160;
  int height = 120;
  double max_shift_px = 4.0;       // |sx|, |sy| <= this
  double trans_per_pixel_m = 0.05;  // label translation per pixel of shift
  double rot_per_pixel_rad = 0.01;  // label rotation per pixel of shift
  double missing_fraction = 0.3;    // share of depth pixels set to "no return"
};

// `count` pairs drawn from `seed` (each with its own scene and shift).
std::vector<TrainingPair> MakeSyntheticPairs(int count, uint64_t seed,
                                             const SyntheticPairOptions& options = {});

}  // namespace camloc::model
