#include "ellipsis/scene/embree_scene.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "ellipsis/core/error.h"

namespace ellipsis {

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  bool empty = true;
};

EmbreeScene::EmbreeScene(const Scene& scene) : m_impl(std::make_unique<Impl>()) {
  // No "threads=N" config: with its TBB backend Embree would install a global TBB limit of N
  // for the device's lifetime, serialising our own parallel loops.
  m_impl->device = rtcNewDevice(nullptr);
  if (!m_impl->device) throw RuntimeError("Embree: cannot create a device");
  m_impl->scene = rtcNewScene(m_impl->device);
  rtcSetSceneFlags(m_impl->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m_impl->scene, RTC_BUILD_QUALITY_HIGH);
  if (scene.triangle_count() > 0) {
    RTCGeometry geom = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          scene.vertices.size()));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), scene.faces.size()));
    if (!v || !idx) throw RuntimeError("Embree: cannot allocate geometry buffers");
    for (std::size_t i = 0; i < scene.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = float(scene.vertices[i][k]);
    for (std::size_t f = 0; f < scene.faces.size(); ++f)
      for (int k = 0; k < 3; ++k) idx[3 * f + k] = scene.faces[f][k];
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m_impl->scene, geom);
    rtcReleaseGeometry(geom);
    m_impl->empty = false;
  }
  rtcCommitScene(m_impl->scene);
  if (rtcGetDeviceError(m_impl->device) != RTC_ERROR_NONE)
    throw RuntimeError("Embree: scene build failed");
}

EmbreeScene::~EmbreeScene() {
  if (m_impl->scene) rtcReleaseScene(m_impl->scene);
  if (m_impl->device) rtcReleaseDevice(m_impl->device);
}

RayHit EmbreeScene::intersect(const Vec3& origin, const Vec3& dir, double tnear,
                              double tfar) const {
  RayHit out;
  if (m_impl->empty) return out;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = float(origin.x());
  rh.ray.org_y = float(origin.y());
  rh.ray.org_z = float(origin.z());
  rh.ray.dir_x = float(dir.x());
  rh.ray.dir_y = float(dir.y());
  rh.ray.dir_z = float(dir.z());
  rh.ray.tnear = float(tnear);
  rh.ray.tfar = std::isfinite(tfar) ? float(tfar) : std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(m_impl->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.t = rh.ray.tfar;
  out.face = rh.hit.primID;
  return out;
}

namespace {

// The occlusion ray of visible(from, to); false when the points coincide (nothing to trace).
bool occlusion_ray(const Vec3& from, const Vec3& to, RTCRay* ray) {
  const Vec3 d = to - from;
  const double len = d.norm();
  if (!(len > 0)) return false;
  const Vec3 dir = d / len;
  *ray = RTCRay{};
  ray->org_x = float(from.x());
  ray->org_y = float(from.y());
  ray->org_z = float(from.z());
  ray->dir_x = float(dir.x());
  ray->dir_y = float(dir.y());
  ray->dir_z = float(dir.z());
  ray->tnear = float(1e-5 * len);
  ray->tfar = float((1.0 - 1e-5) * len);
  ray->mask = 0xFFFFFFFFu;
  ray->flags = 0;
  return true;
}

}  // namespace

bool EmbreeScene::visible(const Vec3& from, const Vec3& to) const {
  if (m_impl->empty) return true;
  RTCRay ray;
  if (!occlusion_ray(from, to, &ray)) return true;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(m_impl->scene, &context, &ray);
  return ray.tfar >= 0.0f;  // Embree sets tfar = -inf when occluded
}

void EmbreeScene::visible_from(const Vec3& from, const Vec3* to, std::size_t n, std::uint8_t* out,
                               Coherence coherence) const {
  if (m_impl->empty) {
    std::fill(out, out + n, std::uint8_t(1));
    return;
  }
  // Per thread, reused (RTCRay is 16-byte aligned, as the stream requires). A coincident pair
  // becomes an inactive ray (tnear > tfar) that Embree leaves alone: visible, as in visible().
  thread_local std::vector<RTCRay> rays;
  rays.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!occlusion_ray(from, to[i], &rays[i])) {
      rays[i] = RTCRay{};
      rays[i].tnear = 1.0f;
      rays[i].tfar = 0.0f;
    }
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = coherence == Coherence::Coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                                   : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcOccluded1M(m_impl->scene, &context, rays.data(), unsigned(n), sizeof(RTCRay));
  for (std::size_t i = 0; i < n; ++i) out[i] = rays[i].tfar >= 0.0f ? 1 : 0;
}

}  // namespace ellipsis
