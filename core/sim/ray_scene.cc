#include "core/sim/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <string>

namespace camloc::sim {

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string error;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene() : impl_(std::make_unique<Impl>()) {}
RayScene::~RayScene() = default;

Result<std::shared_ptr<RayScene>> RayScene::Build(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return Result<std::shared_ptr<RayScene>>::Error("ray scene: the mesh has no triangles");
  std::shared_ptr<RayScene> rs(new RayScene());
  Impl& im = *rs->impl_;
  // One build thread: the BVH, and so the choice between equally near hits, must not
  // depend on scheduling. Tracing runs on the caller's threads anyway.
  im.device = rtcNewDevice("threads=1,set_affinity=0");
  if (!im.device) return Result<std::shared_ptr<RayScene>>::Error("ray scene: cannot create the Embree device");
  rtcSetDeviceErrorFunction(
      im.device,
      [](void* user, RTCError code, const char* str) {
        static_cast<Impl*>(user)->error =
            "embree error " + std::to_string(static_cast<int>(code)) + ": " + (str ? str : "");
      },
      &im);
  im.scene = rtcNewScene(im.device);
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  auto* ix = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), mesh.triangles.size()));
  if (!v || !ix) {
    rtcReleaseGeometry(geom);
    return Result<std::shared_ptr<RayScene>>::Error("ray scene: cannot allocate buffers (" + im.error + ")");
  }
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    std::memcpy(v + 3 * i, mesh.vertices[i].data(), 3 * sizeof(float));
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) ix[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(im.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(im.scene);
  if (!im.error.empty()) return Result<std::shared_ptr<RayScene>>::Error("ray scene: " + im.error);
  rs->num_triangles_ = mesh.triangles.size();
  return rs;
}

void RayScene::Intersect(const Eigen::Vector3f* o, const Eigen::Vector3f* d, int n, float t_min,
                         float t_max, RayHit* hits) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  for (int base = 0; base < n; base += 16) {
    const int m = std::min(16, n - base);
    for (int i = 0; i < 16; ++i) {
      const int k = base + std::min(i, m - 1);
      valid[i] = i < m ? -1 : 0;
      rh.ray.org_x[i] = o[k].x();
      rh.ray.org_y[i] = o[k].y();
      rh.ray.org_z[i] = o[k].z();
      rh.ray.dir_x[i] = d[k].x();
      rh.ray.dir_y[i] = d[k].y();
      rh.ray.dir_z[i] = d[k].z();
      rh.ray.tnear[i] = t_min;
      rh.ray.tfar[i] = t_max;
      rh.ray.time[i] = 0;
      rh.ray.mask[i] = 0xFFFFFFFFu;
      rh.ray.id[i] = static_cast<unsigned>(i);
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &rh);
    for (int i = 0; i < m; ++i) {
      RayHit& h = hits[base + i];
      if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
        h = RayHit();
        continue;
      }
      h.t = rh.ray.tfar[i];
      h.triangle = static_cast<int>(rh.hit.primID[i]);
      h.normal = Eigen::Vector3f(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]).normalized();
    }
  }
}

void RayScene::Occluded(const Eigen::Vector3f* o, const Eigen::Vector3f* d, const float* t_max, int n,
                        float t_min, uint8_t* occluded) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  alignas(64) RTCRay16 r;
  alignas(64) int valid[16];
  for (int base = 0; base < n; base += 16) {
    const int m = std::min(16, n - base);
    for (int i = 0; i < 16; ++i) {
      const int k = base + std::min(i, m - 1);
      valid[i] = (i < m && t_max[k] > t_min) ? -1 : 0;
      r.org_x[i] = o[k].x();
      r.org_y[i] = o[k].y();
      r.org_z[i] = o[k].z();
      r.dir_x[i] = d[k].x();
      r.dir_y[i] = d[k].y();
      r.dir_z[i] = d[k].z();
      r.tnear[i] = t_min;
      r.tfar[i] = t_max[k];
      r.time[i] = 0;
      r.mask[i] = 0xFFFFFFFFu;
      r.id[i] = static_cast<unsigned>(i);
      r.flags[i] = 0;
    }
    rtcOccluded16(valid, impl_->scene, &ctx, &r);
    // Embree sets tfar to -inf for occluded rays.
    for (int i = 0; i < m; ++i) occluded[base + i] = (valid[i] && r.tfar[i] < 0) ? 1 : 0;
  }
}

RayHit RayScene::IntersectOne(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x();
  rh.ray.dir_y = d.y();
  rh.ray.dir_z = d.z();
  rh.ray.tnear = 0;
  rh.ray.tfar = t_max;
  rh.ray.time = 0;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  RayHit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.t = rh.ray.tfar;
  h.triangle = static_cast<int>(rh.hit.primID);
  h.normal = Eigen::Vector3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  return h;
}

}  // namespace camloc::sim
