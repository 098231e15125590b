// Watertight ray/triangle intersection (Woop, Benthin, Wald 2013, "Watertight
// Ray/Triangle Intersection", JCGT 2(1)), for four triangles at once.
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
// t is accepted in (tnear, tfar] (Embree's convention). The float t errs by about an
// ulp of the vertices' distance from the origin over the sine of the ray's angle to
// the plane: the shear mixes the vertex coordinate along the plane's normal with the
// much larger ones along the ray, so a ray leaving a 20 km triangle near its middle
// at a few degrees could find its own triangle again a fraction of a millimetre
// ahead (hard/grazing.blend). Where pbrt-v4's bound on that error (deltaT) does not
// separate t from tnear, t is recomputed in double from the triangle's plane
// (n = (p1 - p0) x (p2 - p0), t = n.(p0 - o) / n.d), which errs by ~1e-16 of those
// magnitudes: a ray leaving a triangle is never taken back by it, and a real hit near
// tnear is not rejected (pbrt rejects every t below its bound, which lost real hits of
// rays from inside closed meshes on triangles seen nearly edge-on).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "strata/math/float_error.h"
#include "strata/math/vec.h"

namespace strata {

/// A ray prepared for the test: the axes permuted so its largest direction component is
/// z (kz), and the shear that maps its direction to (0, 0, 1).
struct WatertightRay {
  Vec3 origin, direction;
  int kx = 0, ky = 1, kz = 2;
  float sx = 0, sy = 0, sz = 1;
};

inline WatertightRay make_watertight_ray(const Vec3& origin, const Vec3& direction) {
  WatertightRay r;
  r.origin = origin;
  r.direction = direction;
  const Vec3 a = abs(direction);
  r.kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  r.kx = r.kz == 2 ? 0 : r.kz + 1;
  r.ky = r.kx == 2 ? 0 : r.kx + 1;
  r.sz = 1.0f / direction[r.kz];
  r.sx = direction[r.kx] * r.sz;
  r.sy = direction[r.ky] * r.sz;
  return r;
}

/// Four lanes of floats or of comparison masks (GCC/Clang vector extensions: the
/// operators work lane by lane, comparisons give -1 or 0 per lane).
using Float4 = float __attribute__((vector_size(16)));
using Mask4 = std::int32_t __attribute__((vector_size(16)));

/// Up to four triangles stored lane by lane (p[vertex][axis] holds the four triangles'
/// values), so the test runs on all of them with the same instructions; lanes past
/// `count` are ignored. Three cache lines exactly: Embree reaches a cluster through its
/// index in a leaf, one more dependent load that should touch as little as possible.
struct alignas(64) TriangleCluster {
  static constexpr std::uint32_t kLanes = 4;
  Float4 p[3][3];
  std::uint32_t index[kLanes];  ///< the caller's number for each lane's triangle
  std::uint32_t count = 0;
};
static_assert(sizeof(TriangleCluster) == 192);

inline void set_triangle(TriangleCluster& c, std::uint32_t lane, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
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

/// The edge test for one triangle in double from its float sheared coordinates (x, y
/// of the three vertices): the fallback when a float edge function is 0 or a value
/// overflowed. Gives the barycentrics of a hit (t comes from plane_t).
inline bool watertight_double(const float (&x)[3], const float (&y)[3], TriangleHit& out) {
  const double e0 = double(x[2]) * double(y[1]) - double(y[2]) * double(x[1]);
  const double e1 = double(x[0]) * double(y[2]) - double(y[0]) * double(x[2]);
  const double e2 = double(x[1]) * double(y[0]) - double(y[1]) * double(x[0]);
  if ((e0 < 0 || e1 < 0 || e2 < 0) && (e0 > 0 || e1 > 0 || e2 > 0)) return false;
  const double det = e0 + e1 + e2;
  if (det == 0) return false;
  const double inv = 1.0 / det;
  out.u = float(e1 * inv);
  out.v = float(e2 * inv);
  return true;
}

/// The ray's t at the plane of lane l's triangle, in double: differences and products
/// of floats are exact or nearly so there. NaN or infinite for a ray in the plane.
inline double plane_t(const TriangleCluster& c, unsigned l, const Vec3& o, const Vec3& d) {
  double p0[3], a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    p0[k] = c.p[0][k][l];
    a[k] = double(c.p[1][k][l]) - p0[k];
    b[k] = double(c.p[2][k][l]) - p0[k];
  }
  const double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  double num = 0, den = 0;
  for (int k = 0; k < 3; ++k) {
    num += n[k] * (p0[k] - double(o[k]));
    den += n[k] * double(d[k]);
  }
  return num / den;
}

/// Lane-wise |a| and max(a, b).
inline Float4 abs4(const Float4& a) { return (Float4)((Mask4)a & (Mask4{} + 0x7fffffff)); }
inline Float4 max4(const Float4& a, const Float4& b) { return a > b ? a : b; }

inline unsigned lane_bits(const Mask4& m) {
  return unsigned(m[0] & 1) | unsigned(m[1] & 2) | unsigned(m[2] & 4) | unsigned(m[3] & 8);
}

}  // namespace detail

/// The nearest hit of the ray with t in (tnear, tfar] among the cluster's triangles;
/// with `any`, the first one found. Returns false (and leaves `hit`) when there is none.
inline bool intersect_watertight(const WatertightRay& r, const TriangleCluster& c, float tnear, float tfar,
                                 TriangleHit& hit, bool any = false) {
  // Sheared vertex coordinates and edge functions (e[i]: the edge opposite vertex i),
  // four triangles at once.
  const Float4 ox = Float4{} + r.origin[r.kx], oy = Float4{} + r.origin[r.ky], oz = Float4{} + r.origin[r.kz];
  Float4 x[3], y[3], z[3];
  for (int i = 0; i < 3; ++i) {
    const Float4 dz = c.p[i][r.kz] - oz;
    x[i] = (c.p[i][r.kx] - ox) - r.sx * dz;
    y[i] = (c.p[i][r.ky] - oy) - r.sy * dz;
    z[i] = r.sz * dz;
  }
  const Float4 e0 = x[2] * y[1] - y[2] * x[1];
  const Float4 e1 = x[0] * y[2] - y[0] * x[2];
  const Float4 e2 = x[1] * y[0] - y[1] * x[0];
  // Most clusters a ray reaches are missed: leave before t unless some lane's edge
  // functions have no opposite signs. Lanes whose float signs all agree (all > 0 or
  // all < 0) and whose det and t*det are finite take the float path; the others (a 0,
  // or overflow) go to double.
  const Mask4 any_neg = (e0 < 0) | (e1 < 0) | (e2 < 0), any_pos = (e0 > 0) | (e1 > 0) | (e2 > 0);
  const unsigned live = (1u << c.count) - 1u;
  if (!(detail::lane_bits(~(any_neg & any_pos)) & live)) return false;
  const Float4 det = e0 + e1 + e2, tt = e0 * z[0] + e1 * z[1] + e2 * z[2];
  const Mask4 all_pos = (e0 > 0) & (e1 > 0) & (e2 > 0), all_neg = (e0 < 0) & (e1 < 0) & (e2 < 0);
  const Mask4 finite = (det - det == 0) & (tt - tt == 0);
  const Mask4 agree = (all_pos | all_neg) & finite;
  // t in (tnear, tfar], scaled by det and with det's sign folded in, before dividing;
  // dt is pbrt-v4's bound on the error of t, scaled the same way (deltaT |det|). Lanes
  // within dt of tnear are decided in double (plane_t).
  const Mask4 sign = (Mask4)det & (Mask4{} + std::int32_t(0x80000000u));
  const Float4 abs_det = (Float4)((Mask4)det ^ sign), signed_t = (Float4)((Mask4)tt ^ sign);
  constexpr float g2 = error_gamma(2), g3 = error_gamma(3), g5 = error_gamma(5);
  const Float4 max_x = detail::max4(detail::max4(detail::abs4(x[0]), detail::abs4(x[1])), detail::abs4(x[2]));
  const Float4 max_y = detail::max4(detail::max4(detail::abs4(y[0]), detail::abs4(y[1])), detail::abs4(y[2]));
  const Float4 max_z = detail::max4(detail::max4(detail::abs4(z[0]), detail::abs4(z[1])), detail::abs4(z[2]));
  const Float4 max_e = detail::max4(detail::max4(detail::abs4(e0), detail::abs4(e1)), detail::abs4(e2));
  const Float4 delta_x = g5 * (max_x + max_z), delta_y = g5 * (max_y + max_z), delta_z = g3 * max_z;
  const Float4 delta_e = 2 * (g2 * max_x * max_y + delta_y * max_x + delta_x * max_y);
  const Float4 dt = 3 * (g3 * max_e * max_z + delta_e * max_z + delta_z * max_e);
  const Float4 near = tnear * abs_det;
  const Mask4 in_range = (signed_t > near - dt) & (signed_t <= tfar * abs_det);
  const unsigned fast = detail::lane_bits(agree & in_range) & live;
  const unsigned slow = detail::lane_bits(~(any_neg & any_pos) & ~agree) & live;
  const unsigned unsure = detail::lane_bits(signed_t <= near + dt);
  if (!(fast | slow)) return false;
  bool found = false;
  for (unsigned l = 0; l < TriangleCluster::kLanes; ++l) {
    if (!(((fast | slow) >> l) & 1u)) continue;
    TriangleHit h;
    const float inv = 1.0f / det[l];
    if (((fast >> l) & 1u) && std::isfinite(inv)) {
      h.t = tt[l] * inv;
      h.u = e1[l] * inv;
      h.v = e2[l] * inv;
    } else {
      const float lx[3] = {x[0][l], x[1][l], x[2][l]}, ly[3] = {y[0][l], y[1][l], y[2][l]};
      if (!detail::watertight_double(lx, ly, h)) continue;
      h.t = std::numeric_limits<float>::quiet_NaN();  // from the plane below
    }
    if (((unsure >> l) & 1u) || !std::isfinite(h.t)) {
      const double t = detail::plane_t(c, l, r.origin, r.direction);
      if (!(t > double(tnear) && t <= double(tfar))) continue;
      h.t = float(t);  // rounding keeps it <= tfar (a float); it may land on tnear
    }
    if (!(h.t > tnear && h.t <= tfar)) continue;
    h.lane = int(l);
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
  TriangleCluster c{};
  set_triangle(c, 0, p0, p1, p2);
  c.count = 1;
  return intersect_watertight(make_watertight_ray(origin, direction), c, tnear, tfar, hit);
}

}  // namespace strata
