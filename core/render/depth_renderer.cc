#include "core/render/depth_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "core/base/enum_names.h"
#include "core/base/parallel.h"

namespace camloc::render {

constexpr EnumName<Inpaint> kInpaintNames[] = {{Inpaint::kNone, "none"},
                                               {Inpaint::kNearest, "nearest"},
                                               {Inpaint::kNavierStokes, "ns"},
                                               {Inpaint::kNavierStokes, "navier-stokes"}};

std::string ToString(Inpaint m) { return NameOf(kInpaintNames, m); }

Result<Inpaint> ParseInpaint(const std::string& name) { return ParseName(kInpaintNames, name, "inpainting"); }

Status RenderOptions::Check() const {
  std::ostringstream e;
  if (!(std::isfinite(near_m) && near_m > 0))
    e << "near_m must be a positive finite number of metres, got " << near_m;
  else if (!(far_m > near_m))  // +inf allowed, NaN rejected
    e << "far_m must be greater than near_m (" << near_m << "), got " << far_m;
  else if (splat_radius_px < 0 || splat_radius_px > 32)
    e << "splat_radius_px must be in [0, 32], got " << splat_radius_px;
  else if (occlusion_window_px < 3 || occlusion_window_px > 31 || occlusion_window_px % 2 == 0)
    e << "occlusion_window_px must be odd and in [3, 31], got " << occlusion_window_px;
  else if (!(occlusion_cone_deg > 0 && occlusion_cone_deg < 90))
    e << "occlusion_cone_deg must be in (0, 90), got " << occlusion_cone_deg;
  else if (inpaint_radius_px < 1 || inpaint_radius_px > 64)
    e << "inpaint_radius_px must be in [1, 64], got " << inpaint_radius_px;
  else if (threads < 0 || threads > 256)
    e << "threads must be in [0, 256] (0 = automatic), got " << threads;
  const std::string msg = e.str();
  return msg.empty() ? Status::Ok() : Status::Error("render options: " + msg);
}

namespace {

constexpr uint64_t kEmpty = ~uint64_t{0};
// Automatic threading adds a worker per this many points to test: below it, starting and
// joining threads (and, on a shared machine, waiting for a descheduled one) costs more
// than it saves. One thread projects about this many points in 1-2 ms.
constexpr int64_t kPointsPerAutoThread = 400000;

struct Range {
  uint32_t begin, end;
};

// Scratch buffers of one calling thread, reused between renders.
struct Scratch {
  std::vector<uint64_t> zbuf;   // canvas, packed (depth bits << 32 | point index)
  std::vector<uint64_t> tmp;    // canvas, occlusion-filtered copy
  std::vector<uint64_t> image;  // image, splatted (depth bits << 32 | canvas pixel)
  std::vector<std::vector<uint64_t>> per_thread;
  std::vector<uint8_t> mark;
  std::vector<uint32_t> tiles;
  std::vector<Range> ranges;
};
Scratch& LocalScratch() {
  thread_local Scratch s;
  return s;
}

// fn(w) for w in [0, n); worker 0 runs on the calling thread.
void RunWorkers(int n, const std::function<void(int)>& fn) {
  if (n <= 1) {
    fn(0);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(n - 1);
  for (int w = 1; w < n; ++w) pool.emplace_back(fn, w);
  fn(0);
  for (auto& t : pool) t.join();
}

// Rows [y0, y1) of worker w out of n for `rows` rows.
inline void Band(int rows, int w, int n, int* y0, int* y1) {
  *y0 = static_cast<int>(static_cast<int64_t>(rows) * w / n);
  *y1 = static_cast<int>(static_cast<int64_t>(rows) * (w + 1) / n);
}

inline uint32_t FloatBits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
inline float BitsFloat(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

inline void AtomicMin(uint64_t* cell, uint64_t key) {
  uint64_t cur = __atomic_load_n(cell, __ATOMIC_RELAXED);
  while (key < cur &&
         !__atomic_compare_exchange_n(cell, &cur, key, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
  }
}

// Everything the per-point loop needs, in float.
struct Projection {
  float m[12];   // K_canvas * [R | t], row-major (third row = z in the camera frame)
  float rt[12];  // [R | t], row-major (distortion path)
  float near_m, far_m;
  float umax, vmax;  // canvas width - 0.5, height - 0.5
  int wc, hc;
  int64_t sink;                    // cell wc * hc: receives rejected points
  float fx, fy, cx, cy;            // canvas intrinsics
  float k1, k2, p1, p2, k3;        // distortion
  float nx0, nx1, ny0, ny1;        // normalised-coordinate bounds (distortion path)
};

template <bool kDistort, bool kAtomic>
int64_t ProjectRange(const Eigen::Vector3f* xyz, uint32_t begin, uint32_t end,
                     const Projection& P, uint64_t* zbuf) {
  int64_t count = 0;
  const float* m = P.m;
  for (uint32_t i = begin; i < end; ++i) {
    const float x = xyz[i].x(), y = xyz[i].y(), z = xyz[i].z();
    float u, v, zc;
    if (!kDistort) {
      zc = m[8] * x + m[9] * y + m[10] * z + m[11];
      const bool in_depth = (zc >= P.near_m) & (zc <= P.far_m);
      const float a = m[0] * x + m[1] * y + m[2] * z + m[3];
      const float b = m[4] * x + m[5] * y + m[6] * z + m[7];
      const float inv = 1.0f / (in_depth ? zc : 1.0f);
      u = in_depth ? a * inv : -1.0f;  // -1 is rejected below
      v = b * inv;
    } else {
      const float* r = P.rt;
      zc = r[8] * x + r[9] * y + r[10] * z + r[11];
      if (!(zc >= P.near_m && zc <= P.far_m)) continue;
      const float inv = 1.0f / zc;
      const float xn = (r[0] * x + r[1] * y + r[2] * z + r[3]) * inv;
      const float yn = (r[4] * x + r[5] * y + r[6] * z + r[7]) * inv;
      // Outside the undistorted field of view the polynomial may fold back into the image.
      if (!(xn >= P.nx0 && xn <= P.nx1 && yn >= P.ny0 && yn <= P.ny1)) continue;
      const float r2 = xn * xn + yn * yn;
      const float radial = 1 + r2 * (P.k1 + r2 * (P.k2 + r2 * P.k3));
      const float xd = xn * radial + 2 * P.p1 * xn * yn + P.p2 * (r2 + 2 * xn * xn);
      const float yd = yn * radial + P.p1 * (r2 + 2 * yn * yn) + 2 * P.p2 * xn * yn;
      u = P.fx * xd + P.cx;
      v = P.fy * yd + P.cy;
    }
    // Branch-free from here on: the accept test is unpredictable for tiles that straddle
    // the frustum, so rejected points write the sentinel key into the sink cell.
    const bool valid = (u >= -0.5f) & (u < P.umax) & (v >= -0.5f) & (v < P.vmax);
    const float us = valid ? u : 0.0f, vs = valid ? v : 0.0f;
    const int ix = std::min(static_cast<int>(us + 0.5f), P.wc - 1);
    const int iy = std::min(static_cast<int>(vs + 0.5f), P.hc - 1);
    const int64_t cell = valid ? static_cast<int64_t>(iy) * P.wc + ix : P.sink;
    count += valid;
    const uint64_t key = valid ? (static_cast<uint64_t>(FloatBits(zc)) << 32) | i : kEmpty;
    if (kAtomic) {
      AtomicMin(zbuf + cell, key);
    } else {
      const uint64_t cur = zbuf[cell];
      zbuf[cell] = key < cur ? key : cur;
    }
  }
  return count;
}

using ProjectFn = int64_t (*)(const Eigen::Vector3f*, uint32_t, uint32_t, const Projection&,
                              uint64_t*);

Projection MakeProjection(const PinholeCamera& canvas, const Pose& camera_from_world,
                          const RenderOptions& opt) {
  Projection P;
  const Eigen::Matrix<double, 3, 4> rt = camera_from_world.Matrix3x4();
  const Eigen::Matrix<double, 3, 4> m = canvas.K() * rt;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      P.m[4 * r + c] = static_cast<float>(m(r, c));
      P.rt[4 * r + c] = static_cast<float>(rt(r, c));
    }
  P.near_m = static_cast<float>(opt.near_m);
  P.far_m = std::isfinite(opt.far_m) ? static_cast<float>(opt.far_m)
                                     : std::numeric_limits<float>::infinity();
  P.wc = canvas.width;
  P.hc = canvas.height;
  P.sink = static_cast<int64_t>(canvas.width) * canvas.height;
  P.umax = static_cast<float>(canvas.width - 0.5);
  P.vmax = static_cast<float>(canvas.height - 0.5);
  P.fx = static_cast<float>(canvas.fx);
  P.fy = static_cast<float>(canvas.fy);
  P.cx = static_cast<float>(canvas.cx);
  P.cy = static_cast<float>(canvas.cy);
  const Distortion& d = canvas.distortion;
  P.k1 = static_cast<float>(d.k1);
  P.k2 = static_cast<float>(d.k2);
  P.p1 = static_cast<float>(d.p1);
  P.p2 = static_cast<float>(d.p2);
  P.k3 = static_cast<float>(d.k3);
  const Eigen::Vector4d nb = map::NormalisedImageBounds(canvas, 0.0);
  P.nx0 = static_cast<float>(nb[0]);
  P.nx1 = static_cast<float>(nb[1]);
  P.ny0 = static_cast<float>(nb[2]);
  P.ny1 = static_cast<float>(nb[3]);
  return P;
}

// The occlusion filter on the one-pixel canvas z-buffer `in`, hidden pixels emptied in
// `out`, rows [y0, y1).
struct OcclusionKernel {
  struct Offset {
    int dx, dy, quadrant;
  };
  std::vector<Offset> offsets;  // nearest first
  std::vector<float> xn, yn;    // normalised coordinates of canvas columns and rows
  float cos2 = 0;

  OcclusionKernel(const PinholeCamera& canvas, const RenderOptions& opt) {
    const int h = opt.occlusion_window_px / 2;
    for (int dy = -h; dy <= h; ++dy)
      for (int dx = -h; dx <= h; ++dx) {
        if (dx == 0 && dy == 0) continue;
        double a = std::atan2(static_cast<double>(dy), static_cast<double>(dx));
        if (a < 0) a += 2 * M_PI;
        const int q = std::min(3, static_cast<int>(a / (0.5 * M_PI)));
        offsets.push_back({dx, dy, q});
      }
    std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) {
      return a.dx * a.dx + a.dy * a.dy < b.dx * b.dx + b.dy * b.dy;
    });
    xn.resize(canvas.width);
    yn.resize(canvas.height);
    for (int x = 0; x < canvas.width; ++x) xn[x] = static_cast<float>((x - canvas.cx) / canvas.fx);
    for (int y = 0; y < canvas.height; ++y) yn[y] = static_cast<float>((y - canvas.cy) / canvas.fy);
    const double c = std::cos(opt.occlusion_cone_deg * M_PI / 180.0);
    cos2 = static_cast<float>(c * c);
  }

  void Run(const uint64_t* in, uint64_t* out, int wc, int hc, int y0, int y1) const {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < wc; ++x) {
        const uint64_t kp = in[static_cast<int64_t>(y) * wc + x];
        out[static_cast<int64_t>(y) * wc + x] = kp;
        if (kp == kEmpty) continue;
        const uint32_t zp_bits = static_cast<uint32_t>(kp >> 32);
        const float zp = BitsFloat(zp_bits);
        const float px = zp * xn[x], py = zp * yn[y], pz = zp;
        const float inv = 1.0f / std::sqrt(px * px + py * py + pz * pz);
        const float vx = -px * inv, vy = -py * inv, vz = -pz * inv;  // towards the camera
        unsigned mask = 0;
        for (const Offset& o : offsets) {
          if (mask & (1u << o.quadrant)) continue;
          const int qx = x + o.dx, qy = y + o.dy;
          if (qx < 0 || qy < 0 || qx >= wc || qy >= hc) continue;
          const uint64_t kq = in[static_cast<int64_t>(qy) * wc + qx];
          if (static_cast<uint32_t>(kq >> 32) >= zp_bits) continue;  // farther, equal or empty
          const float zq = BitsFloat(static_cast<uint32_t>(kq >> 32));
          const float dx = zq * xn[qx] - px, dy = zq * yn[qy] - py, dz = zq - pz;
          const float dv = dx * vx + dy * vy + dz * vz;
          if (dv <= 0) continue;
          if (dv * dv >= cos2 * (dx * dx + dy * dy + dz * dz)) {
            mask |= 1u << o.quadrant;
            if (mask == 15u) break;
          }
        }
        if (mask == 15u) out[static_cast<int64_t>(y) * wc + x] = kEmpty;
      }
  }
};

// Fills empty pixels within `radius` of a drawn pixel of `img` (CV_32FC1, 0 = empty).
// `nearest_src` is computed once and reused for the intensity image.
struct InpaintPlan {
  cv::Mat dist;    // CV_32F distance to the nearest drawn pixel
  cv::Mat labels;  // CV_32S label of the nearest drawn pixel
  cv::Mat near_mask;  // CV_8U: empty and within radius
  int max_label = 0;
};

InpaintPlan PlanInpaint(const cv::Mat& drawn_mask, int radius) {
  InpaintPlan plan;
  cv::Mat src;
  cv::compare(drawn_mask, 0, src, cv::CMP_EQ);  // 255 where empty, 0 where drawn
  cv::distanceTransform(src, plan.dist, plan.labels, cv::DIST_L2, 5, cv::DIST_LABEL_PIXEL);
  cv::Mat within;
  cv::compare(plan.dist, static_cast<double>(radius) + 1e-3, within, cv::CMP_LE);
  cv::bitwise_and(within, src, plan.near_mask);
  double mx = 0;
  cv::minMaxLoc(plan.labels, nullptr, &mx);
  plan.max_label = static_cast<int>(mx);
  return plan;
}

void ApplyInpaint(const InpaintPlan& plan, const cv::Mat& drawn_mask, Inpaint mode, int radius,
                  cv::Mat* img) {
  // Nearest values for every empty pixel.
  std::vector<float> value(plan.max_label + 1, 0.0f);
  for (int y = 0; y < img->rows; ++y) {
    const uint8_t* dm = drawn_mask.ptr<uint8_t>(y);
    const int* lab = plan.labels.ptr<int>(y);
    const float* v = img->ptr<float>(y);
    for (int x = 0; x < img->cols; ++x)
      if (dm[x]) value[lab[x]] = v[x];
  }
  cv::Mat filled = img->clone();
  for (int y = 0; y < img->rows; ++y) {
    const uint8_t* dm = drawn_mask.ptr<uint8_t>(y);
    const int* lab = plan.labels.ptr<int>(y);
    float* f = filled.ptr<float>(y);
    for (int x = 0; x < img->cols; ++x)
      if (!dm[x]) f[x] = value[lab[x]];
  }
  if (mode == Inpaint::kNavierStokes) {
    // Pixels beyond the radius hold their nearest value so that they do not pull the
    // solution towards 0; only the pixels near data are solved for.
    cv::Mat ns;
    cv::inpaint(filled, plan.near_mask, ns, radius, cv::INPAINT_NS);
    filled = ns;
  }
  for (int y = 0; y < img->rows; ++y) {
    const uint8_t* dm = drawn_mask.ptr<uint8_t>(y);
    const uint8_t* nm = plan.near_mask.ptr<uint8_t>(y);
    const float* f = filled.ptr<float>(y);
    float* out = img->ptr<float>(y);
    for (int x = 0; x < img->cols; ++x)
      if (!dm[x]) out[x] = nm[x] ? f[x] : 0.0f;
  }
}

Status Validate(const PinholeCamera& camera, const Pose& camera_from_world,
                const RenderOptions& opt) {
  CAMLOC_RETURN_IF_ERROR(camera.Check());
  if (!camera_from_world.IsFinite())
    return Status::Error("render: the pose camera_from_world has a non-finite value");
  CAMLOC_RETURN_IF_ERROR(opt.Check());
  if (static_cast<int64_t>(camera.width) * camera.height > (int64_t{1} << 28))
    return Status::Error("render: image of " + std::to_string(camera.width) + "x" +
                         std::to_string(camera.height) + " pixels is too large");
  return Status::Ok();
}

// The whole pipeline over the points of `ranges` (indices into pts).
RenderResult RenderRanges(const PointCloud& pts, const std::vector<Range>& ranges,
                          int64_t points_tested, const PinholeCamera& camera,
                          const Pose& camera_from_world, const RenderOptions& opt) {
  Scratch& s = LocalScratch();
  const int r = opt.splat_radius_px;
  const int pad = r;
  PinholeCamera canvas = camera;
  canvas.width += 2 * pad;
  canvas.height += 2 * pad;
  canvas.cx += pad;
  canvas.cy += pad;
  const int W = camera.width, H = camera.height, Wc = canvas.width, Hc = canvas.height;
  const int64_t n_canvas = static_cast<int64_t>(Wc) * Hc;
  const int64_t n_image = static_cast<int64_t>(W) * H;

  int threads = opt.threads;
  if (threads == 0)
    threads = static_cast<int>(
        std::clamp<int64_t>(points_tested / kPointsPerAutoThread, 1, HardwareThreads()));
  threads = std::max(1, threads);

  // 1. Projection into the one-pixel canvas z-buffer.
  const Projection P = MakeProjection(canvas, camera_from_world, opt);
  const bool distort = !camera.distortion.IsZero();
  const bool atomic = threads > 1 && opt.zbuffer_merge == ZBufferMerge::kAtomicMin;
  const ProjectFn project = distort ? (atomic ? &ProjectRange<true, true> : &ProjectRange<true, false>)
                                    : (atomic ? &ProjectRange<false, true> : &ProjectRange<false, false>);
  s.zbuf.resize(n_canvas + 1);  // + the sink cell
  const bool per_thread = threads > 1 && !atomic;
  if (per_thread && static_cast<int>(s.per_thread.size()) < threads - 1) s.per_thread.resize(threads - 1);
  std::vector<int64_t> prefix(ranges.size() + 1, 0);
  for (size_t i = 0; i < ranges.size(); ++i) prefix[i + 1] = prefix[i] + (ranges[i].end - ranges[i].begin);
  const int64_t total = prefix.back();
  std::vector<int64_t> in_frustum(threads, 0);
  const Eigen::Vector3f* xyz = pts.xyz.data();

  std::fill(s.zbuf.begin(), s.zbuf.end(), kEmpty);
  RunWorkers(threads, [&](int w) {
    uint64_t* buf = s.zbuf.data();
    if (per_thread && w > 0) {
      s.per_thread[w - 1].assign(n_canvas + 1, kEmpty);
      buf = s.per_thread[w - 1].data();
    }
    const int64_t b = total * w / threads, e = total * (w + 1) / threads;
    if (b >= e) return;
    size_t ri = std::upper_bound(prefix.begin(), prefix.end(), b) - prefix.begin() - 1;
    int64_t pos = b, count = 0;
    while (pos < e && ri < ranges.size()) {
      const int64_t off = pos - prefix[ri];
      const int64_t len = std::min<int64_t>(ranges[ri].end - ranges[ri].begin - off, e - pos);
      const uint32_t begin = ranges[ri].begin + static_cast<uint32_t>(off);
      count += project(xyz, begin, begin + static_cast<uint32_t>(len), P, buf);
      pos += len;
      ++ri;
    }
    in_frustum[w] = count;
  });
  if (per_thread) {
    RunWorkers(threads, [&](int w) {
      const int64_t b = n_canvas * w / threads, e = n_canvas * (w + 1) / threads;
      uint64_t* z = s.zbuf.data();
      for (int t = 0; t < threads - 1; ++t) {
        const uint64_t* o = s.per_thread[t].data();
        for (int64_t i = b; i < e; ++i) z[i] = std::min(z[i], o[i]);
      }
    });
  }

  // 2. Occlusion filter on the one-pixel z-buffer.
  if (opt.occlusion_filter) {
    const OcclusionKernel kernel(canvas, opt);
    s.tmp.resize(n_canvas + 1);
    RunWorkers(threads, [&](int w) {
      int y0, y1;
      Band(Hc, w, threads, &y0, &y1);
      kernel.Run(s.zbuf.data(), s.tmp.data(), Wc, Hc, y0, y1);
    });
    s.zbuf.swap(s.tmp);
  }

  // 3. Splats: each surviving point fills its disk or square with key (depth, its pixel).
  const uint64_t* final_keys = s.zbuf.data();
  if (r > 0) {
    std::vector<int> half(2 * r + 1);
    for (int dy = -r; dy <= r; ++dy)
      half[dy + r] = opt.splat_shape == SplatShape::kSquare
                         ? r
                         : static_cast<int>(std::floor(std::sqrt(static_cast<double>(r * r - dy * dy)) + 1e-9));
    s.image.resize(n_image);
    RunWorkers(threads, [&](int w) {
      int y0, y1;
      Band(H, w, threads, &y0, &y1);
      std::fill(s.image.begin() + static_cast<int64_t>(y0) * W, s.image.begin() + static_cast<int64_t>(y1) * W, kEmpty);
      // Centre in canvas row cy covers image rows [cy - 2r, cy].
      const int cy_end = std::min(Hc, y1 + 2 * r);
      for (int cyc = y0; cyc < cy_end; ++cyc) {
        const uint64_t* row = s.zbuf.data() + static_cast<int64_t>(cyc) * Wc;
        const int iy = cyc - pad;
        const int dy0 = std::max(-r, y0 - iy), dy1 = std::min(r, y1 - 1 - iy);
        for (int cxc = 0; cxc < Wc; ++cxc) {
          if (row[cxc] == kEmpty) continue;
          const uint64_t key = (row[cxc] & 0xffffffff00000000ull) |
                               static_cast<uint64_t>(static_cast<int64_t>(cyc) * Wc + cxc);
          const int ix = cxc - pad;
          for (int dy = dy0; dy <= dy1; ++dy) {
            const int hw = half[dy + r];
            const int x0 = std::max(0, ix - hw), x1 = std::min(W - 1, ix + hw);
            uint64_t* out = s.image.data() + static_cast<int64_t>(iy + dy) * W;
            for (int x = x0; x <= x1; ++x) out[x] = std::min(out[x], key);
          }
        }
      }
    });
    final_keys = s.image.data();
  }

  // 4. Depth and intensity images, points drawn.
  RenderResult res;
  res.depth.create(H, W, CV_32FC1);
  const bool want_intensity = opt.intensity && pts.has_intensity();
  if (want_intensity) res.intensity.create(H, W, CV_32FC1);
  if (r > 0) s.mark.assign(n_canvas, 0);
  std::vector<int64_t> drawn(threads, 0);
  const float* intensity = want_intensity ? pts.intensity.data() : nullptr;
  RunWorkers(threads, [&](int w) {
    int y0, y1;
    Band(H, w, threads, &y0, &y1);
    int64_t count = 0;
    for (int y = y0; y < y1; ++y) {
      const uint64_t* k = final_keys + static_cast<int64_t>(y) * W;
      float* d = res.depth.ptr<float>(y);
      float* in = want_intensity ? res.intensity.ptr<float>(y) : nullptr;
      for (int x = 0; x < W; ++x) {
        if (k[x] == kEmpty) {
          d[x] = 0.0f;
          if (in) in[x] = 0.0f;
          continue;
        }
        d[x] = BitsFloat(static_cast<uint32_t>(k[x] >> 32));
        uint32_t point;
        if (r > 0) {
          const uint32_t centre = static_cast<uint32_t>(k[x]);
          point = static_cast<uint32_t>(s.zbuf[centre]);
          if (!__atomic_exchange_n(&s.mark[centre], uint8_t{1}, __ATOMIC_RELAXED)) ++count;
        } else {
          point = static_cast<uint32_t>(k[x]);
          ++count;
        }
        if (in) in[x] = intensity[point];
      }
    }
    drawn[w] = count;
  });
  for (int w = 0; w < threads; ++w) {
    res.points_drawn += drawn[w];
    res.points_in_frustum += in_frustum[w];
  }
  res.points_tested = points_tested;

  // 5. Inpainting of the pixels near data.
  if (opt.inpaint != Inpaint::kNone) {
    cv::Mat drawn_mask;
    cv::compare(res.depth, 0.0, drawn_mask, cv::CMP_GT);  // 255 where drawn
    const InpaintPlan plan = PlanInpaint(drawn_mask, opt.inpaint_radius_px);
    ApplyInpaint(plan, drawn_mask, opt.inpaint, opt.inpaint_radius_px, &res.depth);
    if (want_intensity) ApplyInpaint(plan, drawn_mask, opt.inpaint, opt.inpaint_radius_px, &res.intensity);
  }
  return res;
}

}  // namespace

DepthRenderer::DepthRenderer(std::shared_ptr<const PointCloud> map_world,
                             const map::MapIndexOptions& index_options) {
  CAMLOC_CHECK(map_world != nullptr, "DepthRenderer needs a map");
  auto built = map::TiledMap::Build(*map_world, index_options);
  if (built.ok()) {
    index_ = std::make_shared<const map::TiledMap>(std::move(built).value());
  } else {
    index_status_ = built.status();
    index_ = std::make_shared<const map::TiledMap>();
  }
}

DepthRenderer::DepthRenderer(const PointCloud& map_world, const map::MapIndexOptions& index_options) {
  auto built = map::TiledMap::Build(map_world, index_options);
  if (built.ok()) {
    index_ = std::make_shared<const map::TiledMap>(std::move(built).value());
  } else {
    index_status_ = built.status();
    index_ = std::make_shared<const map::TiledMap>();
  }
}

DepthRenderer::DepthRenderer(std::shared_ptr<const map::TiledMap> index) : index_(std::move(index)) {
  CAMLOC_CHECK(index_ != nullptr, "DepthRenderer needs a map index");
}

Result<RenderResult> DepthRenderer::Render(const PinholeCamera& camera, const Pose& camera_from_world,
                                           const RenderOptions& options) const {
  if (!index_status_.ok()) return Status::Error("render: the map could not be indexed: " + index_status_.message());
  if (index_->empty()) return Status::Error("render: the map is empty (0 points with finite coordinates)");
  CAMLOC_RETURN_IF_ERROR(Validate(camera, camera_from_world, options));
  Scratch& s = LocalScratch();
  s.ranges.clear();
  int64_t tested = 0;
  if (options.cull) {
    PinholeCamera canvas = camera;
    const int pad = options.splat_radius_px;
    canvas.width += 2 * pad;
    canvas.height += 2 * pad;
    canvas.cx += pad;
    canvas.cy += pad;
    const map::Frustum frustum =
        map::Frustum::FromCamera(canvas, camera_from_world, options.near_m, options.far_m, 1.0);
    tested = index_->CollectTiles(frustum, &s.tiles);
    // Adjacent tiles are adjacent ranges: merge them.
    for (uint32_t t : s.tiles) {
      const auto& tile = index_->tiles()[t];
      if (!s.ranges.empty() && s.ranges.back().end == tile.begin)
        s.ranges.back().end = tile.end;
      else
        s.ranges.push_back({tile.begin, tile.end});
    }
  } else {
    s.ranges.push_back({0, static_cast<uint32_t>(index_->size())});
    tested = static_cast<int64_t>(index_->size());
  }
  const std::vector<Range> ranges = s.ranges;  // RenderRanges reuses the scratch
  RenderResult res = RenderRanges(index_->points(), ranges, tested, camera, camera_from_world, options);
  res.tiles_tested = options.cull ? static_cast<int64_t>(s.tiles.size())
                                  : static_cast<int64_t>(index_->tiles().size());
  return res;
}

Result<RenderResult> RenderPoints(const PointCloud& cloud, const PinholeCamera& camera,
                                  const Pose& camera_from_cloud, const RenderOptions& options) {
  if (cloud.empty()) return Status::Error("render: the point cloud is empty");
  if (cloud.size() > std::numeric_limits<uint32_t>::max() - 1)
    return Status::Error("render: more than 2^32 - 2 points");
  if (cloud.has_intensity() && cloud.intensity.size() != cloud.size())
    return Status::Error("render: the cloud has " + std::to_string(cloud.size()) + " points but " +
                         std::to_string(cloud.intensity.size()) + " intensities");
  CAMLOC_RETURN_IF_ERROR(Validate(camera, camera_from_cloud, options));
  const std::vector<Range> ranges = {{0, static_cast<uint32_t>(cloud.size())}};
  RenderResult res = RenderRanges(cloud, ranges, static_cast<int64_t>(cloud.size()), camera,
                                  camera_from_cloud, options);
  res.tiles_tested = 0;
  return res;
}

}  // namespace camloc::render
