// A texture node's own mapping (Blender's TexMapping: translation, rotation, scale,
// the vector type and the axes' projection), as the one affine matrix Cycles'
// TextureMapping makes of it and applies to the texture's vector first.
#pragma once

#include <array>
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
using Affine34 = std::array<double, 12>;

namespace texmap {

inline Affine34 multiply(const Affine34& a, const Affine34& b) {
  Affine34 r{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      double s = j == 3 ? a[std::size_t(i * 4 + 3)] : 0.0;
      for (int k = 0; k < 3; ++k) s += a[std::size_t(i * 4 + k)] * b[std::size_t(k * 4 + j)];
      r[std::size_t(i * 4 + j)] = s;
    }
  }
  return r;
}

inline Affine34 diagonal(double x, double y, double z) { return {x, 0, 0, 0, 0, y, 0, 0, 0, 0, z, 0}; }

/// Rotation about axis `axis` (0 x, 1 y, 2 z) by `angle`, right handed.
inline Affine34 rotation(int axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  switch (axis) {
    case 0: return {1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0};
    case 1: return {c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0};
    default: return {c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0};
  }
}

/// Blender's XYZ Euler rotation: about x first, then y, then z.
inline Affine34 euler(const Vec3& r) {
  return multiply(rotation(2, r.z), multiply(rotation(1, r.y), rotation(0, r.x)));
}

inline Affine34 inverse(const Affine34& m) {
  const auto a = [&](int i, int j) { return m[std::size_t(i * 4 + j)]; };
  const double det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
                     a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
                     a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
  Affine34 r{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      // The cofactor of (j, i) over the determinant.
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      r[std::size_t(i * 4 + j)] = (a(r0, c0) * a(r1, c1) - a(r0, c1) * a(r1, c0)) / det;
    }
  }
  for (int i = 0; i < 3; ++i)
    r[std::size_t(i * 4 + 3)] = -(r[std::size_t(i * 4)] * a(0, 3) + r[std::size_t(i * 4 + 1)] * a(1, 3) +
                                  r[std::size_t(i * 4 + 2)] * a(2, 3));
  return r;
}

inline Affine34 transposed_linear(const Affine34& m) {
  Affine34 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[std::size_t(i * 4 + j)] = m[std::size_t(j * 4 + i)];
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
      projection[std::size_t(row * 4 + int(m.axes[std::size_t(row)]) - 1)] = 1.0;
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
      mat = texmap::inverse(texmap::multiply(translate, texmap::multiply(rotate, scale)));
      break;
    case TexMappingType::Point: mat = texmap::multiply(translate, texmap::multiply(rotate, scale)); break;
    case TexMappingType::Vector: mat = texmap::multiply(rotate, scale); break;
    case TexMappingType::Normal:
      mat = texmap::transposed_linear(texmap::inverse(texmap::multiply(rotate, scale)));
      break;
  }
  return texmap::multiply(mat, projection);
}

/// `m` (12 floats, row major) applied to the point `v`; normalised (0 stays 0) when
/// `normalize_result`, as Cycles does for normals.
inline Vec3 apply_texture_mapping(const float* m, const Vec3& v, bool normalize_result) {
  Vec3 r(m[0] * v.x + m[1] * v.y + m[2] * v.z + m[3], m[4] * v.x + m[5] * v.y + m[6] * v.z + m[7],
         m[8] * v.x + m[9] * v.y + m[10] * v.z + m[11]);
  if (normalize_result) {
    const float len = length(r);
    r = len != 0.0f ? r / len : Vec3(0.0f);
  }
  return r;
}

}  // namespace strata::shader
