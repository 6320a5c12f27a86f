#include "core/sim/world.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/sim/random.h"

namespace camloc::sim {
namespace {
using V3 = Eigen::Vector3f;
constexpr float kPi = 3.14159265358979f;
constexpr float kPaintZ = 0.004f;  // markings float 4 mm above the floor

const Eigen::Vector3f kPalette[] = {
    {0.80f, 0.80f, 0.82f}, {0.05f, 0.05f, 0.06f}, {0.45f, 0.46f, 0.48f}, {0.60f, 0.05f, 0.04f},
    {0.05f, 0.12f, 0.40f}, {0.70f, 0.70f, 0.65f}, {0.15f, 0.30f, 0.15f}, {0.75f, 0.45f, 0.05f},
    {0.25f, 0.22f, 0.20f}, {0.55f, 0.60f, 0.70f}};
}  // namespace

int CarPaletteSize() { return static_cast<int>(sizeof(kPalette) / sizeof(kPalette[0])); }
Eigen::Vector3f CarPaletteColor(int i) { return kPalette[((i % CarPaletteSize()) + CarPaletteSize()) % CarPaletteSize()]; }

const char* MaterialName(Material m) {
  static const char* names[] = {"floor", "wall", "ceiling", "pillar", "beam", "pipe", "light",
                                "paint_white", "paint_yellow", "sign_number", "sign_exit",
                                "car_body", "car_glass", "car_tire", "ramp"};
  const int i = static_cast<int>(m);
  return i >= 0 && i < static_cast<int>(Material::kCount) ? names[i] : "unknown";
}

// ---------------------------------------------------------------------------- mesh
void TriangleMesh::Append(const TriangleMesh& o) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), o.vertices.begin(), o.vertices.end());
  for (const auto& t : o.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
  material.insert(material.end(), o.material.begin(), o.material.end());
  tag.insert(tag.end(), o.tag.begin(), o.tag.end());
}

void TriangleMesh::AddTriangle(const V3& a, const V3& b, const V3& c, Material m, int32_t t) {
  const int base = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  triangles.emplace_back(base, base + 1, base + 2);
  material.push_back(m);
  tag.push_back(t);
}

void TriangleMesh::AddQuad(const V3& a, const V3& b, const V3& c, const V3& d, Material m, int32_t t) {
  const int base = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  vertices.push_back(d);
  triangles.emplace_back(base, base + 1, base + 2);
  triangles.emplace_back(base, base + 2, base + 3);
  material.push_back(m);
  material.push_back(m);
  tag.push_back(t);
  tag.push_back(t);
}

void TriangleMesh::AddOrientedBox(const V3& c, const V3& h, float yaw, Material m, int32_t t) {
  const float cs = std::cos(yaw), sn = std::sin(yaw);
  V3 p[8];
  for (int i = 0; i < 8; ++i) {
    const V3 l((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    p[i] = c + V3(cs * l.x() - sn * l.y(), sn * l.x() + cs * l.y(), l.z());
  }
  // Faces wound counter-clockwise seen from outside.
  AddQuad(p[0], p[2], p[3], p[1], m, t);  // bottom (-z)
  AddQuad(p[4], p[5], p[7], p[6], m, t);  // top (+z)
  AddQuad(p[0], p[1], p[5], p[4], m, t);  // -y
  AddQuad(p[2], p[6], p[7], p[3], m, t);  // +y
  AddQuad(p[0], p[4], p[6], p[2], m, t);  // -x
  AddQuad(p[1], p[3], p[7], p[5], m, t);  // +x
}

void TriangleMesh::AddBox(const V3& lo, const V3& hi, Material m, int32_t t) {
  AddOrientedBox(0.5f * (lo + hi), 0.5f * (hi - lo), 0.0f, m, t);
}

void TriangleMesh::AddCylinder(const V3& p0, const V3& p1, float r, int segments, Material m, int32_t t) {
  const V3 axis = (p1 - p0).normalized();
  V3 u = std::abs(axis.z()) < 0.9f ? axis.cross(V3::UnitZ()) : axis.cross(V3::UnitX());
  u.normalize();
  const V3 v = axis.cross(u);
  for (int s = 0; s < segments; ++s) {
    const float a0 = 2 * kPi * s / segments, a1 = 2 * kPi * (s + 1) / segments;
    const V3 d0 = r * (std::cos(a0) * u + std::sin(a0) * v);
    const V3 d1 = r * (std::cos(a1) * u + std::sin(a1) * v);
    AddQuad(p0 + d0, p0 + d1, p1 + d1, p1 + d0, m, t);
    AddTriangle(p0, p0 + d1, p0 + d0, m, t);
    AddTriangle(p1, p1 + d0, p1 + d1, m, t);
  }
}

double TriangleMesh::SurfaceArea() const {
  double a = 0;
  for (const auto& t : triangles)
    a += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).cast<double>().norm();
  return a;
}

// ---------------------------------------------------------------------------- options
GarageOptions GarageOptions::Tiny() {
  GarageOptions o;
  o.min_width_m = o.max_width_m = 32;
  o.min_depth_m = o.max_depth_m = 24;
  return o;
}

GarageOptions GarageOptions::Demo() {
  GarageOptions o;
  o.min_width_m = 48;
  o.max_width_m = 64;
  o.min_depth_m = o.max_depth_m = 40;
  return o;
}

Status GarageOptions::Check() const {
  std::ostringstream e;
  auto range = [&e](const char* name, double lo, double hi, double min_allowed) {
    if (!(std::isfinite(lo) && std::isfinite(hi)) || lo > hi || lo < min_allowed)
      e << name << ": expected " << min_allowed << " <= min <= max, got [" << lo << ", " << hi << "]; ";
  };
  range("garage width (m)", min_width_m, max_width_m, 20.0);
  range("garage depth (m)", min_depth_m, max_depth_m, 20.0);
  range("pillar spacing (m)", min_pillar_spacing_m, max_pillar_spacing_m, 5.0);
  range("ceiling height (m)", min_height_m, max_height_m, 2.2);
  if (!(occupancy >= 0 && occupancy <= 1)) e << "occupancy: expected a fraction in [0, 1], got " << occupancy << "; ";
  const std::string s = e.str();
  return s.empty() ? Status::Ok() : Status::Error("garage options: " + s.substr(0, s.size() - 2));
}

// ---------------------------------------------------------------------------- garage
namespace {

struct Opening {
  float a0, a1, z0, z1;  // along the wall (m) and height range (m)
};

// A wall from (x0,y0) to (x1,y1) (axis-aligned), thickness outward, with openings.
void AddWall(TriangleMesh* mesh, bool along_x, float fixed, float from, float to, float outward,
             float height, std::vector<Opening> openings) {
  std::sort(openings.begin(), openings.end(), [](const Opening& a, const Opening& b) { return a.a0 < b.a0; });
  auto box = [&](float a0, float a1, float z0, float z1) {
    if (a1 - a0 < 1e-3f || z1 - z0 < 1e-3f) return;
    const float w0 = std::min(fixed, fixed + outward), w1 = std::max(fixed, fixed + outward);
    if (along_x)
      mesh->AddBox(V3(a0, w0, z0), V3(a1, w1, z1), Material::kWall);
    else
      mesh->AddBox(V3(w0, a0, z0), V3(w1, a1, z1), Material::kWall);
  };
  float cursor = from;
  for (const auto& o : openings) {
    box(cursor, o.a0, 0, height);
    box(o.a0, o.a1, 0, o.z0);
    box(o.a0, o.a1, o.z1, height);
    cursor = o.a1;
  }
  box(cursor, to, 0, height);
}

void AddFlatPolygon(TriangleMesh* mesh, const std::vector<Eigen::Vector2f>& pts, Material m) {
  for (size_t i = 1; i + 1 < pts.size(); ++i)
    mesh->AddTriangle(V3(pts[0].x(), pts[0].y(), kPaintZ), V3(pts[i].x(), pts[i].y(), kPaintZ),
                      V3(pts[i + 1].x(), pts[i + 1].y(), kPaintZ), m);
}

void AddFloorRect(TriangleMesh* mesh, float x0, float y0, float x1, float y1, Material m) {
  mesh->AddQuad(V3(x0, y0, kPaintZ), V3(x1, y0, kPaintZ), V3(x1, y1, kPaintZ), V3(x0, y1, kPaintZ), m);
}

// A lane arrow on the floor at (x, y) pointing along +x (dir = 1) or -x (dir = -1).
void AddArrow(TriangleMesh* mesh, float x, float y, float dir, Material m) {
  auto P = [&](float a, float b) { return Eigen::Vector2f(x + dir * a, y + b); };
  // Shaft then head; both convex, wound counter-clockwise for dir = +1.
  std::vector<Eigen::Vector2f> shaft = {P(-1.0f, -0.12f), P(0.3f, -0.12f), P(0.3f, 0.12f), P(-1.0f, 0.12f)};
  std::vector<Eigen::Vector2f> head = {P(0.3f, -0.4f), P(1.0f, 0.0f), P(0.3f, 0.4f)};
  if (dir < 0) {
    std::reverse(shaft.begin(), shaft.end());
    std::reverse(head.begin(), head.end());
  }
  AddFlatPolygon(mesh, shaft, m);
  AddFlatPolygon(mesh, head, m);
}

std::string PillarLabel(int i, int k) {
  static const char letters[] = "ABCDEFHLPU";
  std::string s(1, letters[k % 10]);
  s += static_cast<char>('0' + (i / 10) % 10);
  s += static_cast<char>('0' + i % 10);
  return s;
}

}  // namespace

Result<std::shared_ptr<const Garage>> BuildGarage(const GarageOptions& options, uint64_t seed, int index) {
  CAMLOC_RETURN_IF_ERROR(options.Check());
  auto g = std::make_shared<Garage>();
  g->index = index;
  g->seed = seed;
  g->occupancy = options.occupancy;
  Rng rng(HashCombine(seed, 0x6A09E667ull + static_cast<uint64_t>(index)));

  g->spacing_x_m = rng.Uniform(options.min_pillar_spacing_m, options.max_pillar_spacing_m);
  g->spacing_y_m = rng.Uniform(options.min_pillar_spacing_m, options.max_pillar_spacing_m);
  const double want_w = rng.Uniform(options.min_width_m, options.max_width_m);
  const double want_d = rng.Uniform(options.min_depth_m, options.max_depth_m);
  g->cells_x = std::max(3, static_cast<int>(std::lround(want_w / g->spacing_x_m)));
  int ny = std::max(3, static_cast<int>(std::lround(want_d / g->spacing_y_m)));
  if (ny % 2 == 0) ny += (want_d / g->spacing_y_m > ny) ? 1 : -1;  // bays, aisle, ..., bays
  g->cells_y = std::max(3, ny);
  g->width_m = g->cells_x * g->spacing_x_m;
  g->depth_m = g->cells_y * g->spacing_y_m;
  g->height_m = rng.Uniform(options.min_height_m, options.max_height_m);
  g->round_pillars = rng.Bernoulli(0.5);

  const float W = static_cast<float>(g->width_m), D = static_cast<float>(g->depth_m);
  const float H = static_cast<float>(g->height_m);
  const float sx = static_cast<float>(g->spacing_x_m), sy = static_cast<float>(g->spacing_y_m);
  const int nx = g->cells_x, nyc = g->cells_y;
  TriangleMesh& m = g->structure;

  // Cross aisles: the first and last columns, and a middle one in wide garages.
  g->cross_x.push_back(0.5 * sx);
  if (nx >= 8) g->cross_x.push_back((nx / 2 + 0.5) * sx);
  g->cross_x.push_back((nx - 0.5) * sx);
  auto is_cross_column = [&](int i) {
    for (double cx : g->cross_x)
      if (std::abs(cx - (i + 0.5) * sx) < 1e-3) return true;
    return false;
  };
  for (int k = 1; k < nyc; k += 2) g->aisle_y.push_back((k + 0.5) * sy);

  // Ramp: in the first cross-aisle column of the last band, rising towards y = D.
  const float ramp_x0 = 0.8f, ramp_x1 = sx - 0.8f;
  const float ramp_y0 = (nyc - 1) * sy + 0.5f, ramp_y1 = D;

  // Floor and ceiling (with a hole over the ramp's upper half).
  m.AddQuad(V3(0, 0, 0), V3(W, 0, 0), V3(W, D, 0), V3(0, D, 0), Material::kFloor);
  const float ceil_t = 0.3f, hole_y0 = 0.5f * (ramp_y0 + ramp_y1);
  m.AddBox(V3(0, 0, H), V3(W, hole_y0, H + ceil_t), Material::kCeiling);
  m.AddBox(V3(0, hole_y0, H), V3(ramp_x0 - 0.2f, D, H + ceil_t), Material::kCeiling);
  m.AddBox(V3(ramp_x1 + 0.2f, hole_y0, H), V3(W, D, H + ceil_t), Material::kCeiling);

  // The ramp: a sloped slab with parapets.
  {
    const V3 a(ramp_x0, ramp_y0, 0.0f), b(ramp_x1, ramp_y0, 0.0f), c(ramp_x1, ramp_y1, H + ceil_t),
        d(ramp_x0, ramp_y1, H + ceil_t);
    m.AddQuad(a, b, c, d, Material::kRamp);
    for (float x : {ramp_x0 - 0.2f, ramp_x1}) {
      const float x1 = x + 0.2f;
      // Side walls 1 m above the slope: four corners per side.
      const V3 p0(x, ramp_y0, 0), p1(x, ramp_y1, 0), p2(x, ramp_y1, H + ceil_t + 1.0f), p3(x, ramp_y0, 1.0f);
      const V3 q0(x1, ramp_y0, 0), q1(x1, ramp_y1, 0), q2(x1, ramp_y1, H + ceil_t + 1.0f), q3(x1, ramp_y0, 1.0f);
      m.AddQuad(p0, p3, p2, p1, Material::kWall);
      m.AddQuad(q0, q1, q2, q3, Material::kWall);
      m.AddQuad(p3, q3, q2, p2, Material::kWall);
      m.AddQuad(p0, q0, q3, p3, Material::kWall);
    }
  }

  // Perimeter walls with openings (windows or entrances between two pillars).
  const float wall_t = 0.3f;
  std::vector<Opening> south, north, west, east;
  north.push_back({ramp_x0, ramp_x1, 0.0f, H + 2.0f});  // the ramp leaves through the north wall
  const int n_openings = rng.UniformInt(2, 3);
  std::vector<Eigen::Vector2f> opening_centres;  // for exit signs
  for (int o = 0; o < n_openings; ++o) {
    const bool long_wall = rng.Bernoulli(0.7);
    const bool entrance = rng.Bernoulli(0.4);
    const float z0 = entrance ? 0.0f : static_cast<float>(rng.Uniform(0.9, 1.3));
    const float z1 = H - static_cast<float>(rng.Uniform(0.3, 0.6));
    if (long_wall) {
      const int cell = rng.UniformInt(1, nx - 2);
      const float a0 = cell * sx + 0.8f, a1 = (cell + 1) * sx - 0.8f;
      auto& list = rng.Bernoulli(0.5) ? south : north;
      bool clash = false;
      for (const auto& q : list) clash |= !(a1 < q.a0 || a0 > q.a1);
      if (clash) continue;
      list.push_back({a0, a1, z0, z1});
      opening_centres.emplace_back(0.5f * (a0 + a1), &list == &south ? 0.0f : D);
    } else {
      const int cell = rng.UniformInt(0, nyc - 2);
      const float a0 = cell * sy + 0.8f, a1 = (cell + 1) * sy - 0.8f;
      const bool is_east = rng.Bernoulli(0.5);
      (is_east ? east : west).push_back({a0, a1, z0, z1});
      opening_centres.emplace_back(is_east ? W : 0.0f, 0.5f * (a0 + a1));
    }
  }
  AddWall(&m, true, 0.0f, -wall_t, W + wall_t, -wall_t, H + ceil_t, south);
  AddWall(&m, true, D, -wall_t, W + wall_t, wall_t, H + ceil_t, north);
  AddWall(&m, false, 0.0f, 0.0f, D, -wall_t, H + ceil_t, west);
  AddWall(&m, false, W, 0.0f, D, wall_t, H + ceil_t, east);

  // Pillars with numbered signs on the faces that look along y.
  const float pr = g->round_pillars ? static_cast<float>(rng.Uniform(0.28, 0.36))
                                    : static_cast<float>(rng.Uniform(0.27, 0.35));
  for (int k = 0; k <= nyc; ++k) {
    for (int i = 0; i <= nx; ++i) {
      const float x = i * sx, y = k * sy;
      if (i == 0 && k == nyc) continue;  // the ramp corner
      if (g->round_pillars)
        m.AddCylinder(V3(x, y, 0), V3(x, y, H), pr, 16, Material::kPillar);
      else
        m.AddBox(V3(x - pr, y - pr, 0), V3(x + pr, y + pr, H), Material::kPillar);
      const bool on_wall = (i == 0 || i == nx || k == 0 || k == nyc);
      for (int side : {-1, 1}) {
        if ((k == 0 && side < 0) || (k == nyc && side > 0)) continue;
        if (on_wall && (i == 0 || i == nx)) continue;
        const float sw = 0.46f, sh = 0.34f, zt = 2.05f;
        const float off = pr + 0.006f;
        Sign s;
        s.text = PillarLabel(i, k);
        s.width_m = sw;
        s.height_m = sh;
        s.v_axis = V3(0, 0, -1);
        s.u_axis = V3(side > 0 ? -1.0f : 1.0f, 0, 0);  // reads left to right seen from outside
        s.origin = V3(x - s.u_axis.x() * 0.5f * sw, y + side * off, zt);
        const int tag = static_cast<int>(g->signs.size());
        const V3 o = s.origin, u = s.u_axis * sw, v = s.v_axis * sh;
        if (side > 0)
          m.AddQuad(o, o + v, o + u + v, o + u, Material::kSignNumber, tag);
        else
          m.AddQuad(o, o + u, o + u + v, o + v, Material::kSignNumber, tag);
        g->signs.push_back(s);
      }
    }
  }

  // Beams under the ceiling along both grid directions.
  for (int k = 0; k <= nyc; ++k)
    m.AddBox(V3(0, k * sy - 0.2f, H - 0.5f), V3(W, k * sy + 0.2f, H), Material::kBeam);
  for (int i = 0; i <= nx; ++i)
    m.AddBox(V3(i * sx - 0.18f, 0, H - 0.42f), V3(i * sx + 0.18f, D, H - 0.001f), Material::kBeam);

  // Pipes (tag 0: grey metal, 1: red sprinkler main).
  const int n_pipes = rng.UniformInt(2, 4);
  for (int p = 0; p < n_pipes; ++p) {
    const float r = static_cast<float>(rng.Uniform(0.05, 0.14));
    const float z = H - 0.6f - r - static_cast<float>(rng.Uniform(0.0, 0.15));
    const int band = 1 + 2 * rng.UniformInt(0, (nyc - 3) / 2);
    const float y = band * sy + static_cast<float>(rng.Uniform(0.6, 1.6)) * (rng.Bernoulli(0.5) ? 1 : -1) +
                    (rng.Bernoulli(0.5) ? sy : 0.0f);
    m.AddCylinder(V3(0.0f, y, z), V3(W, y, z), r, 10, Material::kPipe, rng.Bernoulli(0.4) ? 1 : 0);
  }
  {
    const float x = static_cast<float>(g->cross_x.back()) + 1.8f;
    m.AddCylinder(V3(x, 0, H - 0.75f), V3(x, D, H - 0.75f), 0.09f, 10, Material::kPipe, 1);
  }

  // Light fixtures: tubes along the aisles every ~4 m, across cross aisles, one per bay cell.
  auto add_light = [&](float x, float y, bool along_x) {
    const float hx = along_x ? 0.6f : 0.1f, hy = along_x ? 0.1f : 0.6f;
    const int tag = static_cast<int>(g->lights.size());
    m.AddBox(V3(x - hx, y - hy, H - 0.1f), V3(x + hx, y + hy, H - 0.001f), Material::kLightFixture, tag);
    g->lights.push_back({V3(x, y, H - 0.18f), 1.0f});
  };
  const float x_start = static_cast<float>(g->cross_x.front()), x_end = static_cast<float>(g->cross_x.back());
  for (double ay : g->aisle_y)
    for (float x = x_start + 2.0f; x < x_end - 1.0f; x += 4.0f) add_light(x, static_cast<float>(ay), true);
  for (double cx : g->cross_x)
    for (float y = 2.0f; y < D - 1.0f; y += 4.0f) {
      bool near_aisle = false;
      for (double ay : g->aisle_y) near_aisle |= std::abs(y - ay) < 1.5;
      if (near_aisle) continue;
      if (cx < sx && y > ramp_y0 - 0.5f) continue;  // over the ramp
      add_light(static_cast<float>(cx), y, false);
    }

  // Bays, painted lines, arrows, and the lights over the bays.
  for (int k = 0; k < nyc; k += 2) {
    const bool first = (k == 0), last = (k == nyc - 1);
    for (int i = 0; i < nx; ++i) {
      if (is_cross_column(i)) continue;
      const float x0 = i * sx, y0 = k * sy, y1 = (k + 1) * sy;
      add_light(x0 + 0.5f * sx, y0 + 0.5f * sy, true);
      // Rows: the lower one faces the aisle below (yaw -pi/2), the upper the aisle above.
      struct Row { float ya, yb, yaw; };
      std::vector<Row> rows;
      const float depth = std::min(5.0f, 0.5f * sy + 0.6f);
      if (!first) rows.push_back({y0, y0 + depth, -0.5f * kPi});
      if (!last) rows.push_back({y1 - depth, y1, 0.5f * kPi});
      const int per_cell = 3;
      const float bw = sx / per_cell;
      for (const Row& r : rows) {
        for (int b = 0; b < per_cell; ++b) {
          ParkingBay bay;
          bay.centre = Eigen::Vector2f(x0 + (b + 0.5f) * bw, 0.5f * (r.ya + r.yb));
          bay.yaw = r.yaw;
          bay.width_m = bw;
          bay.depth_m = r.yb - r.ya;
          g->bays.push_back(bay);
        }
        for (int b = 0; b <= per_cell; ++b) {
          const float lx = x0 + b * bw;
          AddFloorRect(&m, lx - 0.06f, r.ya + 0.3f, lx + 0.06f, r.yb - 0.3f, Material::kPaintWhite);
        }
      }
      // The line between back-to-back rows, or the walkway line by a wall.
      if (rows.size() == 2)
        AddFloorRect(&m, x0, 0.5f * (y0 + y1) - 0.05f, x0 + sx, 0.5f * (y0 + y1) + 0.05f, Material::kPaintWhite);
      else {
        const float yl = first ? y1 - depth - 0.2f : y0 + depth + 0.2f;
        AddFloorRect(&m, x0, yl - 0.08f, x0 + sx, yl + 0.08f, Material::kPaintYellow);
      }
    }
  }
  for (double ay : g->aisle_y) {
    for (float x = x_start + 6.0f; x < x_end - 4.0f; x += 16.0f) {
      AddArrow(&m, x, static_cast<float>(ay) - 1.6f, 1.0f, Material::kPaintWhite);
      AddArrow(&m, x + 8.0f, static_cast<float>(ay) + 1.6f, -1.0f, Material::kPaintWhite);
    }
    // Dashed centre line.
    for (float x = x_start + 3.0f; x < x_end - 3.0f; x += 3.0f)
      AddFloorRect(&m, x, static_cast<float>(ay) - 0.06f, x + 1.5f, static_cast<float>(ay) + 0.06f,
                   Material::kPaintYellow);
  }

  // Exit signs hanging under the ceiling near each opening and at the ramp.
  opening_centres.emplace_back(0.5f * (ramp_x0 + ramp_x1), ramp_y0 - 1.0f);
  for (const auto& c : opening_centres) {
    const float x = std::clamp(c.x(), 1.0f, W - 1.0f), y = std::clamp(c.y(), 1.0f, D - 1.0f);
    const bool faces_y = (c.y() <= 0.0f || c.y() >= D || std::abs(c.y() - (ramp_y0 - 1.0f)) < 1e-3f);
    const float zt = H - 0.12f, sh = 0.28f, sw = 0.9f;
    const int tag = static_cast<int>(g->signs.size());
    Sign s;
    s.exit = true;
    s.text = "EXIT";
    s.width_m = sw;
    s.height_m = sh;
    s.v_axis = V3(0, 0, -1);
    if (faces_y) {
      // A thin box across x; both big faces show the sign.
      m.AddBox(V3(x - 0.5f * sw, y - 0.03f, zt - sh), V3(x + 0.5f * sw, y + 0.03f, zt), Material::kSignExit, tag);
      s.u_axis = V3(1, 0, 0);
      s.origin = V3(x - 0.5f * sw, y, zt);
    } else {
      m.AddBox(V3(x - 0.03f, y - 0.5f * sw, zt - sh), V3(x + 0.03f, y + 0.5f * sw, zt), Material::kSignExit, tag);
      s.u_axis = V3(0, 1, 0);
      s.origin = V3(x, y - 0.5f * sw, zt);
    }
    g->signs.push_back(s);
  }
  return std::shared_ptr<const Garage>(g);
}

// ---------------------------------------------------------------------------- times
CollectionTime MakeCollectionTime(const Garage& garage, int t) {
  CollectionTime c;
  c.index = t;
  c.seed = HashOf(garage.seed, static_cast<uint64_t>(garage.index), 0x3C6EF372ull + static_cast<uint64_t>(t));
  if (t == 0) {
    c.daylight = 0.6;  // the survey ran in daylight, all fixtures on
    return c;
  }
  Rng rng(c.seed);
  c.lights_off_fraction = rng.Uniform(0.1, 0.45);
  c.exposure = rng.Uniform(0.7, 1.35);
  c.gain = rng.Uniform(1.0, 2.0);
  c.color_temperature_k = rng.Uniform(3000, 6500);
  c.ambient = rng.Uniform(0.03, 0.09);
  c.daylight = rng.Bernoulli(0.5) ? rng.Uniform(1.0, 3.0) : rng.Uniform(0.0, 0.1);
  c.noise_sigma = rng.Uniform(0.006, 0.02);
  c.car_change_fraction = rng.Uniform(0.25, 0.5);
  return c;
}

// ---------------------------------------------------------------------------- cars
namespace {

void AddCar(TriangleMesh* mesh, const ParkingBay& bay, const ParkedCar& car) {
  // Car frame: a along the car (front +), b across, on the floor. Sizes per body type.
  struct Body { float length, width, lower_z0, lower_z1, cabin_len, cabin_z1, cabin_off; float wheel_r; };
  static const Body kBodies[] = {
      {4.6f, 1.80f, 0.28f, 0.95f, 2.5f, 1.45f, -0.2f, 0.32f},   // sedan
      {4.1f, 1.75f, 0.28f, 0.95f, 2.3f, 1.50f, -0.45f, 0.31f},  // hatchback
      {4.7f, 1.90f, 0.38f, 1.10f, 2.9f, 1.75f, -0.35f, 0.38f},  // SUV
      {4.9f, 1.95f, 0.33f, 1.15f, 3.6f, 2.05f, -0.55f, 0.34f},  // van
  };
  const Body& b = kBodies[car.body % 4];
  const float s = car.scale;
  const float dir_yaw = bay.yaw + (car.nose_in ? kPi : 0.0f) + car.yaw_offset;
  const float ca = std::cos(bay.yaw), sa = std::sin(bay.yaw);
  // Offsets along and across the bay's axis.
  const V3 centre(bay.centre.x() + ca * car.along_m - sa * car.across_m,
                  bay.centre.y() + sa * car.along_m + ca * car.across_m, 0.0f);
  const float cy = std::cos(dir_yaw), sy = std::sin(dir_yaw);
  auto at = [&](float a, float bb, float z) { return V3(centre.x() + cy * a - sy * bb, centre.y() + sy * a + cy * bb, z); };
  const int color = car.color;
  const float L = b.length * s, Wd = b.width * s;
  mesh->AddOrientedBox(at(0, 0, 0.5f * (b.lower_z0 + b.lower_z1) * s),
                       V3(0.5f * L, 0.5f * Wd, 0.5f * (b.lower_z1 - b.lower_z0) * s), dir_yaw, Material::kCarBody, color);
  const float cab_h = (b.cabin_z1 - b.lower_z1) * s;
  const float glass_h = cab_h * 0.8f;
  mesh->AddOrientedBox(at(b.cabin_off * s, 0, b.lower_z1 * s + 0.5f * glass_h),
                       V3(0.5f * b.cabin_len * s, 0.5f * Wd * 0.92f, 0.5f * glass_h), dir_yaw, Material::kCarGlass);
  mesh->AddOrientedBox(at(b.cabin_off * s, 0, b.lower_z1 * s + glass_h + 0.5f * (cab_h - glass_h)),
                       V3(0.5f * b.cabin_len * s * 0.97f, 0.5f * Wd * 0.94f, 0.5f * (cab_h - glass_h)), dir_yaw,
                       Material::kCarBody, color);
  const float wr = b.wheel_r * s, wa = 0.5f * L - 0.85f * s, wb = 0.5f * Wd - 0.12f;
  for (float a : {-wa, wa})
    for (float sb : {-1.0f, 1.0f}) {
      const V3 p0 = at(a, sb * (wb - 0.1f), wr), p1 = at(a, sb * (wb + 0.13f), wr);
      mesh->AddCylinder(p0, p1, wr, 10, Material::kCarTire);
    }
}

ParkedCar RandomCar(Rng& rng, int bay) {
  ParkedCar c;
  c.bay = bay;
  const double r = rng.Uniform();
  c.body = r < 0.4 ? 0 : r < 0.65 ? 1 : r < 0.9 ? 2 : 3;
  c.color = rng.UniformInt(0, CarPaletteSize() - 1);
  c.along_m = static_cast<float>(rng.Uniform(-0.25, 0.35));
  c.across_m = static_cast<float>(rng.Uniform(-0.2, 0.2));
  c.yaw_offset = static_cast<float>(rng.Uniform(-0.05, 0.05));
  c.scale = static_cast<float>(rng.Uniform(0.94, 1.05));
  c.nose_in = rng.Bernoulli(0.7);
  return c;
}

}  // namespace

World BuildWorld(std::shared_ptr<const Garage> garage, const CollectionTime& time) {
  CAMLOC_CHECK(garage != nullptr);
  World w;
  w.garage = garage;
  w.time = time;
  // Base occupancy (time 0) from the garage seed; later times change a fraction of bays.
  Rng base(HashCombine(garage->seed, 0xBB67AE85ull + static_cast<uint64_t>(garage->index)));
  std::vector<int> occupant(garage->bays.size(), -1);
  std::vector<ParkedCar> cars;
  for (size_t b = 0; b < garage->bays.size(); ++b) {
    const bool occupied = base.Bernoulli(garage->occupancy);
    ParkedCar c = RandomCar(base, static_cast<int>(b));
    if (occupied) cars.push_back(c);
  }
  if (time.index > 0) {
    Rng rng(HashCombine(time.seed, 0xA54FF53Aull));
    std::vector<ParkedCar> changed;
    std::vector<uint8_t> taken(garage->bays.size(), 0);
    for (const auto& c : cars) taken[c.bay] = 1;
    for (const auto& c : cars) {
      if (!rng.Bernoulli(time.car_change_fraction)) {
        changed.push_back(c);
        continue;
      }
      const double r = rng.Uniform();
      if (r < 0.4) {  // removed
        taken[c.bay] = 0;
      } else if (r < 0.7) {  // another car in the same bay
        changed.push_back(RandomCar(rng, c.bay));
      } else {  // moved a little (re-parked)
        ParkedCar m = c;
        m.along_m = static_cast<float>(rng.Uniform(-0.3, 0.4));
        m.across_m = static_cast<float>(rng.Uniform(-0.25, 0.25));
        m.yaw_offset = static_cast<float>(rng.Uniform(-0.06, 0.06));
        changed.push_back(m);
      }
    }
    for (size_t b = 0; b < garage->bays.size(); ++b)
      if (!taken[b] && rng.Bernoulli(0.5 * time.car_change_fraction)) changed.push_back(RandomCar(rng, static_cast<int>(b)));
    std::sort(changed.begin(), changed.end(), [](const ParkedCar& a, const ParkedCar& b) { return a.bay < b.bay; });
    cars = std::move(changed);
  }
  w.cars = cars;
  w.mesh = garage->structure;
  for (const auto& c : w.cars) AddCar(&w.mesh, garage->bays[c.bay], c);

  w.light_on.assign(garage->lights.size(), 1);
  if (time.lights_off_fraction > 0) {
    Rng rng(HashCombine(time.seed, 0x510E527Full));
    for (auto& on : w.light_on) on = rng.Bernoulli(time.lights_off_fraction) ? 0 : 1;
  }
  return w;
}

}  // namespace camloc::sim
