// Ray casting against a triangle mesh, backed by Embree (kept private to ray_scene.cc).
// Thread-safe after construction: any number of threads may trace at once.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>

#include "core/base/status.h"
#include "core/sim/world.h"

namespace camloc::sim {

struct RayHit {
  float t = std::numeric_limits<float>::infinity();  // distance along the unit direction, metres
  int triangle = -1;                                  // index into the mesh, -1 = miss
  Eigen::Vector3f normal{0, 0, 0};                    // unit geometric normal (not oriented)
  bool hit() const { return triangle >= 0; }
};

class RayScene {
 public:
  // Builds the acceleration structure. Fails (rather than throws) when Embree cannot
  // start or the mesh has no triangles.
  static Result<std::shared_ptr<RayScene>> Build(const TriangleMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Closest hits of n rays (unit directions), nearest distance t_min, farthest t_max.
  // Traces 16-wide packets (rtcIntersect16).
  void Intersect(const Eigen::Vector3f* origins, const Eigen::Vector3f* dirs, int n, float t_min,
                 float t_max, RayHit* hits) const;
  // occluded[i] = 1 when something lies on ray i within (t_min, t_max[i]) (rtcOccluded16).
  void Occluded(const Eigen::Vector3f* origins, const Eigen::Vector3f* dirs, const float* t_max,
                int n, float t_min, uint8_t* occluded) const;
  // One ray at a time (rtcIntersect1), for comparison in the benchmark.
  RayHit IntersectOne(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_max) const;

  size_t num_triangles() const { return num_triangles_; }

 private:
  RayScene();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  size_t num_triangles_ = 0;
};

}  // namespace camloc::sim
