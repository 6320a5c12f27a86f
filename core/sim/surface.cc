#include "core/sim/surface.h"

#include <algorithm>
#include <cmath>

#include "core/sim/random.h"

namespace camloc::sim {
namespace {
using V3 = Eigen::Vector3f;

inline float Hash3(int x, int y, int z) {
  uint64_t h = Mix64(static_cast<uint64_t>(static_cast<uint32_t>(x)) * 0x9E3779B1ull ^
                     (static_cast<uint64_t>(static_cast<uint32_t>(y)) << 21) ^
                     (static_cast<uint64_t>(static_cast<uint32_t>(z)) << 42));
  return static_cast<float>(h >> 40) * (1.0f / 16777216.0f);
}
inline float Smooth(float t) { return t * t * (3 - 2 * t); }
inline float Lerp(float a, float b, float t) { return a + (b - a) * t; }
inline float Fract(float x) { return x - std::floor(x); }

// Seven-segment glyphs: bits a b c d e f g (a = top, clockwise, g = middle).
int GlyphBits(char c) {
  switch (c) {
    case '0': return 0b1111110; case '1': return 0b0110000; case '2': return 0b1101101;
    case '3': return 0b1111001; case '4': return 0b0110011; case '5': return 0b1011011;
    case '6': return 0b1011111; case '7': return 0b1110000; case '8': return 0b1111111;
    case '9': return 0b1111011; case 'A': return 0b1110111; case 'B': return 0b0011111;
    case 'C': return 0b1001110; case 'D': return 0b0111101; case 'E': return 0b1001111;
    case 'F': return 0b1000111; case 'H': case 'X': return 0b0110111; case 'L': return 0b0001110;
    case 'P': return 0b1100111; case 'U': return 0b0111110; case 'I': return 0b0110000;
    case 'T': return 0b1110000; case '-': return 0b0000001;
    default: return 0;
  }
}

// True when (x, y) in the glyph cell [0,1]^2 (y down) is inked.
bool GlyphInk(char c, float x, float y) {
  const int bits = GlyphBits(c);
  const float t = 0.16f;
  auto seg_h = [&](float yc) { return std::abs(y - yc) < t * 0.5f && x > t * 0.5f && x < 1 - t * 0.5f; };
  auto seg_v = [&](float xc, float y0, float y1) { return std::abs(x - xc) < t * 0.5f && y > y0 && y < y1; };
  if ((bits & 0b1000000) && seg_h(t * 0.5f)) return true;
  if ((bits & 0b0100000) && seg_v(1 - t * 0.5f, 0, 0.5f)) return true;
  if ((bits & 0b0010000) && seg_v(1 - t * 0.5f, 0.5f, 1)) return true;
  if ((bits & 0b0001000) && seg_h(1 - t * 0.5f)) return true;
  if ((bits & 0b0000100) && seg_v(t * 0.5f, 0.5f, 1)) return true;
  if ((bits & 0b0000010) && seg_v(t * 0.5f, 0, 0.5f)) return true;
  if ((bits & 0b0000001) && seg_h(0.5f)) return true;
  return false;
}

// Ink of a sign's text at sign coordinates (u, v) in metres from its top-left corner.
bool SignInk(const Sign& s, float u, float v) {
  const float mx = 0.12f * s.height_m, my = 0.18f * s.height_m;
  const float iw = s.width_m - 2 * mx, ih = s.height_m - 2 * my;
  const int n = static_cast<int>(s.text.size());
  if (n == 0 || iw <= 0 || ih <= 0) return false;
  const float cell = std::min(iw / n, ih * 0.75f);
  const float x0 = mx + 0.5f * (iw - cell * n);
  const float gx = (u - x0) / cell, gy = (v - my) / ih;
  if (gx < 0 || gx >= n || gy < 0 || gy >= 1) return false;
  const int idx = static_cast<int>(gx);
  const float fx = (gx - idx) * 1.25f - 0.125f;  // glyph with side bearings
  if (fx < 0 || fx > 1) return false;
  return GlyphInk(s.text[idx], fx, gy);
}

float Concrete(const V3& p, float base) {
  const float coarse = Fbm(p * 0.8f, 3);
  const float fine = ValueNoise(p * 9.0f);
  return base * (0.78f + 0.32f * coarse + 0.12f * (fine - 0.5f));
}

}  // namespace

float ValueNoise(const V3& p) {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
  const float tx = Smooth(p.x() - fx), ty = Smooth(p.y() - fy), tz = Smooth(p.z() - fz);
  const float c00 = Lerp(Hash3(x, y, z), Hash3(x + 1, y, z), tx);
  const float c10 = Lerp(Hash3(x, y + 1, z), Hash3(x + 1, y + 1, z), tx);
  const float c01 = Lerp(Hash3(x, y, z + 1), Hash3(x + 1, y, z + 1), tx);
  const float c11 = Lerp(Hash3(x, y + 1, z + 1), Hash3(x + 1, y + 1, z + 1), tx);
  return Lerp(Lerp(c00, c10, ty), Lerp(c01, c11, ty), tz);
}

float Fbm(const V3& p, int octaves) {
  float sum = 0, amp = 0.5f, norm = 0;
  V3 q = p;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * ValueNoise(q);
    norm += amp;
    amp *= 0.5f;
    q = q * 2.03f + V3(17.1f, 5.3f, 11.7f);
  }
  return sum / norm;
}

Eigen::Vector3f ColorTemperatureRgb(double kelvin) {
  const double t = std::clamp(kelvin, 1000.0, 40000.0) / 100.0;
  double r, g, b;
  if (t <= 66) {
    r = 255;
    g = 99.4708025861 * std::log(t) - 161.1195681661;
    b = t <= 19 ? 0 : 138.5177312231 * std::log(t - 10) - 305.0447927307;
  } else {
    r = 329.698727446 * std::pow(t - 60, -0.1332047592);
    g = 288.1221695283 * std::pow(t - 60, -0.0755148492);
    b = 255;
  }
  V3 c(static_cast<float>(std::clamp(r, 0.0, 255.0)), static_cast<float>(std::clamp(g, 0.0, 255.0)),
       static_cast<float>(std::clamp(b, 0.0, 255.0)));
  return c / c.maxCoeff();
}

SurfaceSample SampleSurface(const World& world, int triangle, const V3& p, const V3& n) {
  SurfaceSample s;
  const Material m = world.mesh.material[triangle];
  const int tag = world.mesh.tag[triangle];
  switch (m) {
    case Material::kFloor: {
      float c = Concrete(p, 0.36f);
      const float stain = Fbm(p * 0.35f + V3(3.1f, 7.7f, 0), 3);
      if (stain > 0.6f) c *= 1.0f - std::min(0.5f, (stain - 0.6f) * 2.5f);
      s.albedo = V3(c, c * 0.99f, c * 0.96f);
      s.reflectivity = 0.18f + 0.06f * (c / 0.36f - 1.0f);
      break;
    }
    case Material::kWall: {
      float c = Concrete(p, 0.55f);
      // Formwork joints every 1.2 m horizontally and 2.4 m vertically... on either axis.
      const float along = std::abs(n.x()) > std::abs(n.y()) ? p.y() : p.x();
      if (Fract(along / 2.4f) < 0.008f || Fract(p.z() / 1.2f) < 0.01f) c *= 0.7f;
      s.albedo = V3(c, c, c * 0.97f);
      s.reflectivity = 0.25f;
      break;
    }
    case Material::kCeiling:
    case Material::kBeam: {
      const float c = Concrete(p, m == Material::kBeam ? 0.5f : 0.45f);
      s.albedo = V3(c, c, c);
      s.reflectivity = 0.22f;
      break;
    }
    case Material::kPillar: {
      if (p.z() > 0.05f && p.z() < 1.0f) {
        const bool yellow = Fract((p.x() + p.y() + p.z()) * 2.5f) < 0.5f;
        s.albedo = yellow ? V3(0.80f, 0.62f, 0.05f) : V3(0.04f, 0.04f, 0.04f);
        s.reflectivity = yellow ? 0.6f : 0.1f;
      } else {
        const float c = Concrete(p, 0.62f);
        s.albedo = V3(c, c, c * 0.98f);
        s.reflectivity = 0.27f;
      }
      break;
    }
    case Material::kPipe:
      s.albedo = tag == 1 ? V3(0.55f, 0.05f, 0.04f) : V3(0.5f, 0.5f, 0.52f);
      s.reflectivity = 0.4f;
      break;
    case Material::kLightFixture: {
      const bool on = tag >= 0 && tag < static_cast<int>(world.light_on.size()) && world.light_on[tag];
      s.albedo = V3(0.85f, 0.85f, 0.85f);
      if (on && n.z() < -0.5f)
        s.emission = 4.0f * ColorTemperatureRgb(world.time.color_temperature_k);
      s.reflectivity = 0.5f;
      break;
    }
    case Material::kPaintWhite:
    case Material::kPaintYellow: {
      const float wear = Fbm(p * 3.0f, 2);
      const V3 paint = m == Material::kPaintWhite ? V3(0.82f, 0.82f, 0.80f) : V3(0.85f, 0.68f, 0.08f);
      const float c = Concrete(p, 0.36f);
      const float k = std::clamp((wear - 0.25f) * 3.0f, 0.0f, 1.0f);
      s.albedo = k * paint + (1 - k) * V3(c, c, c);
      s.reflectivity = 0.2f + 0.55f * k;
      break;
    }
    case Material::kSignNumber:
    case Material::kSignExit: {
      const bool exit = m == Material::kSignExit;
      bool ink = false, border = false;
      if (tag >= 0 && tag < static_cast<int>(world.garage->signs.size())) {
        const Sign& sg = world.garage->signs[tag];
        const V3 d = p - sg.origin;
        const float u = d.dot(sg.u_axis), v = d.dot(sg.v_axis);
        const float b = 0.05f * sg.height_m;
        border = u < b || v < b || u > sg.width_m - b || v > sg.height_m - b;
        ink = SignInk(sg, u, v);
      }
      if (exit) {
        s.albedo = (ink || border) ? V3(0.9f, 0.95f, 0.9f) : V3(0.03f, 0.55f, 0.18f);
        s.emission = 0.8f * s.albedo;
      } else {
        s.albedo = (ink || border) ? V3(0.04f, 0.04f, 0.05f) : V3(0.88f, 0.88f, 0.86f);
      }
      s.reflectivity = 0.9f;
      break;
    }
    case Material::kCarBody: {
      const float v = 0.93f + 0.1f * ValueNoise(p * 4.0f);
      s.albedo = CarPaletteColor(tag) * v;
      s.reflectivity = 0.3f + 0.3f * s.albedo.mean();
      break;
    }
    case Material::kCarGlass:
      s.albedo = V3(0.05f, 0.07f, 0.09f);
      s.reflectivity = 0.05f;
      break;
    case Material::kCarTire:
      s.albedo = V3(0.03f, 0.03f, 0.03f);
      s.reflectivity = 0.05f;
      break;
    case Material::kRamp: {
      float c = Concrete(p, 0.4f);
      const bool stripe = Fract(p.y() / 1.5f) < 0.12f;
      s.albedo = stripe ? V3(0.8f, 0.65f, 0.07f) : V3(c, c, c);
      s.reflectivity = stripe ? 0.65f : 0.2f;
      break;
    }
    default:
      s.albedo = V3(0.5f, 0.5f, 0.5f);
      s.reflectivity = 0.2f;
  }
  return s;
}

float SurfaceReflectivity(const World& world, int triangle, const V3& p) {
  // Same values as SampleSurface without the colour texture where it costs.
  switch (world.mesh.material[triangle]) {
    case Material::kFloor: return 0.18f + 0.04f * (Fbm(p * 0.8f, 2) - 0.5f);
    case Material::kWall: return 0.25f;
    case Material::kCeiling: case Material::kBeam: return 0.22f;
    default: break;
  }
  return SampleSurface(world, triangle, p, V3(0, 0, -1)).reflectivity;
}

}  // namespace camloc::sim
