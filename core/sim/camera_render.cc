#include "core/sim/camera_render.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

#include "core/base/parallel.h"
#include "core/sim/random.h"
#include "core/sim/surface.h"

namespace camloc::sim {
namespace {
using V3 = Eigen::Vector3f;
constexpr int kMaxCandidates = 24;
constexpr int kTile = 4;  // 4 x 4 pixels = one 16-ray packet
constexpr int kGammaSize = 4096;
// Linear [0, 1] (quantised to 4096 steps) to 8-bit with gamma 2.2.
const uint8_t* GammaTable() {
  static const auto table = [] {
    std::vector<uint8_t> t(kGammaSize);
    for (int i = 0; i < kGammaSize; ++i)
      t[i] = static_cast<uint8_t>(std::lround(255.0 * std::pow(i / double(kGammaSize - 1), 1.0 / 2.2)));
    return t;
  }();
  return table.data();
}
}  // namespace

Status CameraRenderOptions::Check() const {
  std::ostringstream e;
  if (shadow_lights < 0 || shadow_lights > 8) e << "shadow lights: expected 0..8, got " << shadow_lights;
  else if (!(light_range_m > 0)) e << "light range: expected > 0 m, got " << light_range_m;
  else if (!(vignetting >= 0 && vignetting < 1)) e << "vignetting: expected in [0, 1), got " << vignetting;
  return e.str().empty() ? Status::Ok() : Status::Error("camera render options: " + e.str());
}

CameraRenderer::CameraRenderer(const World& world, std::shared_ptr<const RayScene> scene,
                               const CameraRenderOptions& options)
    : world_(world), scene_(std::move(scene)), options_(options) {
  CAMLOC_CHECK(scene_ != nullptr);
  light_color_ = ColorTemperatureRgb(world.time.color_temperature_k);
  const Garage& g = *world.garage;
  grid_w_ = static_cast<int>(std::ceil(g.width_m / cell_m_)) + 2;
  grid_h_ = static_cast<int>(std::ceil(g.depth_m / cell_m_)) + 2;
  grid_.resize(static_cast<size_t>(grid_w_) * grid_h_);
  const double reach = options_.light_range_m + cell_m_ * 0.7072;
  for (int gy = 0; gy < grid_h_; ++gy)
    for (int gx = 0; gx < grid_w_; ++gx) {
      const Eigen::Vector2f c(static_cast<float>((gx - 1 + 0.5) * cell_m_), static_cast<float>((gy - 1 + 0.5) * cell_m_));
      std::vector<std::pair<float, int>> near;
      for (size_t l = 0; l < g.lights.size(); ++l) {
        if (!world.light_on[l]) continue;
        const float d = (g.lights[l].position.head<2>() - c).norm();
        if (d < reach) near.emplace_back(d, static_cast<int>(l));
      }
      std::sort(near.begin(), near.end());
      if (near.size() > kMaxCandidates) near.resize(kMaxCandidates);
      for (const auto& n : near) grid_[gy * grid_w_ + gx].lights.push_back(n.second);
    }
}

cv::Mat CameraRenderer::Render(const PinholeCamera& cam, const Pose& world_from_camera, uint64_t frame_seed,
                               cv::Mat* depth, RenderStats* stats) const {
  CAMLOC_CHECK(cam.width > 0 && cam.height > 0, "camera size");
  const int W = cam.width, H = cam.height;
  cv::Mat image(H, W, CV_8UC3);
  if (depth) depth->create(H, W, CV_32FC1);
  const Eigen::Matrix3f R = world_from_camera.RotationMatrix().cast<float>();
  const V3 origin = world_from_camera.translation().cast<float>();
  const V3 forward = R.col(2);
  const Garage& g = *world_.garage;
  const CollectionTime& tm = world_.time;
  const V3 sky = static_cast<float>(tm.daylight) * V3(0.85f, 0.92f, 1.0f);
  const float ambient = static_cast<float>(tm.ambient + 0.02 * tm.daylight);
  const float range = static_cast<float>(options_.light_range_m);
  const float exposure = static_cast<float>(tm.exposure * tm.gain);
  const float read_sigma = options_.noise ? static_cast<float>(tm.noise_sigma * tm.gain) : 0.0f;
  const float shot = options_.noise ? 0.012f * static_cast<float>(std::sqrt(tm.gain)) : 0.0f;
  const int n_shadow = options_.shadow_lights;
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  const int64_t n_tiles = static_cast<int64_t>(tiles_x) * tiles_y;
  const float half_diag2 = 0.25f * static_cast<float>(W * W + H * H);
  std::atomic<int64_t> shadow_count{0};
  int threads = options_.threads <= 0 ? HardwareThreads() : options_.threads;
  threads = static_cast<int>(std::min<int64_t>(threads, n_tiles));

  ParallelFor(threads, threads, [&](int64_t w0, int64_t w1, int) {
    for (int64_t worker = w0; worker < w1; ++worker) {
      int64_t local_shadow = 0;
      V3 org[16], dir[16];
      RayHit hits[16];
      int px[16], py[16];
      // Shadow rays: up to n_shadow per pixel, traced in packets.
      std::vector<V3> s_org(16 * std::max(1, n_shadow)), s_dir(16 * std::max(1, n_shadow));
      std::vector<float> s_t(16 * std::max(1, n_shadow));
      std::vector<uint8_t> s_occ(16 * std::max(1, n_shadow));
      std::vector<float> s_w(16 * std::max(1, n_shadow));
      std::vector<uint8_t> s_owner(16 * std::max(1, n_shadow));
      V3 base[16], albedo[16];
      // Interleaved tiles balance the sky, the walls and the floor over the threads.
      for (int64_t tile = worker; tile < n_tiles; tile += threads) {
        const int tx = static_cast<int>(tile % tiles_x), ty = static_cast<int>(tile / tiles_x);
        int n = 0;
        for (int j = 0; j < kTile; ++j)
          for (int i = 0; i < kTile; ++i) {
            const int x = tx * kTile + i, y = ty * kTile + j;
            if (x >= W || y >= H) continue;
            const V3 dc(static_cast<float>((x - cam.cx) / cam.fx), static_cast<float>((y - cam.cy) / cam.fy), 1.0f);
            org[n] = origin;
            dir[n] = (R * dc).normalized();
            px[n] = x;
            py[n] = y;
            ++n;
          }
        scene_->Intersect(org, dir, n, 0.0f, 1e30f, hits);
        int ns = 0;
        for (int k = 0; k < n; ++k) {
          const RayHit& h = hits[k];
          if (!h.hit()) {
            base[k] = sky;
            albedo[k] = V3::Zero();
            if (depth) depth->at<float>(py[k], px[k]) = 0.0f;
            continue;
          }
          const V3 p = org[k] + h.t * dir[k];
          V3 nrm = h.normal;
          if (nrm.dot(dir[k]) > 0) nrm = -nrm;
          if (depth) depth->at<float>(py[k], px[k]) = h.t * dir[k].dot(forward);
          const SurfaceSample ss = SampleSurface(world_, h.triangle, p, nrm);
          // Irradiance (relative units): ambient plus fixtures; the strongest n_shadow
          // are tested for occlusion below, the rest count as visible.
          float irr_amb = ambient * (0.75f + 0.25f * std::abs(nrm.z()));
          V3 irr = V3::Constant(irr_amb);
          const int gx = std::clamp(static_cast<int>(std::floor(p.x() / cell_m_)) + 1, 0, grid_w_ - 1);
          const int gy = std::clamp(static_cast<int>(std::floor(p.y() / cell_m_)) + 1, 0, grid_h_ - 1);
          const auto& cand = grid_[gy * grid_w_ + gx].lights;
          float top_w[8] = {0};
          int top_l[8];
          V3 top_v[8];
          float top_d[8];
          int n_top = 0;
          float unshadowed = 0;
          const V3 p_off = p + 0.003f * nrm;
          for (int l : cand) {
            const V3 v = g.lights[l].position - p_off;
            const float d2 = v.squaredNorm();
            const float d = std::sqrt(d2);
            if (d >= range) continue;
            const float cosn = nrm.dot(v) / d;
            if (cosn <= 0) continue;
            const float win = (1 - d2 / (range * range));
            // Fixtures shine downwards: less light sideways and none upwards.
            const float down = std::max(0.0f, -v.z() / d);
            const float wgt = g.lights[l].power * cosn * (0.25f + 0.75f * down) / (d2 + 0.5f) * win * win;
            if (wgt <= 0) continue;
            // Keep the strongest n_shadow for shadow rays.
            if (n_shadow > 0 && (n_top < n_shadow || wgt > top_w[n_top - 1])) {
              if (n_top == n_shadow) unshadowed += top_w[--n_top];
              int pos = n_top++;
              while (pos > 0 && top_w[pos - 1] < wgt) {
                top_w[pos] = top_w[pos - 1];
                top_l[pos] = top_l[pos - 1];
                top_v[pos] = top_v[pos - 1];
                top_d[pos] = top_d[pos - 1];
                --pos;
              }
              top_w[pos] = wgt;
              top_l[pos] = l;
              top_v[pos] = v / d;
              top_d[pos] = d;
            } else {
              unshadowed += wgt;
            }
          }
          irr += static_cast<float>(options_.light_scale) * unshadowed * light_color_;
          for (int s = 0; s < n_top; ++s) {
            s_org[ns] = p_off;
            s_dir[ns] = top_v[s];
            s_t[ns] = top_d[s] - 0.15f;  // stop short of the fixture
            s_w[ns] = top_w[s];
            s_owner[ns] = static_cast<uint8_t>(k);
            ++ns;
          }
          (void)top_l;
          base[k] = ss.emission + ss.albedo.cwiseProduct(irr);
          albedo[k] = ss.albedo;
        }
        if (ns > 0) {
          scene_->Occluded(s_org.data(), s_dir.data(), s_t.data(), ns, 0.0f, s_occ.data());
          local_shadow += ns;
          const V3 lc = static_cast<float>(options_.light_scale) * light_color_;
          for (int s = 0; s < ns; ++s)
            if (!s_occ[s]) base[s_owner[s]] += albedo[s_owner[s]].cwiseProduct(lc) * s_w[s];
        }
        // Sensor: exposure, vignetting, noise, gamma.
        for (int k = 0; k < n; ++k) {
          const float dx = px[k] - static_cast<float>(cam.cx), dy = py[k] - static_cast<float>(cam.cy);
          const float vig = 1.0f - static_cast<float>(options_.vignetting) * (dx * dx + dy * dy) / half_diag2;
          const uint64_t pix = static_cast<uint64_t>(py[k]) * W + px[k];
          cv::Vec3b& out = image.at<cv::Vec3b>(py[k], px[k]);
          for (int c = 0; c < 3; ++c) {
            float v = base[k][c] * exposure * vig;
            if (read_sigma > 0 || shot > 0) {
              const float sigma = std::sqrt(read_sigma * read_sigma + shot * shot * std::max(0.0f, v));
              v += sigma * static_cast<float>(NormalFromHash(HashOf(frame_seed, pix, static_cast<uint64_t>(c))));
            }
            const int q = static_cast<int>(std::clamp(v, 0.0f, 1.0f) * (kGammaSize - 1) + 0.5f);
            out[2 - c] = GammaTable()[q];  // BGR
          }
        }
      }
      shadow_count += local_shadow;
    }
  });
  if (stats) {
    stats->primary_rays += static_cast<int64_t>(W) * H;
    stats->shadow_rays += shadow_count.load();
  }
  return image;
}

}  // namespace camloc::sim
