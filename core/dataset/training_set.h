// The keyframes and garage maps of one part of an evaluation setting, ready for a
// PairSampler: maps are loaded and indexed once per garage and shared by the parts.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/dataset/dataset.h"
#include "core/dataset/pair_sampler.h"

namespace camloc::dataset {

class MapCache {
 public:
  explicit MapCache(const Dataset* dataset) : dataset_(dataset) {}
  // The renderer of garage g (loads and indexes its map on first use).
  Result<std::shared_ptr<const render::DepthRenderer>> Get(int garage);

 private:
  const Dataset* dataset_;
  std::map<int, std::shared_ptr<const render::DepthRenderer>> renderers_;
};

struct KeyframeSet {
  std::vector<Keyframe> keyframes;
  std::vector<std::shared_ptr<const render::DepthRenderer>> maps;  // by Keyframe::map_index
  std::string description;  // "SPDT-mix train: 12 sequences, 720 keyframes"
};

// `setting_name` is "<SETTING>-<mode>", e.g. "SPDT-mix", "SPST-pure".
Result<KeyframeSet> LoadKeyframes(const Dataset& dataset, MapCache& maps, const std::string& setting_name,
                                  Part part);

}  // namespace camloc::dataset
