#include "sim/ray_scene.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "sim/error.h"

namespace toponav::sim {
namespace {

// Embree calls this from C; never throw through it.
void embree_error(void*, RTCError code, const char* str) {
  std::fprintf(stderr, "toponav: embree error %d: %s\n", static_cast<int>(code), str ? str : "");
}

struct DeviceDeleter { void operator()(RTCDevice d) const { rtcReleaseDevice(d); } };
struct SceneDeleter { void operator()(RTCScene s) const { rtcReleaseScene(s); } };

}  // namespace

struct RayScene::Impl {
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene;
  std::vector<int> prim_to_tri;  //!< Embree primitive id → mesh triangle index
};

RayScene::RayScene(const TriangleMesh& mesh, bool skip_passable) : impl_(std::make_unique<Impl>()) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  impl_->device.reset(rtcNewDevice("threads=1"));
  if (!impl_->device) throw Error("embree", "cannot create device");
  rtcSetDeviceErrorFunction(impl_->device.get(), embree_error, nullptr);
  impl_->scene.reset(rtcNewScene(impl_->device.get()));
  rtcSetSceneBuildQuality(impl_->scene.get(), RTC_BUILD_QUALITY_HIGH);

  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    if (!(skip_passable && (mesh.tri_flags[i] & kTriPassable)))
      impl_->prim_to_tri.push_back(static_cast<int>(i));
  if (!impl_->prim_to_tri.empty()) {
    RTCGeometry geom = rtcNewGeometry(impl_->device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
    for (size_t v = 0; v < mesh.vertices.size(); ++v)
      for (int k = 0; k < 3; ++k) vb[3 * v + k] = mesh.vertices[v][k];
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                              RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                              impl_->prim_to_tri.size()));
    for (size_t p = 0; p < impl_->prim_to_tri.size(); ++p)
      for (int k = 0; k < 3; ++k) ib[3 * p + k] = mesh.triangles[impl_->prim_to_tri[p]][k];
    rtcCommitGeometry(geom);
    rtcAttachGeometry(impl_->scene.get(), geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(impl_->scene.get());
}

RayScene::~RayScene() = default;

std::optional<RayHit> RayScene::intersect(const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                                          float tnear, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = o.x(); rh.ray.org_y = o.y(); rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x(); rh.ray.dir_y = d.y(); rh.ray.dir_z = d.z();
  rh.ray.tnear = tnear; rh.ray.tfar = tfar;
  rh.ray.mask = 0xFFFFFFFF; rh.ray.flags = 0; rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene.get(), &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.t = rh.ray.tfar;
  hit.triangle = impl_->prim_to_tri[rh.hit.primID];
  hit.normal = Eigen::Vector3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  return hit;
}

bool RayScene::occluded(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const {
  const Eigen::Vector3f d = b - a;
  const float len = d.norm();
  if (len <= 0.0f) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  ray.org_x = a.x(); ray.org_y = a.y(); ray.org_z = a.z();
  ray.dir_x = d.x() / len; ray.dir_y = d.y() / len; ray.dir_z = d.z() / len;
  ray.tnear = 1e-4f; ray.tfar = len - 1e-4f;
  ray.mask = 0xFFFFFFFF; ray.flags = 0; ray.time = 0;
  rtcOccluded1(impl_->scene.get(), &ctx, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

void RayScene::intersect16(const int* valid, const float* ox, const float* oy, const float* oz,
                           const float* dx, const float* dy, const float* dz, float* t, int* tri,
                           float* nx, float* ny, float* nz) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  alignas(64) RTCRayHit16 rh;
  alignas(64) int v[16];
  for (int i = 0; i < 16; ++i) {
    v[i] = valid[i] ? -1 : 0;
    rh.ray.org_x[i] = ox[i]; rh.ray.org_y[i] = oy[i]; rh.ray.org_z[i] = oz[i];
    rh.ray.dir_x[i] = dx[i]; rh.ray.dir_y[i] = dy[i]; rh.ray.dir_z[i] = dz[i];
    rh.ray.tnear[i] = 0.0f; rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
    rh.ray.mask[i] = 0xFFFFFFFF; rh.ray.flags[i] = 0; rh.ray.time[i] = 0.0f;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(v, impl_->scene.get(), &ctx, &rh);
  for (int i = 0; i < 16; ++i) {
    if (!valid[i] || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      t[i] = std::numeric_limits<float>::infinity();
      tri[i] = -1;
      nx[i] = ny[i] = nz[i] = 0.0f;
      continue;
    }
    t[i] = rh.ray.tfar[i];
    tri[i] = impl_->prim_to_tri[rh.hit.primID[i]];
    const float gx = rh.hit.Ng_x[i], gy = rh.hit.Ng_y[i], gz = rh.hit.Ng_z[i];
    const float inv = 1.0f / std::sqrt(gx * gx + gy * gy + gz * gz + 1e-30f);
    nx[i] = gx * inv; ny[i] = gy * inv; nz[i] = gz * inv;
  }
}

}  // namespace toponav::sim
