// The procedural parking garage of the simulator.
//
// Frames and units: the world frame has its origin at a floor corner of the garage, x along
// its width, y along its depth, z up; metres. The floor is z = 0, the ceiling z = height_m.
//
// A Garage is the static structure drawn from one seed (floor, walls with openings, pillar
// grid, ramp, beams, pipes, light fixtures, painted bays, lane arrows, signs) plus the bays
// and the driving graph. A CollectionTime (the "T" of SPDT) describes what changes between
// visits: parked cars, lights on or off, exposure, colour temperature, daylight through the
// openings, sensor noise. A World is a garage at one collection time, ready to ray-trace.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/base/status.h"

namespace camloc::sim {

enum class Material : uint8_t {
  kFloor, kWall, kCeiling, kPillar, kBeam, kPipe, kLightFixture, kPaintWhite, kPaintYellow,
  kSignNumber, kSignExit, kCarBody, kCarGlass, kCarTire, kRamp, kCount
};
const char* MaterialName(Material m);

// Triangle soup with a material and a tag per triangle. The tag is the sign index for
// signs, the light index for fixtures, the car colour index for car bodies, else -1.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;   // world frame, metres
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices
  std::vector<Material> material;          // per triangle
  std::vector<int32_t> tag;                // per triangle

  size_t num_triangles() const { return triangles.size(); }
  void Append(const TriangleMesh& other);
  void AddTriangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                   Material m, int32_t tag = -1);
  // Quad a-b-c-d (in order around its edge), two triangles.
  void AddQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
               const Eigen::Vector3f& d, Material m, int32_t tag = -1);
  // Axis-aligned box.
  void AddBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, Material m, int32_t tag = -1);
  // Box of half sizes `half` centred at `centre`, turned by `yaw` (rad) about z.
  void AddOrientedBox(const Eigen::Vector3f& centre, const Eigen::Vector3f& half, float yaw,
                      Material m, int32_t tag = -1);
  // Closed cylinder between the centres of its end caps.
  void AddCylinder(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1, float radius,
                   int segments, Material m, int32_t tag = -1);
  double SurfaceArea() const;  // m^2
};

// A point light under a ceiling fixture.
struct Light {
  Eigen::Vector3f position;  // world, metres
  float power = 1.0f;        // relative
};

// A flat sign: a rectangle spanned by u_axis (left to right) and v_axis (top to bottom),
// unit vectors, starting at `origin` (its top-left corner).
struct Sign {
  Eigen::Vector3f origin, u_axis, v_axis;
  float width_m = 0, height_m = 0;
  std::string text;  // drawn with seven-segment glyphs (digits, A-F, H, L, P, U, dash)
  bool exit = false; // an emergency-exit sign (green, lit) rather than a pillar number
};

// A parking bay: its centre on the floor, its long axis (the direction a parked car
// points) and its size.
struct ParkingBay {
  Eigen::Vector2f centre;
  float yaw = 0;            // rad, direction of the bay's long axis (towards the aisle)
  float width_m = 2.5f, depth_m = 5.0f;
};

struct GarageOptions {
  double min_width_m = 40, max_width_m = 120;   // along x
  double min_depth_m = 30, max_depth_m = 80;    // along y
  double min_pillar_spacing_m = 7.5, max_pillar_spacing_m = 8.5;
  double min_height_m = 2.7, max_height_m = 3.2;
  double occupancy = 0.65;                      // fraction of bays with a car at time 0

  // A small garage for tests (about 24 m x 24 m).
  static GarageOptions Tiny();
  // The demo size (about 48-64 m x 40 m).
  static GarageOptions Demo();
  Status Check() const;
};

struct Garage {
  int index = 0;
  uint64_t seed = 0;
  double width_m = 0, depth_m = 0, height_m = 0;
  double spacing_x_m = 0, spacing_y_m = 0;  // pillar grid
  int cells_x = 0, cells_y = 0;             // grid cells; pillars at the cell corners
  bool round_pillars = false;
  double occupancy = 0.65;

  TriangleMesh structure;  // everything but the cars
  std::vector<Light> lights;
  std::vector<Sign> signs;
  std::vector<ParkingBay> bays;

  // The driving graph: aisles along x at y = aisle_y[a] from x = cross_x.front() to
  // cross_x.back(), joined by cross aisles along y at x = cross_x[c].
  std::vector<double> aisle_y;
  std::vector<double> cross_x;
};

// Draws garage `index` of the data set from `seed`.
Result<std::shared_ptr<const Garage>> BuildGarage(const GarageOptions& options, uint64_t seed,
                                                  int index = 0);

struct CollectionTime {
  int index = 0;                     // 0: the survey time
  uint64_t seed = 0;
  double lights_off_fraction = 0;    // of the fixtures
  double exposure = 1.0;             // multiplies the radiance
  double gain = 1.0;                 // multiplies the signal and its noise
  double color_temperature_k = 4300; // of the fixtures
  double ambient = 0.06;             // uniform ambient radiance (relative)
  double daylight = 0.0;             // radiance seen through openings (0 = night)
  double noise_sigma = 0.01;         // read noise, fraction of full scale
  double car_change_fraction = 0;    // bays whose car is removed, added or swapped
};

// Time 0 is the survey: every light on, the base occupancy. Later times differ by a
// draw from (garage seed, t).
CollectionTime MakeCollectionTime(const Garage& garage, int t);

struct ParkedCar {
  int bay = 0;
  int body = 0;   // 0 sedan, 1 hatchback, 2 SUV, 3 van
  int color = 0;  // index into kCarPalette
  float along_m = 0, across_m = 0, yaw_offset = 0, scale = 1;
  bool nose_in = true;
};

struct World {
  std::shared_ptr<const Garage> garage;
  CollectionTime time;
  std::vector<ParkedCar> cars;
  std::vector<uint8_t> light_on;  // per garage light
  TriangleMesh mesh;              // structure + cars
};

World BuildWorld(std::shared_ptr<const Garage> garage, const CollectionTime& time);

// Number of car paint colours and their linear RGB albedo.
int CarPaletteSize();
Eigen::Vector3f CarPaletteColor(int index);

}  // namespace camloc::sim
