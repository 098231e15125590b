// Flattening (RenderSettings::flatten_meshes): a mesh only one object uses is traced
// in world space in the top-level BVH, shared meshes stay Embree instances. The traced
// vertices must be the ones hit points are rebuilt from, bit for bit; hits must name
// the same object and triangle as with instances; and the render must be the
// instanced render's image up to the rounding of ray/triangle tests done in another
// space (measured and bounded here: ctest -R Flatten -V prints it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "strata/math/rng.h"
#include "strata/render/session.h"
#include "strata/scene/render_scene.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

/// A rotation about z by `angle` and about x by `tilt`, a per-axis scale, then a
/// translation: transforms whose float products round.
Matrix4d placement(double angle, double tilt, const Vec3d& scale, const Vec3d& t) {
  const double c = std::cos(angle), s = std::sin(angle), ct = std::cos(tilt), st = std::sin(tilt);
  // R = Rx(tilt) Rz(angle), columns scaled.
  const double r[3][3] = {{c, -s, 0}, {ct * s, ct * c, -st}, {st * s, st * c, ct}};
  Matrix4d m = identity_matrix();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[4 * i + j] = r[i][j] * scale[j];
    m[4 * i + 3] = t[i];
  }
  return m;
}

/// A floor and a tilted box-like sphere (one object each: flattened), and a smooth ball
/// mesh three objects share (instances), far from the world origin, under an area lamp.
SceneDesc mixed_scene() {
  const Vec3d far{12345.6, -2345.7, 3.25};  // the camera is here too: camera-relative coordinates
  SceneDesc s;
  s.meshes.push_back(test::plane_mesh("Floor", 20.0f));
  s.meshes.push_back(test::smooth_sphere_mesh("Ball", 0.6f, 16, 8));
  s.meshes.push_back(test::sphere_mesh("Rock", 0.8f, 7, 5));
  MaterialDesc grey;
  grey.name = "Grey";
  grey.base_color = {0.7f, 0.6f, 0.5f};
  s.materials.push_back(grey);
  ClosureDesc glossy;
  glossy.type = ClosureType::Glossy;
  glossy.color = {0.8f, 0.7f, 0.9f};
  glossy.roughness = 0.3f;
  s.materials.push_back(MaterialDesc{"Gloss", {}, {glossy}});
  s.instances.push_back({"Floor", 0, placement(0.1, 0.0, {1, 1, 1}, far), {0}});
  s.instances.push_back({"Ball.1", 1, placement(0.3, 0.2, {1.1, 0.9, 1.0}, far + Vec3d{-1.3, 0.4, 0.6}), {1}});
  s.instances.push_back({"Rock", 2, placement(0.7, 0.9, {1.3, 0.7, 0.9}, far + Vec3d{0.2, -0.9, 0.8}), {0}});
  s.instances.push_back({"Ball.2", 1, placement(1.1, -0.3, {0.8, 0.8, 1.2}, far + Vec3d{1.2, 0.5, 0.7}), {1}});
  s.instances.push_back({"Ball.3", 1, placement(2.0, 0.0, {1, 1, 1}, far + Vec3d{0.1, 1.4, 0.6}), {0}});
  LightDesc l;
  l.name = "Panel";
  l.type = LightType::Area;
  l.size_x = 1.0f;
  l.light_to_world = test::translation(far.x + 1, far.y + 1, far.z + 4);
  l.power = {300, 300, 300};
  s.lights.push_back(l);
  s.camera = test::camera_looking_down(far.x + 0.3, far.y - 0.2, far.z + 6, Projection::Perspective, 0.5);
  s.world.background = {0.1f, 0.1f, 0.1f};
  return s;
}

RenderSettings flatten_settings(bool flatten, bool watertight) {
  RenderSettings rs;
  rs.samples = 16;
  rs.flatten_meshes = flatten;
  rs.watertight_intersection = watertight;
  return rs;
}

TEST(Flatten, SingleUserMeshesAreTracedInWorldSpaceAsHitPointsAreRebuilt) {
  const SceneDesc desc = mixed_scene();
  const FilmDesc film = test::film(32, 24);
  for (const bool watertight : {false, true}) {
    std::vector<std::string> warnings;
    const RenderScene flat(desc, film, flatten_settings(true, watertight), warnings);
    const RenderScene inst(desc, film, flatten_settings(false, watertight), warnings);
    for (std::uint32_t i = 0; i < desc.instances.size(); ++i) {
      EXPECT_TRUE(inst.flattened_positions(i).empty()) << i;
      const bool single_user = desc.instances[i].mesh != 1;
      const std::vector<Vec3>& world = flat.flattened_positions(i);
      ASSERT_EQ(world.empty(), !single_user) << desc.instances[i].name;
      if (!single_user) continue;
      // What make_surface_point and the emissive triangles compute per vertex.
      const RenderInstance& ri = flat.instance(i);
      const RenderMesh& mesh = flat.mesh(ri.mesh);
      ASSERT_EQ(world.size(), mesh.positions.size());
      std::vector<Vec3> rebuilt(mesh.positions.size(), Vec3(0.0f));
      for (std::size_t v = 0; v < mesh.vertex_count(); ++v) rebuilt[v] = ri.to_world.point(mesh.positions[v]);
      EXPECT_EQ(std::memcmp(world.data(), rebuilt.data(), world.size() * sizeof(Vec3)), 0)
          << desc.instances[i].name << ": traced vertices differ from the rebuilt ones";
    }
    std::printf("%s triangles: BVH memory flattened %zu bytes, every object an instance %zu bytes\n",
                watertight ? "watertight" : "Embree's", flat.bvh_memory_bytes(), inst.bvh_memory_bytes());
  }
}

TEST(Flatten, HitsNameTheSameObjectAndTriangleAsInstances) {
  const SceneDesc desc = mixed_scene();
  const FilmDesc film = test::film(32, 24);
  for (const bool watertight : {false, true}) {
    std::vector<std::string> warnings;
    const RenderScene flat(desc, film, flatten_settings(true, watertight), warnings);
    const RenderScene inst(desc, film, flatten_settings(false, watertight), warnings);
    // Rays from random points above the floor (camera-relative) to random triangles'
    // centroids of random objects.
    Pcg32 rng(11, 5);
    long rays = 0, hits = 0, same_t = 0, mismatches = 0, per_object[5] = {0, 0, 0, 0, 0};
    // How far apart the two hit points are, across the surface (t along the ray) and
    // along it (the barycentrics), times the cosine (a grazing ray's t is that much
    // less certain), in units of the coordinates' magnitude |origin| + t: a few float
    // ulps (2^-24 = 6e-8) each.
    double largest_across = 0, largest_along = 0, largest_off = 0;
    for (int i = 0; i < 20000; ++i) {
      const std::uint32_t object = rng.next_u32() % desc.instances.size();
      const RenderInstance& ri = flat.instance(object);
      const RenderMesh& mesh = flat.mesh(ri.mesh);
      const auto& tri = mesh.triangles[rng.next_u32() % mesh.triangles.size()];
      const Vec3 target = ri.to_world.point((mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) *
                                            (1.0f / 3.0f));
      const Vec3 origin{8 * rng.next_float() - 4, 8 * rng.next_float() - 4, -5.5f + 5 * rng.next_float()};
      const Vec3 dir = normalize(target - origin);
      const Ray ray{origin, dir, 0.0f, std::numeric_limits<float>::infinity()};
      Hit a, b;
      ++rays;
      const bool ha = flat.accel().intersect(ray, a), hb = inst.accel().intersect(ray, b);
      if (ha != hb || (ha && (a.instance != b.instance || a.primitive != b.primitive))) {
        ++mismatches;
        continue;
      }
      if (!ha) continue;
      if (a.instance >= desc.instances.size() ||
          a.primitive >= flat.mesh(flat.instance(a.instance).mesh).triangles.size()) {
        ++mismatches;  // no such object or triangle
        continue;
      }
      ++hits;
      ++per_object[a.instance];
      same_t += a.t == b.t;
      const RenderInstance& hi = flat.instance(a.instance);
      const RenderMesh& hm = flat.mesh(hi.mesh);
      const auto& ht = hm.triangles[a.primitive];
      const Vec3 w0 = hi.to_world.point(hm.positions[ht[0]]);
      const Vec3 e1 = hi.to_world.point(hm.positions[ht[1]]) - w0, e2 = hi.to_world.point(hm.positions[ht[2]]) - w0;
      const double scale = length(origin) + b.t, cos = std::abs(dot(normalize(cross(e1, e2)), dir));
      largest_across = std::max(largest_across, std::abs(double(a.t) - b.t) * cos / scale);
      largest_along = std::max(largest_along, double(length(e1 * (a.u - b.u) + e2 * (a.v - b.v))) * cos / scale);
      // The named triangle is the one hit: the point rebuilt from it lies on the ray.
      for (const Hit* h : {&a, &b})
        largest_off = std::max(largest_off, double(length(w0 + e1 * h->u + e2 * h->v - (origin + dir * h->t))) * cos / scale);
    }
    std::printf("%s triangles: %ld rays, %ld hits (per object %ld %ld %ld %ld %ld), %ld name another object or "
                "triangle; t equal in %ld; hit points apart by at most %.3g across the surface, %.3g along it "
                "(times the cosine, of |origin| + t); rebuilt hit points off the ray by at most %.3g\n",
                watertight ? "watertight" : "Embree's", rays, hits, per_object[0], per_object[1], per_object[2],
                per_object[3], per_object[4], mismatches, same_t, largest_across, largest_along, largest_off);
    EXPECT_EQ(mismatches, 0);
    for (long n : per_object) EXPECT_GT(n, 1000);  // every object, flattened or instanced, is hit
    EXPECT_LT(largest_across, 1e-6);
    EXPECT_LT(largest_along, 1e-6);
    EXPECT_LT(largest_off, 1e-6);
  }
}

std::vector<float> render_combined(const SceneDesc& s, const RenderSettings& rs, std::size_t* bvh_bytes) {
  const FilmDesc f = test::film(32, 24);
  Session session(s, rs, f);
  session.start();
  while (!session.wait(1.0)) {
  }
  *bvh_bytes = session.progress().bvh_memory_bytes;
  std::vector<float> out(std::size_t(f.width) * f.height * 4);
  session.read_pass("Combined", out.data(), out.size());
  return out;
}

// Not bit for bit: Embree computes t and the barycentrics in world space for a
// flattened object and in object space (after transforming the ray) for an instance,
// so they differ by a few ulps (HitsNameTheSameObjectAndTriangleAsInstances), the
// rebuilt hit points and everything shaded from them by as little, and a sample whose
// random number falls within that of a decision (Russian roulette, lobe or light
// choice) takes another path. Bound: 95 % of the pixels agree to 1e-4 relative
// (measured: all, 19 % bit for bit), the image mean to 1e-4, no pixel by more than a
// tenth (one flipped sample of 16).
TEST(Flatten, FlattenedAndInstancedRendersAgree) {
  const SceneDesc desc = mixed_scene();
  for (const bool watertight : {false, true}) {
    std::size_t bytes_flat = 0, bytes_inst = 0;
    const std::vector<float> a = render_combined(desc, flatten_settings(true, watertight), &bytes_flat);
    const std::vector<float> b = render_combined(desc, flatten_settings(false, watertight), &bytes_inst);
    ASSERT_EQ(a.size(), b.size());
    const std::size_t pixels = a.size() / 4;
    std::size_t identical = 0, close = 0;
    double sum_a = 0, sum_b = 0, largest = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
      bool same = true, near = true;
      for (int c = 0; c < 3; ++c) {
        const float x = a[4 * p + c], y = b[4 * p + c];
        same &= x == y;
        const double rel = std::abs(double(x) - y) / std::max(1e-3, std::abs(double(y)));
        near &= rel <= 1e-4;
        largest = std::max(largest, rel);
        sum_a += x;
        sum_b += y;
      }
      identical += same;
      close += near;
    }
    const double mean_ratio = sum_a / sum_b;
    std::printf("%s triangles, 32 x 24, 16 spp: %zu of %zu pixels bit-identical, %zu within 1e-4, largest relative "
                "difference %.3g, mean ratio %.6f; BVH memory %zu / %zu bytes (flattened / instanced)\n",
                watertight ? "watertight" : "Embree's", identical, pixels, close, largest, mean_ratio, bytes_flat,
                bytes_inst);
    EXPECT_GE(close, pixels * 95 / 100);
    EXPECT_NEAR(mean_ratio, 1.0, 1e-4);
    EXPECT_LT(largest, 0.1);
  }
}

}  // namespace
}  // namespace strata
