// Affine transforms (3x4, row-major) in double for placement and in float for the
// kernel, built from the scene description's 4x4 matrices (math/matrix4.h).
#pragma once

#include <array>
#include <cmath>

#include "strata/math/matrix4.h"
#include "strata/math/vec.h"

namespace strata {

template <typename T>
struct AffineT {
  std::array<T, 12> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};  ///< rows of [R | t]

  static AffineT from_matrix(const Matrix4d& a) {
    AffineT r;
    for (int i = 0; i < 12; ++i) r.m[i] = T(a[i]);
    return r;
  }
  template <typename U>
  static AffineT from(const AffineT<U>& a) {
    AffineT r;
    for (int i = 0; i < 12; ++i) r.m[i] = T(a.m[i]);
    return r;
  }
  Vec3T<T> point(const Vec3T<T>& p) const {
    return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
            m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
  }
  Vec3T<T> vector(const Vec3T<T>& v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[4] * v.x + m[5] * v.y + m[6] * v.z,
            m[8] * v.x + m[9] * v.y + m[10] * v.z};
  }
  Vec3T<T> column(int c) const { return {m[c], m[4 + c], m[8 + c]}; }
  Vec3T<T> translation() const { return column(3); }
  void translate(const Vec3T<T>& d) { m[3] += d.x; m[7] += d.y; m[11] += d.z; }
  T determinant3() const {
    return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
           m[2] * (m[4] * m[9] - m[5] * m[8]);
  }
  /// Cofactor matrix of the 3x3 part (the inverse transposed times the determinant):
  /// maps normals up to scale, also where the inverse does not exist.
  AffineT cofactor_matrix() const {
    AffineT r;
    r.m = {m[5] * m[10] - m[6] * m[9], m[6] * m[8] - m[4] * m[10], m[4] * m[9] - m[5] * m[8], 0,
           m[2] * m[9] - m[1] * m[10], m[0] * m[10] - m[2] * m[8], m[1] * m[8] - m[0] * m[9], 0,
           m[1] * m[6] - m[2] * m[5],  m[2] * m[4] - m[0] * m[6],  m[0] * m[5] - m[1] * m[4], 0};
    return r;
  }
  /// The inverse affine map (zero where the 3x3 part is singular).
  AffineT inverse() const {
    const AffineT n = normal_matrix();  // (R^-1)^T
    AffineT r;
    r.m = {n.m[0], n.m[4], n.m[8], 0, n.m[1], n.m[5], n.m[9], 0, n.m[2], n.m[6], n.m[10], 0};
    const Vec3T<T> t = r.vector(translation());
    r.m[3] = -t.x;
    r.m[7] = -t.y;
    r.m[11] = -t.z;
    return r;
  }
  /// Transpose of the inverse of the 3x3 part (maps normals); the 4th column is 0.
  AffineT normal_matrix() const {
    const T det = determinant3();
    const T inv = det != T(0) ? T(1) / det : T(0);
    AffineT r = cofactor_matrix();
    for (T& v : r.m) v *= inv;
    return r;
  }
};

/// Whether `a`'s last row is (0, 0, 0, 1) (to rounding): Blender's object matrices are
/// affine, and the 3x4 transforms drop that row.
inline bool is_affine_matrix(const Matrix4d& a) {
  constexpr double kTolerance = 1e-6;
  return std::abs(a[12]) <= kTolerance && std::abs(a[13]) <= kTolerance && std::abs(a[14]) <= kTolerance &&
         std::abs(a[15] - 1) <= kTolerance;
}

using Affine = AffineT<float>;
using Affined = AffineT<double>;

}  // namespace strata
