// camloc-bench-load: how long loading a large binary PCD map takes and how much memory it
// costs, and whether a cancel stops it quickly.
//
//   camloc-bench-load [--points N] [--path FILE] [--keep] [--max-ratio R]
//
// Writes N points (default 50 M; x y z intensity float32, 16 B a point) to FILE (default
// /tmp/camloc-bench-load.pcd) without holding them in memory, loads it with
// io::ReadPointCloud while reporting progress, and prints the load time and the peak memory
// the load added (getrusage ru_maxrss after minus before) as a ratio of the points' own
// 16 B. Then loads it again and cancels at 50 %: the load must fail with "cancelled"
// quickly. Exits 1 when the values read back are wrong, the ratio exceeds R (default 1.5)
// or the cancel does not work.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/base/timer.h"
#include "core/io/point_cloud_io.h"

namespace {

using camloc::Timer;

// The generated point i: a deterministic scatter in a 200 m x 200 m x 10 m box.
void PointOf(uint64_t i, float out[4]) {
  uint64_t h = i * 0x9E3779B97F4A7C15ull;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  out[0] = static_cast<float>(h & 0xFFFF) * (200.0f / 65535.0f) - 100.0f;
  out[1] = static_cast<float>((h >> 16) & 0xFFFF) * (200.0f / 65535.0f) - 100.0f;
  out[2] = static_cast<float>((h >> 32) & 0xFFFF) * (10.0f / 65535.0f);
  out[3] = static_cast<float>((h >> 48) & 0xFF) / 255.0f;
}

bool WriteMap(const std::string& path, uint64_t n) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
       "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " << n << "\nHEIGHT 1\n"
       "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  std::vector<float> chunk;
  constexpr uint64_t kChunk = 1 << 16;  // points a write
  for (uint64_t i = 0; i < n; i += kChunk) {
    const uint64_t m = std::min(kChunk, n - i);
    chunk.resize(4 * m);
    for (uint64_t k = 0; k < m; ++k) PointOf(i + k, &chunk[4 * k]);
    f.write(reinterpret_cast<const char*>(chunk.data()), static_cast<std::streamsize>(chunk.size() * 4));
  }
  f.close();
  return static_cast<bool>(f);
}

double MaxRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: kilobytes
}

// Prints every 10 % and can cancel once `cancel_at` (a fraction) is reached.
class BenchProgress : public camloc::Progress {
 public:
  explicit BenchProgress(double cancel_at) : cancel_at_(cancel_at) {}
  void Report(int64_t done, int64_t total, const std::string&) override {
    ++reports_;
    if (total <= 0) return;
    const double f = static_cast<double>(done) / static_cast<double>(total);
    if (cancel_at_ < 1 && f >= cancel_at_ && !cancelled_) {
      cancelled_ = true;
      since_cancel_.Restart();
      cancel_fraction_ = f;
    }
    const int decile = static_cast<int>(f * 10);
    if (cancel_at_ >= 1 && decile > last_decile_) {
      last_decile_ = decile;
      std::printf("  %3d %%  %lld / %lld points  %.2f s\n", decile * 10, static_cast<long long>(done),
                  static_cast<long long>(total), timer_.Seconds());
      std::fflush(stdout);
    }
  }
  bool Cancelled() const override { return cancelled_; }
  int reports() const { return reports_; }
  double seconds_since_cancel() const { return since_cancel_.Seconds(); }
  double cancel_fraction() const { return cancel_fraction_; }

 private:
  double cancel_at_;
  bool cancelled_ = false;
  int reports_ = 0;
  int last_decile_ = 0;
  double cancel_fraction_ = 0;
  Timer timer_, since_cancel_;
};

int Usage() {
  std::fprintf(stderr, "usage: camloc-bench-load [--points N] [--path FILE] [--keep] [--max-ratio R]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  uint64_t n = 50'000'000;
  std::string path = "/tmp/camloc-bench-load.pcd";
  bool keep = false;
  double max_ratio = 1.5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--points" && i + 1 < argc) {
      n = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--path" && i + 1 < argc) {
      path = argv[++i];
    } else if (a == "--max-ratio" && i + 1 < argc) {
      max_ratio = std::atof(argv[++i]);
    } else if (a == "--keep") {
      keep = true;
    } else {
      return Usage();
    }
  }
  if (n == 0) return Usage();
  int failures = 0;
  auto check = [&](bool ok, const std::string& what) {
    std::printf("%s %s\n", ok ? "PASS" : "FAIL", what.c_str());
    if (!ok) ++failures;
  };

  Timer t_write;
  if (!WriteMap(path, n)) {
    std::fprintf(stderr, "camloc-bench-load: cannot write %s\n", path.c_str());
    return 1;
  }
  const double file_mib = std::filesystem::file_size(path) / (1024.0 * 1024.0);
  const double points_mib = 16.0 * static_cast<double>(n) / (1024.0 * 1024.0);
  std::printf("wrote %s: %llu points, %.1f MiB, in %.2f s\n", path.c_str(), static_cast<unsigned long long>(n),
              file_mib, t_write.Seconds());

  const double rss_before = MaxRssMiB();
  double load_s = 0, rss_after = 0;
  {
    BenchProgress progress(2.0);
    camloc::io::PointCloudFileInfo info;
    Timer t_load;
    auto cloud = camloc::io::ReadPointCloud(path, &info, &progress);
    load_s = t_load.Seconds();
    rss_after = MaxRssMiB();
    check(cloud.ok(), "load: " + (cloud.ok() ? std::string("ok") : cloud.message()));
    if (cloud.ok()) {
      check(cloud->size() == n && cloud->intensity.size() == n,
            "load: " + std::to_string(cloud->size()) + " points with intensity, expected " + std::to_string(n));
      bool same = cloud->size() == n;
      for (uint64_t i = 0; same && i < n; i += std::max<uint64_t>(1, n / 1000)) {
        float p[4];
        PointOf(i, p);
        same = cloud->xyz[i].x() == p[0] && cloud->xyz[i].y() == p[1] && cloud->xyz[i].z() == p[2] &&
               cloud->intensity[i] == p[3];
      }
      check(same, "load: values read back equal the values written (1000 samples)");
      check(progress.reports() >= 2, "load: progress reported " + std::to_string(progress.reports()) + " times");
    }
  }
  const double added = rss_after - rss_before;
  const double ratio = added / points_mib;
  std::printf("load: %.2f s (%.1f M points/s, %.0f MiB/s); peak memory %.1f MiB before, %.1f MiB after: "
              "+%.1f MiB = %.3f x the points' %.1f MiB\n",
              load_s, n / load_s / 1e6, file_mib / load_s, rss_before, rss_after, added, ratio, points_mib);
  if (max_ratio > 0) {
    char what[128];
    std::snprintf(what, sizeof what, "memory: %.3f x <= %.2f x", ratio, max_ratio);
    check(ratio <= max_ratio, what);
  }

  {
    BenchProgress progress(0.5);
    Timer t_cancel;
    auto cloud = camloc::io::ReadPointCloud(path, nullptr, &progress);
    const double after_cancel_s = progress.seconds_since_cancel();
    const bool says_cancelled = !cloud.ok() && cloud.message().find("cancelled") != std::string::npos;
    check(says_cancelled, "cancel at 50 %: " + (cloud.ok() ? std::string("load finished anyway") : cloud.message()));
    std::printf("cancel: requested at %.0f %% after %.2f s, returned %.3f s later\n",
                100 * progress.cancel_fraction(), t_cancel.Seconds() - after_cancel_s, after_cancel_s);
    // Quickly: well under the time the other half of the load would take.
    check(after_cancel_s < std::max(0.25, 0.2 * load_s), "cancel returns quickly");
  }
  if (!keep) std::filesystem::remove(path);
  std::printf("%s\n", failures ? "camloc-bench-load: FAILED" : "camloc-bench-load: all checks passed");
  return failures ? 1 : 0;
}
