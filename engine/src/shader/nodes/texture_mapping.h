// A texture node's own mapping (Blender's TexMapping: translation, rotation, scale,
// the vector type and the axes' projection), as the one affine matrix Cycles'
// TextureMapping makes of it and applies to the texture's vector first.
#pragma once

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>

#include "strata/math/vec.h"

namespace strata::shader {

/// Blender's TexMapping vector types and axis choices, in the order of their names
/// (texture_nodes.cpp).
enum class TexMappingType : std::uint8_t { Point, Texture, Vector, Normal };
enum class TexMappingAxis : std::uint8_t { None, X, Y, Z };

struct TexMappingDesc {
  Vec3 translation{0.0f}, rotation{0.0f}, scale{1.0f};
  TexMappingType type = TexMappingType::Point;
  std::array<TexMappingAxis, 3> axes{TexMappingAxis::X, TexMappingAxis::Y, TexMappingAxis::Z};

  /// Cycles skips the mapping exactly when nothing moves the vector.
  bool is_identity() const {
    return translation == Vec3(0.0f) && rotation == Vec3(0.0f) && scale == Vec3(1.0f) &&
           axes[0] == TexMappingAxis::X && axes[1] == TexMappingAxis::Y && axes[2] == TexMappingAxis::Z;
  }
};

/// A 3x4 matrix, row major: a vector maps to (row . (v, 1)) per row.
using Affine34 = std::array<float, 12>;

// The matrix is made in floats with the operations and roundings of Cycles' own
// Transform code, so that the mapped coordinates agree with Cycles' to the bit.
namespace texmap {

inline float at(const Affine34& m, int row, int column) { return m[std::size_t(row * 4 + column)]; }

/// Cycles' float4 dot product: two pairwise sums.
inline float dot4(float a0, float a1, float a2, float a3, float b0, float b1, float b2, float b3) {
  return (a0 * b0 + a1 * b1) + (a2 * b2 + a3 * b3);
}

/// a b as Cycles' Transform product (of the 4x4 matrices with a last row 0 0 0 1).
inline Affine34 multiply(const Affine34& a, const Affine34& b) {
  Affine34 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      r[std::size_t(i * 4 + j)] = dot4(at(a, i, 0), at(a, i, 1), at(a, i, 2), at(a, i, 3), at(b, 0, j), at(b, 1, j),
                                       at(b, 2, j), j == 3 ? 1.0f : 0.0f);
  return r;
}

inline Affine34 diagonal(float x, float y, float z) { return {x, 0, 0, 0, 0, y, 0, 0, 0, 0, z, 0}; }

/// Cycles' transform_rotate about the unit axis `a`.
inline Affine34 rotation(float angle, const Vec3& a) {
  const float s = std::sin(angle), c = std::cos(angle), t = 1.0f - c;
  return {a.x * a.x * t + c,       a.x * a.y * t - s * a.z, a.x * a.z * t + s * a.y, 0.0f,
          a.y * a.x * t + s * a.z, a.y * a.y * t + c,       a.y * a.z * t - s * a.x, 0.0f,
          a.z * a.x * t - s * a.y, a.z * a.y * t + s * a.x, a.z * a.z * t + c,       0.0f};
}

/// Blender's XYZ Euler rotation: about x first, then y, then z.
inline Affine34 euler(const Vec3& r) {
  return multiply(multiply(rotation(r.z, Vec3(0, 0, 1)), rotation(r.y, Vec3(0, 1, 0))), rotation(r.x, Vec3(1, 0, 0)));
}

/// Cycles' cross product in its AVX2 matrix inverse: each component's first product
/// fused into the difference.
inline Vec3 cross_fused(const Vec3& a, const Vec3& b) {
  return {std::fma(a.y, b.z, -(a.z * b.y)), std::fma(a.z, b.x, -(a.x * b.z)), std::fma(a.x, b.y, -(a.y * b.x))};
}

inline float dot3(const Vec3& a, const Vec3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }

/// Cycles' transform_inverse (its AVX2 implementation, which matches Embree's).
inline Affine34 inverse(const Affine34& m) {
  Vec3 x(at(m, 0, 0), at(m, 1, 0), at(m, 2, 0)), y(at(m, 0, 1), at(m, 1, 1), at(m, 2, 1));
  Vec3 z(at(m, 0, 2), at(m, 1, 2), at(m, 2, 2));
  const Vec3 w(at(m, 0, 3), at(m, 1, 3), at(m, 2, 3));
  float det = dot3(x, cross_fused(y, z));
  if (det == 0.0f) {  // degenerate: Cycles nudges the diagonal and tries again
    x.x += 1e-8f;
    y.y += 1e-8f;
    z.z += 1e-8f;
    det = dot3(x, cross(y, z));
    if (det == 0.0f) det = FLT_MAX;
  }
  const Vec3 rows[3] = {cross_fused(y, z) / det, cross_fused(z, x) / det, cross_fused(x, y) / det};
  Affine34 r{};
  for (int i = 0; i < 3; ++i) {
    r[std::size_t(i * 4)] = rows[i].x;
    r[std::size_t(i * 4 + 1)] = rows[i].y;
    r[std::size_t(i * 4 + 2)] = rows[i].z;
    r[std::size_t(i * 4 + 3)] = -dot3(rows[i], w);
  }
  return r;
}

inline Affine34 transposed_linear(const Affine34& m) {
  Affine34 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[std::size_t(i * 4 + j)] = at(m, j, i);
  return r;
}

}  // namespace texmap

/// The matrix Cycles' TextureMapping::compute_transform makes: the axes' projection,
/// then the scale, rotation and translation (Texture: their inverse; Vector: no
/// translation; Normal: the inverse transpose, normalised after).
inline Affine34 texture_mapping_matrix(const TexMappingDesc& m) {
  Affine34 projection{};
  for (int row = 0; row < 3; ++row)
    if (m.axes[std::size_t(row)] != TexMappingAxis::None)
      projection[std::size_t(row * 4 + int(m.axes[std::size_t(row)]) - 1)] = 1.0f;
  Vec3 s = m.scale;
  if (m.type == TexMappingType::Texture || m.type == TexMappingType::Normal) {
    for (int i = 0; i < 3; ++i)  // keeps the matrix invertible
      if (std::fabs(s[i]) < 1e-5f) s[i] = (s[i] < 0.0f ? -1.0f : 1.0f) * 1e-5f;
  }
  const Affine34 scale = texmap::diagonal(s.x, s.y, s.z);
  const Affine34 rotate = texmap::euler(m.rotation);
  Affine34 translate = texmap::diagonal(1, 1, 1);
  translate[3] = m.translation.x;
  translate[7] = m.translation.y;
  translate[11] = m.translation.z;
  Affine34 mat{};
  switch (m.type) {
    case TexMappingType::Texture:
      mat = texmap::inverse(texmap::multiply(texmap::multiply(translate, rotate), scale));
      break;
    case TexMappingType::Point: mat = texmap::multiply(texmap::multiply(translate, rotate), scale); break;
    case TexMappingType::Vector: mat = texmap::multiply(rotate, scale); break;
    case TexMappingType::Normal:
      mat = texmap::transposed_linear(texmap::inverse(texmap::multiply(rotate, scale)));
      break;
  }
  return texmap::multiply(mat, projection);
}

/// `m` (12 floats, row major) applied to the point `v` as Cycles' transform_point
/// (fused, from z to x); normalised (0 stays 0) when `normalize_result`, as Cycles
/// does for normals.
inline Vec3 apply_texture_mapping(const float* m, const Vec3& v, bool normalize_result) {
  const auto row = [&](int i) {
    const float* r = m + 4 * i;
    return std::fma(v.x, r[0], std::fma(v.y, r[1], std::fma(v.z, r[2], r[3])));
  };
  Vec3 r(row(0), row(1), row(2));
  if (normalize_result) {
    const float len = length(r);
    if (len != 0.0f) r = r * (1.0f / len);  // Cycles' safe_normalize
  }
  return r;
}

}  // namespace strata::shader
