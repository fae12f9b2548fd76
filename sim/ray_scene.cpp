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
using ScenePtr = std::unique_ptr<RTCSceneTy, SceneDeleter>;

/// Attaches one triangle geometry holding `tris` (indices into `vertices`) to `scene`.
unsigned attach_triangles(RTCDevice device, RTCScene scene, const std::vector<Eigen::Vector3f>& vertices,
                          const std::vector<std::array<uint32_t, 3>>& triangles,
                          const std::vector<int>& tris) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), vertices.size()));
  for (size_t v = 0; v < vertices.size(); ++v)
    for (int k = 0; k < 3; ++k) vb[3 * v + k] = vertices[v][k];
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), tris.size()));
  for (size_t p = 0; p < tris.size(); ++p)
    for (int k = 0; k < 3; ++k) ib[3 * p + k] = triangles[static_cast<size_t>(tris[p])][k];
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  return id;
}

}  // namespace

struct RayScene::Impl {
  /// What a top-level geometry id stands for.
  struct TopGeometry {
    int instance = -1;                 //!< -1: the structure geometry
    uint32_t first_triangle = 0;       //!< instance: flat index of the model's triangle 0
    Eigen::Matrix3f normal_T = Eigen::Matrix3f::Identity();  //!< object → world normals
  };
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device;
  std::vector<ScenePtr> model_scenes;  //!< one per traced model (kept alive for the instances)
  ScenePtr scene;
  std::vector<int> prim_to_tri;        //!< structure primitive id → mesh triangle index
  std::vector<TopGeometry> top;        //!< by top-level geometry id
  size_t traced = 0;

  /// Maps an Embree hit to (flat triangle, instance, world normal).
  void resolve(unsigned geom_id, unsigned inst_id, unsigned prim_id, float& ngx, float& ngy, float& ngz,
               int& tri, int& instance) const {
    const unsigned id = inst_id != RTC_INVALID_GEOMETRY_ID ? inst_id : geom_id;
    const TopGeometry& g = top[id];
    instance = g.instance;
    if (g.instance < 0) {
      tri = prim_to_tri[prim_id];
      return;
    }
    tri = static_cast<int>(g.first_triangle + prim_id);
    const Eigen::Vector3f n = g.normal_T * Eigen::Vector3f(ngx, ngy, ngz);  // Embree gives object space
    ngx = n.x(); ngy = n.y(); ngz = n.z();
  }
};

RayScene::RayScene(const TriangleMesh& mesh, bool skip_passable, Instancing mode)
    : impl_(std::make_unique<Impl>()) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  impl_->device.reset(rtcNewDevice("threads=1"));
  if (!impl_->device) throw Error("embree", "cannot create device");
  RTCDevice device = impl_->device.get();
  rtcSetDeviceErrorFunction(device, embree_error, nullptr);
  impl_->scene.reset(rtcNewScene(device));
  // Medium quality: measured on a furnished building (docs/benchmarks.md), high builds six times
  // slower for no faster rays, and navigability builds two scenes per plan.
  rtcSetSceneBuildQuality(impl_->scene.get(), RTC_BUILD_QUALITY_MEDIUM);

  // Triangles traced through an instance are left out of the structure geometry.
  const bool instanced = mode == Instancing::kInstanced;
  std::vector<uint8_t> via_instance(instanced ? mesh.triangles.size() : 0, 0);
  if (instanced)
    for (const MeshInstance& inst : mesh.instances) {
      const size_t n = mesh.models.at(static_cast<size_t>(inst.model)).triangles.size();
      for (size_t t = 0; t < n; ++t) via_instance.at(inst.first_triangle + t) = 1;
    }
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    if (!(skip_passable && (mesh.tri_flags[i] & kTriPassable)) && !(instanced && via_instance[i]))
      impl_->prim_to_tri.push_back(static_cast<int>(i));
  if (!impl_->prim_to_tri.empty()) {
    const unsigned id = attach_triangles(device, impl_->scene.get(), mesh.vertices, mesh.triangles, impl_->prim_to_tri);
    impl_->top.resize(id + 1);
    impl_->traced += impl_->prim_to_tri.size();
  }

  if (instanced) {
    std::vector<RTCScene> model_scene(mesh.models.size(), nullptr);
    for (size_t k = 0; k < mesh.instances.size(); ++k) {
      const MeshInstance& inst = mesh.instances[k];
      const MeshModel& model = mesh.models[static_cast<size_t>(inst.model)];
      if ((skip_passable && (inst.flags & kTriPassable)) || model.triangles.empty()) continue;
      RTCScene& ms = model_scene[static_cast<size_t>(inst.model)];
      if (!ms) {  // first use of the model: trace its triangles once, in its own frame
        impl_->model_scenes.emplace_back(rtcNewScene(device));
        ms = impl_->model_scenes.back().get();
        rtcSetSceneBuildQuality(ms, RTC_BUILD_QUALITY_MEDIUM);
        std::vector<int> all(model.triangles.size());
        for (size_t t = 0; t < all.size(); ++t) all[t] = static_cast<int>(t);
        attach_triangles(device, ms, model.vertices, model.triangles, all);
        rtcCommitScene(ms);
        impl_->traced += model.triangles.size();
      }
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(g, ms);
      const Eigen::Matrix<float, 3, 4> xfm = inst.world_T_model.matrix().topRows<3>();  // column-major
      rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm.data());
      rtcCommitGeometry(g);
      const unsigned id = rtcAttachGeometry(impl_->scene.get(), g);
      rtcReleaseGeometry(g);
      if (impl_->top.size() <= id) impl_->top.resize(id + 1);
      Impl::TopGeometry& tg = impl_->top[id];
      tg.instance = static_cast<int>(k);
      tg.first_triangle = inst.first_triangle;
      tg.normal_T = inst.world_T_model.linear().inverse().transpose();
    }
  }
  rtcCommitScene(impl_->scene.get());
}

RayScene::~RayScene() = default;

size_t RayScene::traced_triangles() const { return impl_->traced; }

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
  float nx = rh.hit.Ng_x, ny = rh.hit.Ng_y, nz = rh.hit.Ng_z;
  impl_->resolve(rh.hit.geomID, rh.hit.instID[0], rh.hit.primID, nx, ny, nz, hit.triangle, hit.instance);
  hit.normal = Eigen::Vector3f(nx, ny, nz).normalized();
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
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
                           float* nx, float* ny, float* nz, float* bu, float* bv) const {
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
      if (bu) bu[i] = 0.0f;
      if (bv) bv[i] = 0.0f;
      continue;
    }
    t[i] = rh.ray.tfar[i];
    float gx = rh.hit.Ng_x[i], gy = rh.hit.Ng_y[i], gz = rh.hit.Ng_z[i];
    int instance = -1;
    impl_->resolve(rh.hit.geomID[i], rh.hit.instID[0][i], rh.hit.primID[i], gx, gy, gz, tri[i], instance);
    const float inv = 1.0f / std::sqrt(gx * gx + gy * gy + gz * gz + 1e-30f);
    nx[i] = gx * inv; ny[i] = gy * inv; nz[i] = gz * inv;
    if (bu) bu[i] = rh.hit.u[i];
    if (bv) bv[i] = rh.hit.v[i];
  }
}

}  // namespace toponav::sim
