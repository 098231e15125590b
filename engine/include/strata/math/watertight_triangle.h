// Watertight ray/triangle intersection (Woop, Benthin, Wald 2013, "Watertight
// Ray/Triangle Intersection", JCGT 2(1)), for a small cluster of triangles at once.
//
// The ray is moved to the origin and sheared so that it runs along +z (its dominant
// axis renamed z); each vertex then has 2D coordinates that depend on that vertex and
// the ray only, so an edge shared by two triangles gets the same edge function in
// both, with opposite sign (a*b - c*d rounds exactly like -(c*d - a*b); no fused
// multiply-add may be contracted here, and x86-64 without -mfma has none). A float
// edge function that is not 0 has the sign of the exact one (rounding is monotonic);
// one that is exactly 0 is recomputed in double, where the products of floats are
// exact, so its sign is exact too. The plane is thus cut into triangles without gaps
// or doubly-counted interiors: a ray through an edge or a vertex meets at least one of
// the triangles around it. Both facings are hit (no culling); det == 0 (the ray in the
// triangle's plane, or a degenerate triangle) is a miss. Edge functions or a t that
// overflow float (coordinates beyond ~1e19) are also recomputed in double.
//
// t is accepted in (tnear, tfar] (Embree's convention). There is no bound on t's own
// rounding error (pbrt-v4's): it grows with 1/det, and on triangles seen nearly edge-on
// it rejected real hits of rays from inside a closed mesh; the origin offset past the
// hit point's error bound (math/ray_offset.h) keeps rays off the triangle they leave
// (Robustness.SpawnedRaysNeverReintersectTheirTriangle).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "strata/math/vec.h"

namespace strata {

/// A ray prepared for the test: the axes permuted so its largest direction component is
/// z (kz), and the shear that maps its direction to (0, 0, 1).
struct WatertightRay {
  Vec3 origin;
  int kx = 0, ky = 1, kz = 2;
  float sx = 0, sy = 0, sz = 1;
};

inline WatertightRay make_watertight_ray(const Vec3& origin, const Vec3& direction) {
  WatertightRay r;
  r.origin = origin;
  const Vec3 a = abs(direction);
  r.kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  r.kx = r.kz == 2 ? 0 : r.kz + 1;
  r.ky = r.kx == 2 ? 0 : r.kx + 1;
  r.sz = 1.0f / direction[r.kz];
  r.sx = direction[r.kx] * r.sz;
  r.sy = direction[r.ky] * r.sz;
  return r;
}

/// Up to `Lanes` triangles stored lane by lane (vertex, axis, lane) so the test runs on
/// all of them with the same instructions; lanes past `count` are ignored.
template <int Lanes>
struct TriangleCluster {
  static_assert(Lanes >= 1 && Lanes < 32);
  static constexpr int kLanes = Lanes;
  float p[3][3][Lanes];
  std::uint32_t index[Lanes];  ///< the caller's number for each lane's triangle
  std::uint32_t count = 0;
};

template <int Lanes>
inline void set_triangle(TriangleCluster<Lanes>& c, int lane, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3* v[3] = {&p0, &p1, &p2};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) c.p[i][k][lane] = (*v[i])[k];
}

struct TriangleHit {
  float t = 0;
  float u = 0, v = 0;  ///< barycentrics of vertices 1 and 2
  int lane = -1;
};

namespace detail {

/// The test for one triangle in double from its float sheared coordinates (x, y of the
/// three vertices, z scaled): the fallback when a float edge function is 0 or a value
/// overflowed.
inline bool watertight_double(const float (&x)[3], const float (&y)[3], const float (&z)[3], float tnear, float tfar,
                              TriangleHit& out) {
  const double e0 = double(x[2]) * double(y[1]) - double(y[2]) * double(x[1]);
  const double e1 = double(x[0]) * double(y[2]) - double(y[0]) * double(x[2]);
  const double e2 = double(x[1]) * double(y[0]) - double(y[1]) * double(x[0]);
  if ((e0 < 0 || e1 < 0 || e2 < 0) && (e0 > 0 || e1 > 0 || e2 > 0)) return false;
  const double det = e0 + e1 + e2;
  if (det == 0) return false;
  const double inv = 1.0 / det;
  const double t = (e0 * double(z[0]) + e1 * double(z[1]) + e2 * double(z[2])) * inv;
  if (!(t > double(tnear) && t <= double(tfar))) return false;
  out.t = float(t);  // rounding keeps it <= tfar (a float); it may land on tnear
  out.u = float(e1 * inv);
  out.v = float(e2 * inv);
  return out.t > tnear;
}

}  // namespace detail

/// The nearest hit of the ray with t in (tnear, tfar] among the cluster's triangles;
/// with `any`, the first one found. Returns false (and leaves `hit`) when there is none.
template <int Lanes>
inline bool intersect_watertight(const WatertightRay& r, const TriangleCluster<Lanes>& c, float tnear, float tfar,
                                 TriangleHit& hit, bool any = false) {
  // Sheared vertex coordinates and edge functions for every lane at once.
  const float ox = r.origin[r.kx], oy = r.origin[r.ky], oz = r.origin[r.kz];
  float x[3][Lanes], y[3][Lanes], z[3][Lanes], e[3][Lanes];
  for (int i = 0; i < 3; ++i) {
    const float* px = c.p[i][r.kx];
    const float* py = c.p[i][r.ky];
    const float* pz = c.p[i][r.kz];
    for (int l = 0; l < Lanes; ++l) {
      const float dz = pz[l] - oz;
      x[i][l] = (px[l] - ox) - r.sx * dz;
      y[i][l] = (py[l] - oy) - r.sy * dz;
      z[i][l] = r.sz * dz;
    }
  }
  // e[i]: the edge opposite vertex i.
  for (int l = 0; l < Lanes; ++l) {
    e[0][l] = x[2][l] * y[1][l] - y[2][l] * x[1][l];
    e[1][l] = x[0][l] * y[2][l] - y[0][l] * x[2][l];
    e[2][l] = x[1][l] * y[0][l] - y[1][l] * x[0][l];
  }
  // Lanes whose float signs already agree (all > 0 or all < 0) take the float path;
  // lanes with a 0 (or a NaN from overflow) go to double; mixed signs are misses.
  unsigned inside = 0, exact = 0;
  float t[Lanes];
  for (int l = 0; l < Lanes; ++l) {
    const bool pos = e[0][l] > 0 && e[1][l] > 0 && e[2][l] > 0;
    const bool neg = e[0][l] < 0 && e[1][l] < 0 && e[2][l] < 0;
    const bool mixed = (e[0][l] < 0 || e[1][l] < 0 || e[2][l] < 0) && (e[0][l] > 0 || e[1][l] > 0 || e[2][l] > 0);
    const float det = e[0][l] + e[1][l] + e[2][l];
    const float tt = e[0][l] * z[0][l] + e[1][l] * z[1][l] + e[2][l] * z[2][l];
    t[l] = tt / det;
    inside |= unsigned(pos || neg) << l;
    exact |= unsigned(!pos && !neg && !mixed) << l;
  }
  const unsigned live = (1u << c.count) - 1u;
  inside &= live;
  exact &= live;
  bool found = false;
  for (int l = 0; l < Lanes; ++l) {
    const bool fast = (inside >> l) & 1u, slow = (exact >> l) & 1u;
    if (!fast && !slow) continue;
    const float lx[3] = {x[0][l], x[1][l], x[2][l]}, ly[3] = {y[0][l], y[1][l], y[2][l]},
                lz[3] = {z[0][l], z[1][l], z[2][l]};
    TriangleHit h;
    if (fast && std::isfinite(t[l])) {
      if (!(t[l] > tnear && t[l] <= tfar)) continue;
      const float inv = 1.0f / (e[0][l] + e[1][l] + e[2][l]);
      h.t = t[l];
      h.u = e[1][l] * inv;
      h.v = e[2][l] * inv;
    } else if (!detail::watertight_double(lx, ly, lz, tnear, tfar, h)) {
      continue;
    }
    h.lane = l;
    hit = h;
    tfar = h.t;
    found = true;
    if (any) return true;
  }
  return found;
}

/// One triangle, for tests and single queries.
inline bool intersect_watertight(const Vec3& origin, const Vec3& direction, const Vec3& p0, const Vec3& p1,
                                 const Vec3& p2, float tnear, float tfar, TriangleHit& hit) {
  TriangleCluster<1> c;
  set_triangle(c, 0, p0, p1, p2);
  c.count = 1;
  return intersect_watertight(make_watertight_ray(origin, direction), c, tnear, tfar, hit);
}

}  // namespace strata
