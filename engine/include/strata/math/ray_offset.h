// Secondary-ray origins that never re-hit the surface they leave, at any scale: the
// hit point is rebuilt from barycentrics and carries a conservative bound on its
// floating-point error (per axis, from the magnitudes that went into it, as pbrt-v4
// does); the origin moves along the geometric normal just past that error box and
// one more float step away. Offsets scale with the scene: 1e-4-sized scenes get
// 1e-4-sized offsets, not the fixed 2^-16 of Wächter & Binder's near-origin rule.
#pragma once

#include <cmath>
#include <limits>

#include "strata/math/float_error.h"
#include "strata/math/transform.h"
#include "strata/math/vec.h"

namespace strata {

/// Error bound of p = w0 + (w1 - w0) b1 + (w2 - w0) b2 where w_i = to_world(q_i) were
/// computed in float: transform (3 multiply-adds per axis) then interpolation.
inline Vec3 triangle_point_error(const Affine& to_world, const Vec3& q0, const Vec3& q1, const Vec3& q2) {
  Vec3 sum(0.0f);
  for (const Vec3* q : {&q0, &q1, &q2})
    for (int k = 0; k < 3; ++k)
      sum[k] += std::abs(to_world.m[4 * k]) * std::abs(q->x) + std::abs(to_world.m[4 * k + 1]) * std::abs(q->y) +
                std::abs(to_world.m[4 * k + 2]) * std::abs(q->z) + std::abs(to_world.m[4 * k + 3]);
  return sum * error_gamma(12);
}

/// The same bound when w0, w1, w2 are the traced triangle's own float vertices (a
/// flattened mesh): only the interpolation rounds, within gamma(4) (2|w0| + |w1| + |w2|);
/// kept at the transformed bound's gamma(12) and 3|w0|, and it reads no object-space
/// vertices.
inline Vec3 traced_triangle_point_error(const Vec3& w0, const Vec3& w1, const Vec3& w2) {
  return (abs(w0) * 3.0f + abs(w1) + abs(w2)) * error_gamma(12);
}

/// `n` is the geometric normal on the side the new ray leaves to (need not be unit).
inline Vec3 offset_ray_origin(const Vec3& p, const Vec3& p_error, const Vec3& n) {
  const float d = std::abs(n.x) * p_error.x + std::abs(n.y) * p_error.y + std::abs(n.z) * p_error.z;
  const Vec3 offset = n * d;
  Vec3 po = p + offset;
  for (int k = 0; k < 3; ++k) {  // round away from the surface
    if (offset[k] > 0) po[k] = next_float_up(po[k]);
    else if (offset[k] < 0) po[k] = next_float_down(po[k]);
  }
  return po;
}

}  // namespace strata
