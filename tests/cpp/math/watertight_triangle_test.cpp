// The watertight ray/triangle test alone (math/watertight_triangle.h): rays aimed
// exactly at a vertex shared by a closed fan of triangles, or at an edge shared by two,
// crossing the surface steeply from random origins, always hit one of them, both one triangle at a time and four lanes at once, near the origin and
// far from it; a float Möller–Trumbore test on the same rays loses some (the case is
// hard). Hits agree with a double reference; degenerate triangles, rays in the plane
// and the (tnear, tfar] interval are misses; coordinates up to 1e30 are hit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "strata/math/frame.h"
#include "strata/math/rng.h"
#include "strata/math/watertight_triangle.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

/// Float Möller–Trumbore, the usual non-watertight test, as a control.
bool moller_trumbore(const Vec3& o, const Vec3& d, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0, pv = cross(d, e2);
  const float det = dot(e1, pv);
  if (det == 0) return false;
  const float inv = 1 / det;
  const Vec3 tv = o - p0;
  const float u = dot(tv, pv) * inv;
  if (u < 0 || u > 1) return false;
  const Vec3 qv = cross(tv, e1);
  const float v = dot(d, qv) * inv;
  if (v < 0 || u + v > 1) return false;
  return dot(e2, qv) * inv > 0;
}

/// A local height field in a random frame at `centre`: rays that enter it steeply
/// from below and leave above (both ends inside its footprint) must cross it.
struct HeightField {
  Frame frame;
  Vec3 centre;
  float size;
  Vec3 at(float x, float y, float h) const { return centre + frame.to_world(Vec3{x, y, h} * size); }
};

/// Sizes from 1e-2 to 10, but at least 64 float steps of the centre's coordinates, so
/// that rounding the vertices to floats keeps the shape.
HeightField random_height_field(Pcg32& rng, const Vec3& centre) {
  const float step = std::max(std::nextafter(max_component(abs(centre)), 1e30f) - max_component(abs(centre)), 1e-30f);
  const float size = std::max(std::pow(10.0f, 3 * rng.next_float() - 2), 64 * step);
  return {Frame::from_normal(test::random_unit_vector(rng, -1.0f)), centre, size};
}

/// Origins 1-2 sizes below or above the height field, within `radius` sizes of its
/// centre sideways; a ray from one through a point near the centre leaves on the other
/// side within the same radius.
std::vector<Vec3> steep_origins(Pcg32& rng, const HeightField& f, float radius, int n) {
  std::vector<Vec3> o;
  for (int i = 0; i < n; ++i) {
    const float r = radius * std::sqrt(rng.next_float()), phi = 2 * float(M_PI) * rng.next_float();
    const float h = (1 + rng.next_float()) * (rng.next_float() < 0.5f ? -1.0f : 1.0f);
    o.push_back(f.at(r * std::cos(phi), r * std::sin(phi), h));
  }
  return o;
}

struct Counts {
  long rays = 0, missed_one_by_one = 0, missed_by_clusters = 0, missed_by_moller_trumbore = 0;
};

/// Rays from `origins` aimed exactly at `target` (a vertex, or a float point on an
/// edge): each must hit one of `tris`.
void shoot(const std::vector<std::array<Vec3, 3>>& tris, const Vec3& target, const std::vector<Vec3>& origins,
           Counts& counts) {
  std::vector<TriangleCluster> clusters((tris.size() + 3) / 4);
  for (std::size_t i = 0; i < tris.size(); ++i) {
    TriangleCluster& c = clusters[i / 4];
    set_triangle(c, c.count, tris[i][0], tris[i][1], tris[i][2]);
    c.index[c.count++] = std::uint32_t(i);
  }
  for (const Vec3& o : origins) {
    const Vec3 d = normalize(target - o);
    if (!is_finite(d)) continue;
    ++counts.rays;
    bool one = false, cluster = false, mt = false;
    for (const auto& t : tris) {
      TriangleHit h;
      one = one || intersect_watertight(o, d, t[0], t[1], t[2], 0.0f, std::numeric_limits<float>::infinity(), h);
      mt = mt || moller_trumbore(o, d, t[0], t[1], t[2]);
    }
    const WatertightRay r = make_watertight_ray(o, d);
    for (const auto& c : clusters) {
      TriangleHit h;
      cluster = cluster || intersect_watertight(r, c, 0.0f, std::numeric_limits<float>::infinity(), h);
    }
    counts.missed_one_by_one += !one;
    counts.missed_by_clusters += !cluster;
    counts.missed_by_moller_trumbore += !mt;
  }
}

const Vec3 kFar{148376.0f, 1234.0f, -223423.0f};  // the robustness sphere's centre

/// Prints the counts (for docs/accuracy.md), checks that the watertight test missed none
/// of at least 99 900 rays; returns the control's misses.
long check_no_misses(const char* what, const Vec3& centre, const Counts& counts) {
  std::printf("%s %g %g %g: %ld rays, missed one by one %ld, by 4-lane clusters %ld, by float "
              "Moller-Trumbore %ld\n",
              what, centre.x, centre.y, centre.z, counts.rays, counts.missed_one_by_one, counts.missed_by_clusters,
              counts.missed_by_moller_trumbore);
  EXPECT_GT(counts.rays, 99900);
  EXPECT_EQ(counts.missed_one_by_one, 0);
  EXPECT_EQ(counts.missed_by_clusters, 0);
  return counts.missed_by_moller_trumbore;
}

TEST(WatertightTriangle, RaysThroughASharedVertexAlwaysHitItsFan) {
  long control_misses = 0;
  for (const Vec3 centre : {Vec3(0.0f), Vec3(0.37f, -0.21f, 0.05f), kFar}) {
    Pcg32 rng(11, 5);
    Counts counts;
    for (int f = 0; f < 200; ++f) {
      // A closed fan of 5-12 triangles around the centre over a ring of random radii
      // and heights (angular gaps below 180 degrees, so the fan's footprint holds a
      // disc of radius 0.3 cos(65 deg) > 0.12 around the centre).
      const HeightField field = random_height_field(rng, centre);
      const int n = 5 + int(rng.next_u32() % 8);
      std::vector<Vec3> ring;
      for (int i = 0; i < n; ++i) {
        const float phi = 2 * float(M_PI) * (i + 0.8f * rng.next_float()) / n, r = 0.3f + rng.next_float();
        ring.push_back(field.at(r * std::cos(phi), r * std::sin(phi), rng.next_float() - 0.5f));
      }
      std::vector<std::array<Vec3, 3>> tris;
      for (int i = 0; i < n; ++i) tris.push_back({centre, ring[i], ring[(i + 1) % n]});
      shoot(tris, centre, steep_origins(rng, field, 0.1f, 500), counts);
    }
    control_misses += check_no_misses("vertex", centre, counts);
  }
  EXPECT_GT(control_misses, 0) << "the rays should be hard: a non-watertight test loses some";
}

TEST(WatertightTriangle, RaysThroughASharedEdgeHitOneOfItsTriangles) {
  long control_misses = 0;
  for (const Vec3 centre : {Vec3(0.0f), kFar}) {
    Pcg32 rng(3, 8);
    Counts counts;
    for (int f = 0; f < 400; ++f) {
      // Edge a-b through the centre, c on one side and d on the other, with a fold.
      const HeightField field = random_height_field(rng, centre);
      const Vec3 a = field.at(-1, 0.2f * (rng.next_float() - 0.5f), rng.next_float() - 0.5f);
      const Vec3 b = field.at(1, 0.2f * (rng.next_float() - 0.5f), rng.next_float() - 0.5f);
      const Vec3 c = field.at(2 * rng.next_float() - 1, 1, rng.next_float() - 0.5f);
      const Vec3 d = field.at(2 * rng.next_float() - 1, -1, rng.next_float() - 0.5f);
      const std::vector<std::array<Vec3, 3>> tris = {{a, b, c}, {b, a, d}};
      for (int k = 0; k < 10; ++k) {
        const Vec3 target = a + (b - a) * (0.4f + 0.2f * rng.next_float());  // a float point near the edge
        shoot(tris, target, steep_origins(rng, field, 0.1f, 25), counts);
      }
    }
    control_misses += check_no_misses("edge near", centre, counts);
  }
  EXPECT_GT(control_misses, 0) << "the rays should be hard: a non-watertight test loses some";
}

TEST(WatertightTriangle, HitsAgreeWithADoubleReference) {
  Pcg32 rng(5, 1);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    Vec3 p[3];
    for (Vec3& q : p) q = Vec3{rng.next_float(), rng.next_float(), rng.next_float()} * 2.0f - Vec3(1.0f);
    // Aimed at barycentrics in [-0.25, 1.25]: inside, outside and near the edges.
    const float b1 = 1.5f * rng.next_float() - 0.25f, b2 = 1.5f * rng.next_float() - 0.25f;
    const Vec3 o = test::random_unit_vector(rng, -1.0f) * 3.0f;
    const Vec3 d = normalize(p[0] + (p[1] - p[0]) * b1 + (p[2] - p[0]) * b2 - o);
    // Reference: Cramer's rule in double.
    const Vec3d e1 = Vec3d(p[1]) - Vec3d(p[0]), e2 = Vec3d(p[2]) - Vec3d(p[0]), dd(d), s = Vec3d(o) - Vec3d(p[0]);
    const Vec3d pv = cross(dd, e2);
    const double det = dot(e1, pv);
    if (std::abs(det) < 0.1 * length(e1) * length(e2)) continue;  // well-conditioned: not grazing, no sliver
    const double u = dot(s, pv) / det;
    const Vec3d qv = cross(s, e1);
    const double v = dot(dd, qv) / det, t = dot(e2, qv) / det;
    const bool inside = u > 1e-4 && v > 1e-4 && u + v < 1 - 1e-4 && t > 1e-4;
    const bool outside = u < -1e-4 || v < -1e-4 || u + v > 1 + 1e-4 || t < -1e-4;
    TriangleHit h;
    const bool hit = intersect_watertight(o, d, p[0], p[1], p[2], 0.0f, std::numeric_limits<float>::infinity(), h);
    if (inside) {
      ++hits;
      ASSERT_TRUE(hit) << i;
      EXPECT_NEAR(h.t, t, 1e-4 * t);
      EXPECT_NEAR(h.u, u, 1e-4);
      EXPECT_NEAR(h.v, v, 1e-4);
      // (tnear, tfar]: a far end just before the hit or a near end just after it misses.
      EXPECT_FALSE(intersect_watertight(o, d, p[0], p[1], p[2], 0.0f, float(t * 0.999), h));
      EXPECT_FALSE(intersect_watertight(o, d, p[0], p[1], p[2], float(t * 1.001), 1e30f, h));
    }
    if (outside) {
      EXPECT_FALSE(hit) << i;
    }
  }
  EXPECT_GT(hits, 2000);
}

TEST(WatertightTriangle, DegenerateTrianglesAndRaysInThePlaneMiss) {
  TriangleHit h;
  const Vec3 o{0.2f, 0.2f, 1.0f}, down{0, 0, -1};
  EXPECT_TRUE(intersect_watertight(o, down, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 0.0f, 10.0f, h));
  EXPECT_FLOAT_EQ(h.t, 1.0f);
  EXPECT_FLOAT_EQ(h.u, 0.2f);
  EXPECT_FLOAT_EQ(h.v, 0.2f);
  // Zero area: a point, and a segment the ray passes through.
  EXPECT_FALSE(intersect_watertight(o, down, Vec3(0.2f, 0.2f, 0), Vec3(0.2f, 0.2f, 0), Vec3(0.2f, 0.2f, 0), 0.0f,
                                    10.0f, h));
  EXPECT_FALSE(intersect_watertight(o, down, Vec3(0, 0, 0), Vec3(0.4f, 0.4f, 0), Vec3(0.8f, 0.8f, 0), 0.0f, 10.0f, h));
  // In the triangle's plane, through its interior.
  EXPECT_FALSE(intersect_watertight(Vec3(-1, 0.2f, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0),
                                    0.0f, 10.0f, h));
  // Behind the origin.
  EXPECT_FALSE(intersect_watertight(o, -down, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 0.0f, 10.0f, h));
}

TEST(WatertightTriangle, HugeCoordinatesAreHit) {
  // Products of coordinates overflow float from ~1e19: those go through double.
  for (const float scale : {1e10f, 1e20f, 1e30f}) {
    const Vec3 p0 = Vec3(-0.3f, -0.1f, 0.2f) * scale, p1 = Vec3(0.4f, -0.2f, -0.1f) * scale,
               p2 = Vec3(0.01f, 0.5f, 0.03f) * scale;
    const Vec3 target = p0 * 0.5f + p1 * 0.25f + p2 * 0.25f;
    const Vec3 o = Vec3(0.1f, 0.2f, 1.0f) * scale;
    TriangleHit h;
    ASSERT_TRUE(intersect_watertight(o, Vec3(normalize(Vec3d(target) - Vec3d(o))), p0, p1, p2, 0.0f,
                                     std::numeric_limits<float>::max(), h))
        << scale;
    EXPECT_NEAR(h.u, 0.25f, 1e-4f);
    EXPECT_NEAR(h.v, 0.25f, 1e-4f);
    EXPECT_NEAR(h.t / length(Vec3d(target) - Vec3d(o)), 1.0, 1e-5);
  }
}

}  // namespace
}  // namespace strata
