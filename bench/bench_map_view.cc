// camloc-bench-mapview: is a large map interactive in the 3-D view? Draws a synthetic
// garage-like map of N points in a MapView (under X or Xvfb) while the camera orbits, once
// with the full cloud (the view at rest) and then in movements with the decimated level of
// detail drawn while the mouse moves the camera (it adapts to the frame time after each
// movement), and prints median frame times and their ratio.
//
//   xvfb-run -a -s "-screen 0 1600x1000x24" build/bin/camloc-bench-mapview --points 10000000
//
// Last line: summary points=<n> set_map_s=<s> full_ms=<median> lod_ms=<median>
//            lod_points=<n> full_over_lod=<ratio>
#include <QApplication>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>

#include "widgets/map_view.h"

namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Points on the floor, ceiling, walls and a pillar grid of a 100 m x 60 m x 3 m garage.
std::shared_ptr<camloc::PointCloud> MakeMap(int64_t n, uint64_t seed) {
  auto map = std::make_shared<camloc::PointCloud>();
  map->xyz.reserve(n);
  map->intensity.reserve(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  for (int64_t i = 0; i < n; ++i) {
    const float kind = u(rng);
    Eigen::Vector3f p;
    if (kind < 0.4f) p = {100 * u(rng), 60 * u(rng), 0.0f};
    else if (kind < 0.7f) p = {100 * u(rng), 60 * u(rng), 3.0f};
    else if (kind < 0.85f) p = {100 * u(rng), u(rng) < 0.5f ? 0.0f : 60.0f, 3 * u(rng)};
    else {
      const int px = static_cast<int>(u(rng) * 12), py = static_cast<int>(u(rng) * 7);
      const float a = 6.2832f * u(rng);
      p = {4 + 8.0f * px + 0.3f * std::cos(a), 4 + 8.0f * py + 0.3f * std::sin(a), 3 * u(rng)};
    }
    map->xyz.push_back(p);
    map->intensity.push_back(u(rng));
  }
  return map;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("Frame times of the 3-D map view, full cloud vs level of detail");
  int64_t points = 10000000;
  int frames = 20, width = 1200, height = 800;
  cli.add_option("--points", points, "Map points")->capture_default_str();
  cli.add_option("--frames", frames, "Frames drawn per mode")->capture_default_str();
  cli.add_option("--width", width, "View width, pixels")->capture_default_str();
  cli.add_option("--height", height, "View height, pixels")->capture_default_str();
  CLI11_PARSE(cli, argc, argv);
  if (points < 1000 || frames < 3) {
    std::fprintf(stderr, "error: need --points >= 1000 and --frames >= 3\n");
    return 2;
  }

  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  camloc::widgets::MapView view;
  view.resize(width, height);
  view.show();
  QApplication::processEvents();

  std::fprintf(stderr, "making a map of %lld points...\n", static_cast<long long>(points));
  auto map = MakeMap(points, 1);
  const auto t0 = Clock::now();
  view.SetMap(map);
  view.ResetView();
  view.Render();
  QApplication::processEvents();
  const double set_map_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("set map + first frame: %.2f s (%lld points shown, %lld in the moving level of detail)\n", set_map_s,
              static_cast<long long>(view.map_points_shown()), static_cast<long long>(view.lod_points_shown()));

  auto run = [&](bool interacting) {
    view.SetInteracting(interacting);
    view.Render();  // warm-up: uploads the buffers of this mode
    std::vector<double> ms;
    for (int i = 0; i < frames; ++i) {
      view.Orbit(3.0);
      const auto s = Clock::now();
      view.Render();
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - s).count());
    }
    const int64_t shown = view.lod_points_shown();
    view.SetInteracting(false);  // as when the mouse lets go: the level of detail adapts
    return std::pair{Median(ms), shown};
  };
  const double full = run(false).first;
  std::printf("at rest (full cloud): median frame %.1f ms\n", full);
  // Movements one after another: the moving cloud shrinks while its frames are slow.
  double lod = 0;
  int64_t lod_points = 0;
  for (int round = 1; round <= 5; ++round) {
    auto [m, shown] = run(true);
    std::printf("movement %d: %lld moving points, median frame %.1f ms (%.1f fps)\n", round,
                static_cast<long long>(shown), m, m > 0 ? 1000.0 / m : 0.0);
    const bool same = shown == lod_points;
    lod = m;
    lod_points = shown;
    if (same) break;
  }
  std::printf("summary points=%lld set_map_s=%.2f full_ms=%.1f lod_ms=%.1f lod_points=%lld full_over_lod=%.2f\n",
              static_cast<long long>(points), set_map_s, full, lod, static_cast<long long>(lod_points),
              lod > 0 ? full / lod : 0.0);
  return 0;
}
