// Huge and tiny triangles (math/triangle.h): normals right for edges from 1e-30 to
// 1e30, where a float cross product underflows or overflows; a triangle with
// coordinates of 1e3-1e30 survives mesh repair, and a hit on it has the right
// normal, a point on the plane, and a spawned origin on the ray's side of it that is
// not hit again (no hit "at infinity", accel/embree_scene.cpp); the sizes the ray
// queries still hit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "strata/math/frame.h"
#include "strata/math/ray_offset.h"
#include "strata/math/rng.h"
#include "strata/math/triangle.h"
#include "strata/scene/render_scene.h"
#include "strata/scene/surface_point.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

Vec3d reference_normal(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3d c = cross(Vec3d(p1) - Vec3d(p0), Vec3d(p2) - Vec3d(p0));
  return c / length(c);
}

TEST(Triangle, NormalsAtEveryScale) {
  Pcg32 rng(4, 2);
  for (const float scale : {1e-30f, 1e-20f, 1e-10f, 1.0f, 1e10f, 1e20f, 1e25f, 1e30f}) {
    double worst = 0;
    int float_cross_fails = 0;
    for (int i = 0; i < 1000; ++i) {
      Vec3 p[3];
      for (Vec3& q : p) q = Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f) * scale;
      const Vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
      const Vec3d ref = reference_normal(p[0], p[1], p[2]);
      // Well-shaped triangles only: the float edges' rounding bends a sliver's normal.
      if (length(triangle_cross(e1, e2)) < 0.1 * length(Vec3d(e1)) * length(Vec3d(e2))) continue;
      const Vec3 n = triangle_normal(e1, e2);
      ASSERT_TRUE(is_finite(n)) << "scale " << scale;
      ASSERT_GT(dot(Vec3d(n), ref), 0.0) << "scale " << scale;
      worst = std::max(worst, length(cross(Vec3d(n), ref)));  // sin of the angle (acos is ill-conditioned at 1)
      const Vec3 naive = normalize(cross(e1, e2));
      if (!is_finite(naive) || std::abs(length(naive) - 1) > 1e-3f) ++float_cross_fails;
    }
    std::printf("edges ~%.0e: largest normal error %.2e rad; float cross + normalize fails %d of 1000\n", scale, worst,
                float_cross_fails);
    EXPECT_LT(worst, 1e-5) << "scale " << scale;
    if (scale >= 1e20f || scale <= 1e-20f) {
      EXPECT_GT(float_cross_fails, 0) << "scale " << scale;  // the bug this fixes
    }
  }
  EXPECT_EQ(triangle_normal(Vec3(1, 2, 3), Vec3(2, 4, 6)), Vec3(0.0f));  // parallel edges
}

/// Hit points on a triangle of size `scale` (coordinates from 1e-9 to 1 of it, off
/// every axis); returns how many of the rays towards them the ray query hits.
int check_huge_triangle(float scale, bool watertight) {
  SCOPED_TRACE("scale " + std::to_string(scale) + (watertight ? ", watertight" : ", Embree's triangles"));
  std::vector<float> positions = {-0.3f, -0.1f, 2e-10f, 0.4f, -0.2f, -5e-4f, 0.01f, 0.5f, 3e-3f};
  for (float& x : positions) x *= scale;
  SceneDesc s;
  s.meshes.push_back({"Huge", positions, {0, 1, 2}, {}, {}, {}, {}});
  s.instances.push_back({"Huge", 0, identity_matrix(), {}});
  // The camera only sets the world offset here (the rays are made below): its frame
  // stays within what a camera may have.
  s.camera = test::camera_looking_down(0, 0, scale, Projection::Orthographic, std::min(scale, 1e9f));
  std::vector<std::string> warnings;
  RenderSettings settings;
  settings.watertight_intersection = watertight;
  const RenderScene scene(s, test::film(4, 4), settings, warnings);
  for (const std::string& w : warnings) ADD_FAILURE() << "warning: " << w;
  EXPECT_EQ(scene.mesh(0).triangles.size(), 1u) << "the huge triangle was dropped";
  if (scene.mesh(0).triangles.size() != 1) return 0;

  const RenderInstance& inst = scene.instance(0);
  const RenderMesh& mesh = scene.mesh(0);
  const Vec3 w0 = inst.to_world.point(mesh.positions[0]), w1 = inst.to_world.point(mesh.positions[1]),
             w2 = inst.to_world.point(mesh.positions[2]);
  const Vec3d n_ref = reference_normal(w0, w1, w2);
  const double size = length(Vec3d(w1) - Vec3d(w0));
  Pcg32 rng(9, 9);
  int checked = 0, rehits = 0, hits_found = 0;
  for (int i = 0; i < 200; ++i) {
    float b1 = rng.next_float(), b2 = rng.next_float();
    if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
    const Vec3d p_ref = Vec3d(w0) + (Vec3d(w1) - Vec3d(w0)) * double(b1) + (Vec3d(w2) - Vec3d(w0)) * double(b2);
    // A ray from either side, arriving at that point.
    const float side = i % 2 ? 1.0f : -1.0f;
    const Vec3 from = Vec3(p_ref + n_ref * (0.3 * size * side) + Vec3d(0.1, -0.2, 0.05) * (0.2 * size));
    const Vec3 dir(normalize(p_ref - Vec3d(from)));  // in double: |v|^2 overflows float
    Hit hit;
    hit.u = b1;
    hit.v = b2;
    Hit found;
    if (scene.accel().intersect(Ray{from, dir, 0.0f, std::numeric_limits<float>::infinity()}, found)) {
      ++hits_found;
      EXPECT_NEAR(found.u, b1, 1e-3f);
      EXPECT_NEAR(found.v, b2, 1e-3f);
    }
    const SurfacePoint sp = make_surface_point(scene, Ray{from, dir}, hit);
    EXPECT_TRUE(is_finite(sp.ng) && is_finite(sp.p) && is_finite(sp.p_error)) << "ray " << i;
    // The normal: the triangle's, facing the ray.
    EXPECT_GT(dot(Vec3d(sp.ng), n_ref) * side, 1.0 - 1e-6) << "ray " << i;
    // The point: on the plane, relative to the coordinates' size.
    EXPECT_LT(std::abs(dot(Vec3d(sp.p) - Vec3d(w0), n_ref)) / size, 1e-6);
    // The spawned origin: on the ray's side, close to p, and not hit again leaving it.
    const Vec3 o = offset_ray_origin(sp.p, sp.p_error, sp.ng);
    EXPECT_GT(dot(Vec3d(o) - Vec3d(w0), n_ref) * side, 0.0) << "ray " << i;
    EXPECT_LT(length(Vec3d(o) - Vec3d(sp.p)) / size, 1e-5);
    Hit again;
    const Vec3 away = normalize(sp.ng + Vec3(0.3f, -0.1f, 0.2f) * float(i % 5) * 0.2f);
    if (dot(away, sp.ng) > 0 &&
        scene.accel().intersect(Ray{o, away, 0.0f, std::numeric_limits<float>::infinity()}, again))
    {
      ++rehits;
      if (rehits < 4)
        std::printf("  rehit: side %g t %g, origin height %g, p height %g, offset %g, size %g, away.ng %g\n", side,
                    again.t, dot(Vec3d(o) - Vec3d(w0), n_ref), dot(Vec3d(sp.p) - Vec3d(w0), n_ref),
                    length(Vec3d(o) - Vec3d(sp.p)), size, dot(away, sp.ng));
    }
    ++checked;
  }
  std::printf("triangle of size %.0e: %d hit points checked, %s ray query hits %d of the rays, %d spawned rays hit it "
              "again\n",
              scale, checked, watertight ? "the watertight" : "Embree's", hits_found, rehits);
  EXPECT_EQ(rehits, 0);
  return hits_found;
}

TEST(Triangle, HugeTrianglesAreKeptHitAndLeftOnTheirSide) {
  // Edges above ~4e9 overflow |cross|^2 in float (a zero normal), and above ~1e19 the
  // products of coordinates in the watertight triangle test: it falls back to double,
  // so its queries hit them, their hits agree with the barycentrics and nothing is hit
  // again. Embree's own float test stops at ~1e13 (its products overflow).
  for (const float scale : {1e3f, 1e6f, 1e10f, 1e13f, 1e14f, 1e16f, 1e18f}) EXPECT_EQ(check_huge_triangle(scale, true), 200);
  for (const float scale : {1e3f, 1e6f, 1e10f, 1e12f, 1e13f}) EXPECT_EQ(check_huge_triangle(scale, false), 200);
  EXPECT_EQ(check_huge_triangle(1e14f, false), 0);
  // Coordinates of 1e19 to 1e30: Embree's BVH builder drops boxes beyond +-1.8e18
  // (its FLT_LARGE), so nothing is hit; the hit records are made here, and the normal,
  // point and spawned origin must still be right.
  for (const float scale : {1e19f, 1e20f, 1e25f, 1e30f})
    for (const bool watertight : {true, false}) EXPECT_EQ(check_huge_triangle(scale, watertight), 0);
}

}  // namespace
}  // namespace strata
