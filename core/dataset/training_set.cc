#include "core/dataset/training_set.h"

#include <sstream>

namespace camloc::dataset {

Result<std::shared_ptr<const render::DepthRenderer>> MapCache::Get(int garage) {
  auto it = renderers_.find(garage);
  if (it != renderers_.end()) return it->second;
  auto cloud = dataset_->LoadMap(garage);
  if (!cloud.ok()) return cloud.status();
  auto map = std::make_shared<const PointCloud>(std::move(*cloud));
  auto r = std::make_shared<const render::DepthRenderer>(map);
  if (!r->index_status().ok()) return r->index_status();
  renderers_[garage] = r;
  return std::shared_ptr<const render::DepthRenderer>(r);
}

Result<KeyframeSet> LoadKeyframes(const Dataset& dataset, MapCache& maps, const std::string& setting_name,
                                  Part part) {
  const auto dash = setting_name.find('-');
  if (dash == std::string::npos)
    return Result<KeyframeSet>::Error("setting '" + setting_name +
                                      "': expected <SETTING>-<pure|mix>, e.g. SPDT-mix");
  auto setting = ParseSetting(setting_name.substr(0, dash));
  if (!setting.ok()) return setting.status();
  auto mode = ParseTrainingMode(setting_name.substr(dash + 1));
  if (!mode.ok()) return mode.status();
  auto frames = dataset.SplitFrames(*setting, *mode, part);
  if (!frames.ok()) return frames.status();

  KeyframeSet set;
  std::map<int, int> map_index;  // garage -> index in set.maps
  std::map<std::string, Sequence> sequences;
  for (const FrameRef& f : *frames) {
    auto it = sequences.find(f.sequence);
    if (it == sequences.end()) {
      auto seq = dataset.OpenSequence(f.sequence);
      if (!seq.ok()) return seq.status();
      it = sequences.emplace(f.sequence, std::move(*seq)).first;
    }
    const Sequence& seq = it->second;
    const int garage = seq.info().id.garage;
    if (!map_index.count(garage)) {
      auto r = maps.Get(garage);
      if (!r.ok()) return r.status();
      map_index[garage] = static_cast<int>(set.maps.size());
      set.maps.push_back(*r);
    }
    if (f.frame < 0 || f.frame >= seq.size())
      return Result<KeyframeSet>::Error("split frame " + std::to_string(f.frame) + " is outside " + f.sequence);
    Keyframe kf;
    kf.image_path = seq.ImagePath(f.frame);
    kf.world_from_camera = seq.world_from_camera().poses[f.frame];
    kf.camera = seq.calibration().camera;
    kf.map_index = map_index[garage];
    set.keyframes.push_back(kf);
  }
  if (set.keyframes.empty())
    return Result<KeyframeSet>::Error("setting " + setting_name + " has no " + PartName(part) + " frames in " +
                                      dataset.root());
  std::ostringstream d;
  d << setting_name << " " << PartName(part) << ": " << sequences.size() << " sequences, "
    << set.keyframes.size() << " keyframes of " << dataset.root();
  set.description = d.str();
  return set;
}

}  // namespace camloc::dataset
