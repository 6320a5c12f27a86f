// Checks shared by the point cloud targets: what ReadPointCloud promises of a cloud it
// returns (core/io/point_cloud_io.h).
#pragma once

#include <cmath>

#include "core/io/point_cloud_io.h"
#include "fuzz/fuzz_common.h"

namespace camloc::fuzz {

// A Progress that cancels after `cancel_after` reports (never when negative).
class CountingProgress : public camloc::Progress {
 public:
  explicit CountingProgress(int cancel_after) : cancel_after_(cancel_after) {}
  void Report(int64_t, int64_t, const std::string&) override { ++reports_; }
  bool Cancelled() const override { return cancel_after_ >= 0 && reports_ > cancel_after_; }

 private:
  int cancel_after_;
  int reports_ = 0;
};

inline void CheckCloud(const Result<PointCloud>& cloud, const io::PointCloudFileInfo& info,
                       const std::string& path) {
  CheckErrorMessage(cloud, path);
  if (!cloud.ok()) return;
  if (!cloud->intensity.empty() && cloud->intensity.size() != cloud->xyz.size())
    Violation("intensity and xyz sizes differ");
  for (size_t i = 0; i < cloud->xyz.size(); ++i) {
    if (!cloud->xyz[i].allFinite()) Violation("a non-finite point was returned");
    if (!cloud->intensity.empty() && !std::isfinite(cloud->intensity[i]))
      Violation("a non-finite intensity was returned");
  }
  if (info.points_in_file < cloud->xyz.size()) Violation("more points returned than the file holds");
}

inline void ReadAndCheck(const std::string& path) {
  io::PointCloudFileInfo info;
  const auto cloud = io::ReadPointCloud(path, &info);
  CheckCloud(cloud, info, path);
  // Cancelled at the first report: an error or a cloud, never a crash.
  io::PointCloudFileInfo info2;
  CountingProgress cancel(0);
  const auto cancelled = io::ReadPointCloud(path, &info2, &cancel);
  CheckCloud(cancelled, info2, path);
}

}  // namespace camloc::fuzz
