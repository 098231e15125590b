// Rotations as Cycles' Mapping and Vector Rotate nodes build them: Euler XYZ angles to
// a 3x3 matrix (Cycles' euler_to_transform) and Rodrigues' rotation about a unit axis
// (Cycles' rotate_around_axis), with the same products in the same order.
#pragma once

#include <cmath>

#include "strata/math/vec.h"

// A namespace of their own: other node families define helpers of these names.
namespace strata::shader::vector_ops {

/// Rows of a rotation matrix.
struct Rotation3 {
  Vec3 x, y, z;
  Vec3 apply(const Vec3& a) const { return {dot(x, a), dot(y, a), dot(z, a)}; }
  Vec3 apply_transposed(const Vec3& a) const {
    return {x.x * a.x + y.x * a.y + z.x * a.z, x.y * a.x + y.y * a.y + z.y * a.z,
            x.z * a.x + y.z * a.y + z.z * a.z};
  }
};

inline Rotation3 euler_to_rotation(const Vec3& euler) {
  const float cx = std::cos(euler.x), cy = std::cos(euler.y), cz = std::cos(euler.z);
  const float sx = std::sin(euler.x), sy = std::sin(euler.y), sz = std::sin(euler.z);
  Rotation3 t;
  t.x = Vec3(cy * cz, sy * sx * cz - cx * sz, sy * cx * cz + sx * sz);
  t.y = Vec3(cy * sz, sy * sx * sz + cx * cz, sy * cx * sz - sx * cz);
  t.z = Vec3(-sy, cy * sx, cy * cx);
  return t;
}

inline Vec3 rotate_around_axis(const Vec3& p, const Vec3& axis, float angle) {
  const float c = std::cos(angle), s = std::sin(angle), k = 1 - c;
  return {((c + k * axis.x * axis.x) * p.x) + ((k * axis.x * axis.y - axis.z * s) * p.y) +
              ((k * axis.x * axis.z + axis.y * s) * p.z),
          ((k * axis.x * axis.y + axis.z * s) * p.x) + ((c + k * axis.y * axis.y) * p.y) +
              ((k * axis.y * axis.z - axis.x * s) * p.z),
          ((k * axis.x * axis.z - axis.y * s) * p.x) + ((k * axis.y * axis.z + axis.x * s) * p.y) +
              ((c + k * axis.z * axis.z) * p.z)};
}

/// Cycles' safe_normalize: `a` unchanged when its length is 0.
inline Vec3 safe_normalize(const Vec3& a) {
  const float t = length(a);
  return t != 0.0f ? a * (1.0f / t) : a;
}

/// Cycles' safe_divide of vectors: 0 where the divisor is 0.
inline Vec3 safe_divide(const Vec3& a, const Vec3& b) {
  return {b.x != 0.0f ? a.x / b.x : 0.0f, b.y != 0.0f ? a.y / b.y : 0.0f, b.z != 0.0f ? a.z / b.z : 0.0f};
}

}  // namespace strata::shader::vector_ops
