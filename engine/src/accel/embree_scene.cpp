// Embree 3 back end (see accel/embree_scene.h): Embree builds and traverses the BVHs.
// With TriangleTest::Watertight the triangles are Embree user geometry whose
// primitives are clusters of up to four consecutive, spatially close triangles, tested
// by Strata's watertight test (math/watertight_triangle.h) in one callback per
// cluster; with TriangleTest::Embree, Embree's own triangle geometry.
#include "strata/accel/embree_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>

#include "strata/core/error.h"
#include "strata/math/watertight_triangle.h"

namespace strata {

/// One mesh as Embree's user geometry sees it: its triangles in clusters of up to four
/// consecutive neighbours (one Embree primitive each), and how far from its origin
/// rays may start (the box padding below).
struct ClusteredMesh {
  std::vector<TriangleCluster> clusters;
  Vec3 lo{std::numeric_limits<float>::max()}, hi{-std::numeric_limits<float>::max()};  ///< the mesh's box
  float reach = 0;  ///< largest |coordinate| of a ray origin in the mesh's space (set at commit)
};

namespace {

/// A query's context: Embree's (which it hands back to the callbacks), then the ray
/// prepared for the triangle test in the space of the instance it was prepared in
/// (within one instance every callback gets the same transformed ray).
struct QueryContext {
  RTCIntersectContext embree;
  bool prepared = false;
  std::uint32_t prepared_instance = 0;
  WatertightRay ray;
};
static_assert(std::is_standard_layout_v<QueryContext>);

const WatertightRay& prepared_ray(RTCIntersectContext* context, const RTCRay& r) {
  auto* q = reinterpret_cast<QueryContext*>(context);
  if (!q->prepared || q->prepared_instance != context->instID[0]) {
    q->ray = make_watertight_ray({r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z});
    q->prepared = true;
    q->prepared_instance = context->instID[0];
  }
  return q->ray;
}

/// Embree 3 traverses user geometry with its fast box test only (RTC_SCENE_FLAG_ROBUST
/// selects the robust one for its own triangles, not here). Its slab distances err by
/// a few ulps of (|box coordinate| + |ray origin|) / |direction|, so a ray through a
/// vertex, which lies on the corner of its clusters' boxes, could skip all of them
/// (Robustness.WatertightSphere* aims rays at vertices). Each box grows by 16 ulps of
/// those magnitudes, with a margin over what that test needs, for every origin up to
/// `reach`: the camera (the world origin, coordinates being camera-relative) and the
/// whole scene's box. Boxes of small meshes in big scenes grow the most.
constexpr float kBoxPadding = 16 * 0.5f * std::numeric_limits<float>::epsilon();

void cluster_bounds(const RTCBoundsFunctionArguments* args) {
  const auto& mesh = *static_cast<const ClusteredMesh*>(args->geometryUserPtr);
  const TriangleCluster& c = mesh.clusters[args->primID];
  float lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = hi[k] = c.p[0][k][0];
    for (std::uint32_t l = 0; l < c.count; ++l)
      for (int i = 0; i < 3; ++i) {
        lo[k] = std::min(lo[k], c.p[i][k][l]);
        hi[k] = std::max(hi[k], c.p[i][k][l]);
      }
    const float pad = kBoxPadding * (std::max(std::abs(lo[k]), std::abs(hi[k])) + mesh.reach);
    lo[k] -= pad;
    hi[k] += pad;
  }
  *args->bounds_o = {lo[0], lo[1], lo[2], 0, hi[0], hi[1], hi[2], 0};
}

/// rtcIntersect1 calls it with N = 1 and, inside an instance, the ray already in the
/// mesh's space; the instance id is the context's.
void cluster_intersect(const RTCIntersectFunctionNArguments* args) {
  if (!args->valid[0]) return;
  const TriangleCluster& c = static_cast<const ClusteredMesh*>(args->geometryUserPtr)->clusters[args->primID];
  auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
  TriangleHit h;
  if (!intersect_watertight(prepared_ray(args->context, rh->ray), c, rh->ray.tnear, rh->ray.tfar, h)) return;
  rh->ray.tfar = h.t;
  rh->hit.u = h.u;
  rh->hit.v = h.v;
  rh->hit.Ng_x = rh->hit.Ng_y = rh->hit.Ng_z = 0;  // unused: Strata makes its own normal
  rh->hit.primID = c.index[h.lane];
  rh->hit.geomID = args->geomID;
  rh->hit.instID[0] = args->context->instID[0];
}

void cluster_occluded(const RTCOccludedFunctionNArguments* args) {
  if (!args->valid[0]) return;
  const TriangleCluster& c = static_cast<const ClusteredMesh*>(args->geometryUserPtr)->clusters[args->primID];
  auto* ray = reinterpret_cast<RTCRay*>(args->ray);
  TriangleHit h;
  if (intersect_watertight(prepared_ray(args->context, *ray), c, ray->tnear, ray->tfar, h, /*any=*/true))
    ray->tfar = -std::numeric_limits<float>::infinity();
}

/// Half the surface area of a box, the cost a cluster adds to the rays that enter it.
float half_area(const Vec3& lo, const Vec3& hi) {
  const Vec3 d = max(hi - lo, Vec3(0.0f));
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

/// Up to four consecutive triangles whose boxes overlap or touch, skipping triangles
/// with a non-finite vertex (as Embree does).
std::vector<TriangleCluster> make_triangle_clusters(const EmbreeMeshInput& mesh) {
  std::vector<TriangleCluster> clusters;
  Vec3 lo, hi;
  for (std::size_t t = 0; t < mesh.triangle_count; ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 &p0 = mesh.positions[tri[0]], &p1 = mesh.positions[tri[1]], &p2 = mesh.positions[tri[2]];
    if (!is_finite(p0) || !is_finite(p1) || !is_finite(p2)) continue;
    const Vec3 tlo = min(min(p0, p1), p2), thi = max(max(p0, p1), p2);
    // A triangle joins the open cluster when their joint box is hardly larger than
    // the two boxes apart (rays that enter it would mostly have entered one of them):
    // consecutive triangles of a mesh are usually neighbours in a surface, but a
    // strip's end jumps, and a room's walls meet at right angles.
    bool join = !clusters.empty() && clusters.back().count < TriangleCluster::kLanes;
    if (join) join = half_area(min(lo, tlo), max(hi, thi)) <= 1.25f * (half_area(lo, hi) + half_area(tlo, thi));
    if (!join) {
      clusters.emplace_back();
      lo = tlo;
      hi = thi;
    }
    TriangleCluster& c = clusters.back();
    set_triangle(c, c.count, p0, p1, p2);
    c.index[c.count++] = std::uint32_t(t);
    lo = min(lo, tlo);
    hi = max(hi, thi);
  }
  // Unused lanes repeat lane 0 (finite values; the count masks them out).
  for (TriangleCluster& c : clusters)
    for (std::uint32_t l = c.count; l < TriangleCluster::kLanes; ++l) {
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) c.p[i][k][l] = c.p[i][k][0];
      c.index[l] = c.index[0];
    }
  return clusters;
}

}  // namespace

void EmbreeScene::on_error(void* self, int code, const char* message) {
  auto* s = static_cast<EmbreeScene*>(self);
  std::lock_guard lock(s->error_mutex_);
  if (s->error_.empty()) s->error_ = "Embree error " + std::to_string(code) + ": " + (message ? message : "");
}

bool EmbreeScene::on_memory(void* self, std::ptrdiff_t bytes, bool) {
  auto* s = static_cast<EmbreeScene*>(self);
  const long long now = s->memory_ += bytes;
  long long peak = s->peak_.load();
  while (now > peak && !s->peak_.compare_exchange_weak(peak, now)) {
  }
  return true;
}

void EmbreeScene::throw_if_error(const char* stage) {
  std::lock_guard lock(error_mutex_);
  if (!error_.empty()) throw Error(std::string("ray tracing back end (") + stage + "): " + error_);
}

EmbreeScene::EmbreeScene(int threads, TriangleTest test) : test_(test) {
  const std::string config = threads > 0 ? "threads=" + std::to_string(threads) : "";
  device_ = rtcNewDevice(config.c_str());
  if (!device_) throw Error("ray tracing back end: Embree could not create a device");
  rtcSetDeviceErrorFunction(
      device_, [](void* self, RTCError code, const char* msg) { on_error(self, int(code), msg); }, this);
  rtcSetDeviceMemoryMonitorFunction(
      device_, [](void* self, ssize_t bytes, bool post) { return on_memory(self, bytes, post); }, this);
  top_ = rtcNewScene(device_);
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_HIGH);  // spatial splits for world meshes' triangles
}

EmbreeScene::~EmbreeScene() {
  if (top_) rtcReleaseScene(top_);
  for (RTCScene s : mesh_scenes_)
    if (s) rtcReleaseScene(s);
  if (device_) rtcReleaseDevice(device_);
}

void EmbreeScene::add_mesh(const EmbreeMeshInput& mesh) {
  meshes_.push_back(mesh);
  mesh_scenes_.push_back(nullptr);
  mesh_clusters_.push_back(nullptr);
}

ClusteredMesh* EmbreeScene::attach_triangles(RTCScene scene, const EmbreeMeshInput& mesh, unsigned geom_id,
                                             unsigned mask) {
  auto clustered = std::make_unique<ClusteredMesh>();
  if (test_ == TriangleTest::Embree) {
    if (mesh.triangle_count > 0) {
      RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.positions, 0, sizeof(Vec3),
                                 mesh.vertex_count);
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.triangles, 0,
                                 sizeof(std::array<std::uint32_t, 3>), mesh.triangle_count);
      rtcSetGeometryMask(geom, mask);
      rtcCommitGeometry(geom);
      rtcAttachGeometryByID(scene, geom, geom_id);
      rtcReleaseGeometry(geom);
    }
  } else {
    clustered->clusters = make_triangle_clusters(mesh);
  }
  for (const TriangleCluster& c : clustered->clusters)
    for (std::uint32_t l = 0; l < c.count; ++l)
      for (int i = 0; i < 3; ++i) {
        const Vec3 p{c.p[i][0][l], c.p[i][1][l], c.p[i][2][l]};
        clustered->lo = min(clustered->lo, p);
        clustered->hi = max(clustered->hi, p);
      }
  if (!clustered->clusters.empty()) {
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, unsigned(clustered->clusters.size()));
    rtcSetGeometryUserData(geom, clustered.get());
    rtcSetGeometryBoundsFunction(geom, cluster_bounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, cluster_intersect);
    rtcSetGeometryOccludedFunction(geom, cluster_occluded);
    rtcSetGeometryMask(geom, mask);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene, geom, geom_id);
    rtcReleaseGeometry(geom);
  }
  on_memory(this, (long long)(clustered->clusters.capacity() * sizeof(TriangleCluster)), true);
  clustered_.push_back(std::move(clustered));
  return clustered_.back().get();
}

RTCScene EmbreeScene::mesh_scene(std::uint32_t mesh) {
  if (!mesh_scenes_.at(mesh)) {
    RTCScene scene = rtcNewScene(device_);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    mesh_scenes_[mesh] = scene;
    mesh_clusters_[mesh] = attach_triangles(scene, meshes_[mesh], 0);
    throw_if_error("mesh set-up");
  }
  return mesh_scenes_[mesh];
}

void EmbreeScene::add_instance(std::uint32_t mesh, const Affine& to_world, unsigned mask) {
  RTCScene scene = mesh_scene(mesh);
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(geom, scene);
  rtcSetGeometryTransform(geom, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, to_world.m.data());
  rtcSetGeometryMask(geom, mask);
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(top_, geom, unsigned(objects_.size()));
  rtcReleaseGeometry(geom);
  objects_.push_back({mesh_clusters_[mesh], to_world});
  throw_if_error("instance set-up");
}

void EmbreeScene::add_world_mesh(const EmbreeMeshInput& mesh, unsigned mask) {
  // Its geometry id in the top-level scene is its object id (Hit::instance).
  ClusteredMesh* clusters = attach_triangles(top_, mesh, unsigned(objects_.size()), mask);
  objects_.push_back({clusters, Affine{}});
  throw_if_error("world mesh set-up");
}

namespace {

/// The 8 corners of a box.
std::array<Vec3d, 8> corners(const Vec3d& lo, const Vec3d& hi) {
  std::array<Vec3d, 8> c;
  for (int i = 0; i < 8; ++i) c[i] = {i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z};
  return c;
}

}  // namespace

void EmbreeScene::commit() {
  // How far from each mesh's origin rays may start, in its own space (the box padding
  // of cluster_bounds): at the camera (world origin) or anywhere in the scene's box.
  Vec3d world_lo(0.0), world_hi(0.0);
  for (const auto& [clusters, to_world] : objects_) {
    const ClusteredMesh& m = *clusters;
    if (m.clusters.empty()) continue;
    const Affined xf = Affined::from(to_world);
    for (const Vec3d& c : corners(Vec3d(m.lo), Vec3d(m.hi))) {
      world_lo = min(world_lo, xf.point(c));
      world_hi = max(world_hi, xf.point(c));
    }
  }
  for (auto& m : clustered_)
    if (!m->clusters.empty()) m->reach = max_component(max(abs(m->lo), abs(m->hi)));
  for (const auto& [clusters, to_world] : objects_) {
    const Affined xf = Affined::from(to_world), n = xf.normal_matrix();  // n = inverse transposed
    const Vec3d t = xf.translation();
    ClusteredMesh& m = *clusters;
    for (const Vec3d& c : corners(world_lo, world_hi)) {
      const Vec3d d = c - t;
      const Vec3d local{dot(n.column(0), d), dot(n.column(1), d), dot(n.column(2), d)};
      if (is_finite(local)) m.reach = std::max(m.reach, float(max_component(abs(local))));
    }
  }
  for (RTCScene s : mesh_scenes_)
    if (s) rtcCommitScene(s);
  rtcCommitScene(top_);
  throw_if_error("BVH build");
}

namespace {

/// A ray's far end for Embree: at most the largest float, so that a t that overflowed
/// to +inf on a huge triangle is never in (tnear, tfar]: a ray leaving the triangle
/// would hit it again "at infinity" (Triangle.HugeTrianglesAreKeptHitAndLeftOnTheirSide).
float far_limit(float tmax) { return std::min(tmax, std::numeric_limits<float>::max()); }

}  // namespace

bool EmbreeScene::traceable(const Ray& ray) const {
  // Written so that NaN fails every test.
  const auto within = [](const Vec3& v, float limit) {
    return std::abs(v.x) <= limit && std::abs(v.y) <= limit && std::abs(v.z) <= limit;
  };
  return within(ray.origin, ray_reach_) && within(ray.direction, 2.0f) && ray.tmin >= 0 && !std::isnan(ray.tmax);
}

bool EmbreeScene::can_instance(const Affine& to_world, float ray_reach) {
  // Embree inverts the transform in float: its determinant must stay a normal float.
  constexpr double kMinDeterminant = 1e-30, kMaxLocalCoordinate = 1e18;
  const Affined m = Affined::from(to_world);
  const double det = m.determinant3();
  if (!(std::abs(det) >= kMinDeterminant) || !std::isfinite(det)) return false;
  const Affined inverse_t = m.normal_matrix();
  double norm = 0;  // the inverse's largest absolute row sum (rows of the inverse = columns here)
  for (int r = 0; r < 3; ++r)
    norm = std::max(norm, std::abs(inverse_t.m[r]) + std::abs(inverse_t.m[4 + r]) + std::abs(inverse_t.m[8 + r]));
  const Vec3d t = m.translation();
  const double farthest = norm * (std::max(double(ray_reach), 1.0) + max_component(abs(t)));
  return farthest <= kMaxLocalCoordinate;
}

bool EmbreeScene::intersect(const Ray& ray, Hit& hit, unsigned mask) const {
  if (!traceable(ray)) return false;
  QueryContext context;
  rtcInitIntersectContext(&context.embree);
  RTCRayHit rh;
  rh.ray.org_x = ray.origin.x;
  rh.ray.org_y = ray.origin.y;
  rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.direction.x;
  rh.ray.dir_y = ray.direction.y;
  rh.ray.dir_z = ray.direction.z;
  rh.ray.tnear = ray.tmin;
  rh.ray.tfar = far_limit(ray.tmax);
  rh.ray.time = 0;
  rh.ray.mask = mask;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(top_, &context.embree, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.t = rh.ray.tfar;
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  // A world mesh's geometry id is its object id; an instance's id is its geometry id
  // in the top-level scene.
  hit.instance = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
  hit.primitive = rh.hit.primID;
  return true;
}

bool EmbreeScene::occluded(const Ray& ray, unsigned mask) const {
  if (!traceable(ray)) return false;
  QueryContext context;
  rtcInitIntersectContext(&context.embree);
  RTCRay r;
  r.org_x = ray.origin.x;
  r.org_y = ray.origin.y;
  r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x;
  r.dir_y = ray.direction.y;
  r.dir_z = ray.direction.z;
  r.tnear = ray.tmin;
  r.tfar = far_limit(ray.tmax);
  r.time = 0;
  r.mask = mask;
  r.id = 0;
  r.flags = 0;
  rtcOccluded1(top_, &context.embree, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();
}

}  // namespace strata
