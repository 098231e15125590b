// Numerical robustness of ray queries:
//  - re-intersection (pbrt-v4's Triangle.Reintersect): random triangles with
//    coordinates 10^U(-8, 8) under random transforms, 1000 rays spawned from each hit
//    towards both sides and towards random points: Strata's origin offset (past the
//    hit point's error bound, the point rebuilt from barycentrics) may never re-hit; the
//    lecture's cos-blended epsilon and a fixed epsilon are measured beside it; each
//    triangle is traced as an Embree instance and as a world mesh (a flattened
//    object: its vertices transformed as the renderer rebuilds hit points);
//  - watertightness (Embree's verify): rays from inside a finely tessellated sphere,
//    far from the origin and at it, aimed exactly at its vertices, at its edge
//    midpoints or anywhere, must never escape with watertight_intersection.
// The failure rates are printed for docs/accuracy.md (ctest -R Robustness -V).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "strata/accel/embree_scene.h"
#include "strata/math/frame.h"
#include "strata/math/ray_offset.h"
#include "strata/math/rng.h"
#include "strata/scene/render_scene.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

/// A random rotation x per-axis scale, and a translation of magnitude 10^U(-8, 8).
Affine random_transform(Pcg32& rng) {
  const Frame f = Frame::from_normal(test::random_unit_vector(rng, -1.0f));
  const Vec3 scale{std::pow(10.0f, 2 * rng.next_float() - 1), std::pow(10.0f, 2 * rng.next_float() - 1),
                   std::pow(10.0f, 2 * rng.next_float() - 1)};
  const float magnitude = std::pow(10.0f, 16 * rng.next_float() - 8);
  const Vec3 t = test::random_unit_vector(rng, -1.0f) * magnitude;
  Affine a;
  const Vec3 cols[3] = {f.t * scale.x, f.b * scale.y, f.n * scale.z};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) a.m[4 * r + c] = cols[c][r];
    a.m[4 * r + 3] = t[r];
  }
  return a;
}

enum class Offset { Strata, LectureBlend, FixedEpsilon };

Ray spawn(Offset method, const Vec3& p, const Vec3& p_error, const Vec3& ng, const Vec3& dir) {
  const Vec3 n = dot(dir, ng) > 0 ? ng : -ng;
  constexpr float eps = 1e-4f;
  switch (method) {
    case Offset::Strata:
      return {offset_ray_origin(p, p_error, n), dir, 0.0f, std::numeric_limits<float>::infinity()};
    case Offset::LectureBlend: {  // O += cos(theta) eps R + (1 - cos(theta)) eps N
      const float c = std::abs(dot(n, dir));
      return {p + dir * (c * eps) + n * ((1 - c) * eps), dir, 0.0f, std::numeric_limits<float>::infinity()};
    }
    case Offset::FixedEpsilon:
      return {p, dir, eps, std::numeric_limits<float>::infinity()};
  }
  return {};
}

TEST(Robustness, SpawnedRaysNeverReintersectTheirTriangle) {
  Pcg32 rng(2026, 1);
  long failures[3] = {0, 0, 0}, rays = 0, strata_failures_embree = 0, strata_failures_world[2] = {0, 0};
  int triangles = 0;
  std::vector<double> offset_ratio;  ///< Strata's |origin - p| / |p| per ray
  for (int trial = 0; trial < 120; ++trial) {
    const float r = std::pow(10.0f, 16 * rng.next_float() - 8);
    std::vector<Vec3> pos(4);
    for (int k = 0; k < 3; ++k) pos[k] = Vec3{rng.next_float(), rng.next_float(), rng.next_float()} * (2 * r) - Vec3(r);
    const std::array<std::uint32_t, 3> tri{0, 1, 2};
    const Affine xf = random_transform(rng);
    // The triangle in world space, as the renderer rebuilds hit points.
    const Vec3 w0 = xf.point(pos[0]), e1 = xf.point(pos[1]) - w0, e2 = xf.point(pos[2]) - w0;
    const Vec3 c = cross(e1, e2);
    if (!(length(c) > 1e-6f * length_squared(e1 + e2)) || !is_finite(c)) continue;  // skip slivers
    const Vec3 ng = normalize(c);
    EmbreeScene scene(1, TriangleTest::Watertight), embree(1, TriangleTest::Embree);
    for (EmbreeScene* s : {&scene, &embree}) {
      s->add_mesh({pos.data(), 3, &tri, 1});
      s->add_instance(0, xf);
      s->commit();
    }
    // The same triangle flattened: world vertices as RenderScene makes them.
    const std::vector<Vec3> world_pos = {xf.point(pos[0]), xf.point(pos[1]), xf.point(pos[2]), Vec3(0.0f)};
    EmbreeScene world_watertight(1, TriangleTest::Watertight), world_embree(1, TriangleTest::Embree);
    for (EmbreeScene* s : {&world_watertight, &world_embree}) {
      s->add_world_mesh({world_pos.data(), 3, &tri, 1});
      s->commit();
    }
    ++triangles;
    for (int h = 0; h < 10; ++h) {
      // A point on the triangle from barycentrics.
      float b1 = rng.next_float(), b2 = rng.next_float();
      if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
      const Vec3 p = w0 + e1 * b1 + e2 * b2;
      const Vec3 p_error = triangle_point_error(xf, pos[0], pos[1], pos[2]);
      for (int i = 0; i < 100; ++i) {
        Vec3 dir;
        if (i % 2 == 0) {
          dir = test::random_unit_vector(rng, -1.0f);
        } else {  // towards a random point around the triangle
          const float extent = length(e1) + length(e2);
          const Vec3 target = p + Vec3{rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f} * (4 * extent);
          dir = normalize(target - p);
        }
        if (!is_finite(dir) || dot(dir, ng) == 0) continue;
        ++rays;
        for (int m = 0; m < 3; ++m) {
          Hit hit;
          const Ray ray = spawn(Offset(m), p, p_error, ng, dir);
          if (m == 0) offset_ratio.push_back(double(length(ray.origin - p)) / double(length(p)));
          if (scene.intersect(ray, hit)) ++failures[m];
          if (m == 0 && embree.intersect(ray, hit)) ++strata_failures_embree;
          if (m == 0 && world_watertight.intersect(ray, hit)) ++strata_failures_world[0];
          if (m == 0 && world_embree.intersect(ray, hit)) ++strata_failures_world[1];
        }
      }
    }
  }
  std::printf("| offset method | self-intersections |\n|---|---|\n");
  const char* names[3] = {"Strata (error-bounded offset, rebuilt hit point)", "lecture: cos-blend of eps R and eps N, eps 1e-4",
                          "fixed tmin = 1e-4"};
  for (int m = 0; m < 3; ++m)
    std::printf("| %s | %ld of %ld rays (%.3f%%) |\n", names[m], failures[m], rays, 100.0 * failures[m] / rays);
  // Offsets stay small: gamma(12) = 7.2e-7 times the magnitudes that went into p
  // (three vertices, the transform); the maximum comes from points whose triangle
  // reaches much farther from the origin than they do.
  std::sort(offset_ratio.begin(), offset_ratio.end());
  const double median = offset_ratio[offset_ratio.size() / 2], largest = offset_ratio.back();
  std::printf("Strata's origin offset / |p|: median %.3g, 90th percentile %.3g, max %.3g (%zu rays)\n", median,
              offset_ratio[offset_ratio.size() * 9 / 10], largest, offset_ratio.size());
  EXPECT_LT(median, 1e-5);
  EXPECT_GT(triangles, 80);
  std::printf("with Embree's triangle test, Strata's offset: %ld self-intersections\n", strata_failures_embree);
  EXPECT_EQ(failures[0], 0);
  EXPECT_EQ(strata_failures_embree, 0);
  std::printf("the triangle as a world mesh, Strata's offset: %ld (watertight) / %ld (Embree's) self-intersections\n",
              strata_failures_world[0], strata_failures_world[1]);
  EXPECT_EQ(strata_failures_world[0], 0);
  EXPECT_EQ(strata_failures_world[1], 0);
  EXPECT_GT(failures[1] + failures[2], 0) << "the naive offsets should fail somewhere in 10^-8..10^8";
}

TEST(Robustness, OffsetsResolveAThinGapNearTheOrigin) {
  // A 2 x 2 square and a 4 x 4 one 4e-5 above it near the origin, in the camera-
  // relative placement a render gives them (camera 1.8 below): rays leaving the lower
  // one upwards (at least 0.06 degrees up, so they meet the upper one within 1 m)
  // from random points must all hit the upper one: no origin lands past it.
  constexpr float gap = 4e-5f;
  std::vector<Vec3> pos = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0},
                           {-2, -2, gap}, {2, -2, gap}, {2, 2, gap}, {-2, 2, gap}, {0, 0, 0}};
  const std::array<std::uint32_t, 3> tris[4] = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  Affine xf;
  xf.m = {1, 0, 0, 0.013f, 0, 1, 0, -0.021f, 0, 0, 1, 1.8f};
  EmbreeScene scene(1, TriangleTest::Watertight), embree(1, TriangleTest::Embree);
  for (EmbreeScene* s : {&scene, &embree}) {
    s->add_mesh({pos.data(), 8, tris, 4});
    s->add_instance(0, xf);
    s->commit();
  }
  std::vector<Vec3> world_pos(pos.size());  // flattened, as RenderScene does it
  for (std::size_t i = 0; i + 1 < pos.size(); ++i) world_pos[i] = xf.point(pos[i]);
  EmbreeScene world_watertight(1, TriangleTest::Watertight), world_embree(1, TriangleTest::Embree);
  for (EmbreeScene* s : {&world_watertight, &world_embree}) {
    s->add_world_mesh({world_pos.data(), 8, tris, 4});
    s->commit();
  }
  Pcg32 rng(7, 3);
  const Vec3 ng{0, 0, 1};
  const Vec3 p_error = triangle_point_error(xf, pos[0], pos[1], pos[2]);
  long escaped = 0, rays = 0;
  float largest = 0;
  for (int i = 0; i < 20000; ++i) {
    float b1 = rng.next_float(), b2 = rng.next_float();
    if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
    const Vec3 w0 = xf.point(pos[0]);
    const Vec3 p = w0 + (xf.point(pos[1]) - w0) * b1 + (xf.point(pos[2]) - w0) * b2;
    Vec3 dir = test::random_unit_vector(rng, -1.0f);
    if (dir.z < 0) dir.z = -dir.z;
    if (!(dir.z > 1e-3f)) continue;
    const Vec3 origin = offset_ray_origin(p, p_error, ng);
    largest = std::max(largest, origin.z - p.z);
    Hit hit;
    ++rays;
    for (const EmbreeScene* s : {&scene, &embree, &world_watertight, &world_embree})
      if (!s->intersect({origin, dir, 0.0f, std::numeric_limits<float>::infinity()}, hit) || hit.primitive < 2)
        ++escaped;
  }
  std::printf("thin gap %.0e: largest offset along the normal %.3g (%.3g of the gap); %ld of %ld rays missed the "
              "upper square (both triangle tests, instanced and flattened)\n", double(gap), double(largest), double(largest / gap), escaped, rays);
  EXPECT_EQ(escaped, 0);
  EXPECT_LT(largest, 0.25f * gap);
}

TEST(Robustness, RaysLeavingTheMiddleOfHugeTrianglesNeverFindThemAgain) {
  // hard/grazing.blend in small: squares of two triangles 10^U(2, 6) wide, tilted by
  // up to a degree and turned about z, hit near their shared diagonal's middle (as a
  // camera over a ground plane sees it, the hit points far nearer the origin than the
  // vertices) and left at elevations from 0.2 to 60 degrees on either side. The
  // watertight test's float t errs by an ulp of the vertices' distance over the sine
  // of the elevation, far more than the offset, which only covers the hit point's own
  // error: without the double-precision plane t near tnear, 2 % of these rays found
  // their own triangle again.
  Pcg32 rng(2026, 9);
  long rays = 0, self_hits[2] = {0, 0};
  for (int trial = 0; trial < 40; ++trial) {
    const float h = 0.5f * std::pow(10.0f, 2 + 4 * rng.next_float());
    std::vector<Vec3> pos = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}, {0, 0, 0}};
    const std::array<std::uint32_t, 3> tris[2] = {{0, 1, 2}, {0, 2, 3}};
    const float tilt = float(M_PI / 180) * rng.next_float(), spin = 2 * float(M_PI) * rng.next_float();
    const Frame f = Frame::from_normal(normalize(Vec3{std::sin(tilt) * std::cos(spin), std::sin(tilt) * std::sin(spin),
                                                      std::cos(tilt)}));
    Affine xf;  // the square's frame, placed a few units from the origin
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) xf.m[4 * r + c] = (c == 0 ? f.t : c == 1 ? f.b : f.n)[r];
      xf.m[4 * r + 3] = 4 * rng.next_float() - 2;
    }
    EmbreeScene watertight(1, TriangleTest::Watertight), embree(1, TriangleTest::Embree);
    for (EmbreeScene* s : {&watertight, &embree}) {
      s->add_mesh({pos.data(), 4, tris, 2});
      s->add_instance(0, xf);
      s->commit();
    }
    for (int t = 0; t < 2; ++t) {
      const auto& tri = tris[t];
      const Vec3 w0 = xf.point(pos[tri[0]]), e1 = xf.point(pos[tri[1]]) - w0, e2 = xf.point(pos[tri[2]]) - w0;
      const Vec3 ng = normalize(cross(e1, e2));
      const Vec3 p_error = triangle_point_error(xf, pos[tri[0]], pos[tri[1]], pos[tri[2]]);
      for (int i = 0; i < 2000; ++i) {
        // Within 10^U(-6, -2) of the square's size from the diagonal's middle.
        const float along = 0.5f + (rng.next_float() - 0.5f) * std::pow(10.0f, -6 + 4 * rng.next_float());
        const float off = std::pow(10.0f, -6 + 4 * rng.next_float());
        const float b1 = t == 0 ? off : along, b2 = t == 0 ? along : off;  // the diagonal is edge 0-2 (0-1 of the second)
        const Vec3 p = w0 + e1 * b1 + e2 * b2;
        const float elevation = float(M_PI / 180) * 0.2f * std::pow(300.0f, rng.next_float());
        const float azimuth = 2 * float(M_PI) * rng.next_float();
        const Vec3 side = rng.next_float() < 0.5f ? ng : -ng;
        const Frame around{f.t, f.b, side};
        const Vec3 dir = normalize(around.to_world(
            {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)}));
        if (!(dot(dir, side) > 0)) continue;
        const Ray ray = spawn(Offset::Strata, p, p_error, ng, dir);
        ++rays;
        Hit hit;
        if (watertight.intersect(ray, hit)) ++self_hits[0];
        if (embree.intersect(ray, hit)) ++self_hits[1];
      }
    }
  }
  std::printf("rays leaving the middle of huge triangles: %ld self-hits with the watertight test, %ld with Embree's, "
              "of %ld rays\n", self_hits[0], self_hits[1], rays);
  EXPECT_GT(rays, 150000);
  EXPECT_EQ(self_hits[0], 0);
  EXPECT_EQ(self_hits[1], 0);
}

/// Rays from random interior points of a 500 x 250 UV sphere of radius 50 centred at
/// `centre`, through the renderer's own scene set-up (RenderScene, camera at the
/// origin so the sphere keeps its coordinates): a third aimed exactly at a vertex, a
/// third at an edge midpoint, a third in random directions, with the watertight or
/// Embree's triangle test. Returns the escapes of each kind.
std::array<long, 3> watertight_sphere_escapes(const Vec3d& centre, bool watertight, bool flatten, long& rays) {
  const double radius = 50.0;
  const int segments = 500, rings = 250;
  SceneDesc desc;
  MeshDesc mesh;
  mesh.name = "Sphere";
  std::vector<Vec3> world;  // the vertices as float world positions, to aim at
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = M_PI * r / rings, phi = 2 * M_PI * s / segments;
      const Vec3 p(centre + Vec3d{radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                                  radius * std::cos(theta)});
      world.push_back(p);
      mesh.positions.insert(mesh.positions.end(), {p.x, p.y, p.z});
    }
  auto idx = [&](int r, int s) { return std::uint32_t(r * segments + (s % segments)); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s)
      mesh.triangles.insert(mesh.triangles.end(),
                            {idx(r, s), idx(r + 1, s), idx(r, s + 1), idx(r, s + 1), idx(r + 1, s), idx(r + 1, s + 1)});
  const std::size_t triangle_count = mesh.triangles.size() / 3;
  const std::vector<std::uint32_t> tris = mesh.triangles;
  desc.meshes.push_back(std::move(mesh));
  desc.instances.push_back({"Sphere", 0, identity_matrix(), {}});
  desc.camera.half_width = desc.camera.half_height = 0.5;
  FilmDesc film;
  RenderSettings settings;
  settings.watertight_intersection = watertight;
  settings.flatten_meshes = flatten;
  std::vector<std::string> warnings;
  const RenderScene scene(desc, film, settings, warnings);

  Pcg32 rng(7, 7);
  std::array<long, 3> escaped{0, 0, 0};
  rays = 0;
  for (int i = 0; i < 200000; ++i) {
    const Vec3 origin(centre + Vec3d(test::random_unit_vector(rng, -1.0f)) * (radius * 0.9 * rng.next_float()));
    Vec3 target;
    if (i % 3 == 0) {
      target = world[rng.next_u32() % world.size()];  // exactly at a vertex
    } else if (i % 3 == 1) {
      const std::size_t t = rng.next_u32() % triangle_count;
      target = (world[tris[3 * t]] + world[tris[3 * t + 1]]) * 0.5f;  // an edge midpoint
    } else {
      target = origin + test::random_unit_vector(rng, -1.0f);
    }
    const Vec3 dir = normalize(target - origin);
    if (!is_finite(dir)) continue;
    ++rays;
    Hit hit;
    if (!scene.accel().intersect(Ray{origin, dir, 0.0f, std::numeric_limits<float>::infinity()}, hit))
      ++escaped[i % 3];
  }
  const bool flattened = !scene.flattened_positions(0).empty();
  EXPECT_EQ(flattened, flatten);
  std::printf("sphere at (%g, %g, %g), %s triangles, %s: %ld of %ld rays escaped (vertex %ld, edge %ld, random %ld)\n",
              centre.x, centre.y, centre.z, watertight ? "watertight" : "Embree's", flattened ? "flattened" : "instanced",
              escaped[0] + escaped[1] + escaped[2], rays, escaped[0], escaped[1], escaped[2]);
  return escaped;
}

// With watertight_intersection no ray escapes, not even one aimed exactly at a vertex,
// where the triangles of a fan meet in a point. Embree 3's own robust triangle test
// (the default, faster) loses some of those, counted for docs/accuracy.md.
void check_watertight_sphere(const Vec3d& centre) {
  for (const bool flatten : {true, false}) {
    long rays = 0;
    const std::array<long, 3> escaped = watertight_sphere_escapes(centre, true, flatten, rays);
    EXPECT_GT(rays, 199000);
    EXPECT_EQ(escaped, (std::array<long, 3>{0, 0, 0})) << "escapes aimed at vertices, edges, random; flatten " << flatten;
    const std::array<long, 3> embree = watertight_sphere_escapes(centre, false, flatten, rays);
    EXPECT_GT(embree[0], 0) << "Embree's triangles should lose rays through vertices (else drop the option)";
    EXPECT_EQ(embree[1] + embree[2], 0) << "flatten " << flatten;
  }
}

TEST(Robustness, WatertightSphereFarFromTheOrigin) { check_watertight_sphere({148376.0, 1234.0, -223423.0}); }

TEST(Robustness, WatertightSphereAtTheOrigin) { check_watertight_sphere({0.0, 0.0, 0.0}); }

}  // namespace
}  // namespace strata
