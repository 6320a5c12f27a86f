// Surface appearance of the garage: procedural albedo textures evaluated at hit points
// (concrete noise, stains, paint wear, hazard stripes, sign glyphs), self-emission, and the
// LiDAR reflectivity (paint and signs reflect more than concrete, glass and tyres little).
#pragma once

#include <Eigen/Core>

#include "core/sim/world.h"

namespace camloc::sim {

struct SurfaceSample {
  Eigen::Vector3f albedo{0, 0, 0};    // linear RGB in [0, 1]
  Eigen::Vector3f emission{0, 0, 0};  // linear RGB radiance (relative units)
  float reflectivity = 0;             // LiDAR reflectivity in [0, 1]
};

// `triangle` indexes world.mesh; p is the hit point (world, metres), n the unit normal.
SurfaceSample SampleSurface(const World& world, int triangle, const Eigen::Vector3f& p,
                            const Eigen::Vector3f& n);

// Only the LiDAR reflectivity (cheaper: no colour texture).
float SurfaceReflectivity(const World& world, int triangle, const Eigen::Vector3f& p);

// RGB of a black body at `kelvin`, normalised to a maximum of 1 (approximation).
Eigen::Vector3f ColorTemperatureRgb(double kelvin);

// Value noise in [0, 1] at p (period 1 m / frequency), fractal sum of `octaves`.
float ValueNoise(const Eigen::Vector3f& p);
float Fbm(const Eigen::Vector3f& p, int octaves);

}  // namespace camloc::sim
