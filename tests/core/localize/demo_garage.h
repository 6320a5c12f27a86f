// A demo-size garage generated for a test into a temporary folder removed afterwards: one
// garage, one collection time, one trajectory, the forward camera, 16 frames at 320x240 with
// fx = fy = 250 (the paper camera at half resolution, the same field of view).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/dataset/dataset.h"
#include "core/dataset/generate.h"
#include "tests/testing/testing.h"

namespace camloc::testing {

class DemoGarage {
 public:
  explicit DemoGarage(uint64_t seed) : root_(MakeTempDir("camloc-demo-garage")) {
    dataset::GenerateOptions g;
    g.out_dir = root_;
    g.seed = seed;
    g.times = 1;
    g.trajectories = 1;
    g.mountings = 1;
    g.frames = 16;
    g.width = 320;
    g.height = 240;
    g.fx = g.fy = 250;
    g.garage = sim::GarageOptions::Demo();
    auto report = dataset::GenerateDataset(g);
    status_ = report.ok() ? Status::Ok() : Status::Error(report.message());
  }
  ~DemoGarage() { std::filesystem::remove_all(root_); }
  DemoGarage(const DemoGarage&) = delete;
  DemoGarage& operator=(const DemoGarage&) = delete;

  const Status& status() const { return status_; }  // of the generation
  const std::string& root() const { return root_; }
  static constexpr const char* kSequence = "G0/T0_J0_K0";

  // The generated sequence (kSequence) and the map of its garage.
  Result<dataset::Sequence> OpenSequence() const {
    auto data = dataset::Dataset::Open(root_);
    if (!data.ok()) return data.status();
    return data->OpenSequence(kSequence);
  }
  Result<PointCloud> LoadMap() const {
    auto data = dataset::Dataset::Open(root_);
    if (!data.ok()) return data.status();
    return data->LoadMap(0);
  }

 private:
  std::string root_;
  Status status_;
};

}  // namespace camloc::testing
