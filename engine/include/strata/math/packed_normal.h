// Unit vectors in 32 bits: the octahedral map with 2 x 16-bit signed-normalised
// coordinates, encoded "precisely" (of the four codes around the exact position,
// the one whose decoded vector is closest). Maximum error 0.00247 deg over the sphere
// (tests/cpp/math/packed_normal_test.cpp), axis-aligned vectors exact, and every input
// - including (0, 0, -1), zero, denormals and NaN - gives a finite unit vector.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "strata/math/vec.h"

namespace strata {

namespace packed_normal_detail {

inline float sign_not_zero(float v) { return v < 0 ? -1.0f : 1.0f; }
inline std::int16_t to_snorm16(float v) { return std::int16_t(std::clamp(v, -1.0f, 1.0f) * 32767.0f); }
inline float from_snorm16(std::int16_t v) { return std::max(-1.0f, float(v) / 32767.0f); }

inline Vec3 decode_xy(float x, float y) {
  Vec3 n{x, y, 1.0f - std::abs(x) - std::abs(y)};
  if (n.z < 0) {
    const float ox = n.x;
    n.x = (1.0f - std::abs(n.y)) * sign_not_zero(ox);
    n.y = (1.0f - std::abs(ox)) * sign_not_zero(n.y);
  }
  return normalize(n);
}

/// decode_xy in double: the search compares errors of ~1e-9, below float's epsilon.
inline Vec3d decode_xy_precise(double x, double y) {
  Vec3d n{x, y, 1.0 - std::abs(x) - std::abs(y)};
  if (n.z < 0) {
    const double ox = n.x;
    n.x = (1.0 - std::abs(n.y)) * (ox < 0 ? -1.0 : 1.0);
    n.y = (1.0 - std::abs(ox)) * (n.y < 0 ? -1.0 : 1.0);
  }
  return normalize(n);
}

inline std::uint32_t pack(std::int16_t x, std::int16_t y) {
  return std::uint32_t(std::uint16_t(x)) | (std::uint32_t(std::uint16_t(y)) << 16);
}

}  // namespace packed_normal_detail

inline Vec3 unpack_unit_vector(std::uint32_t code) {
  using namespace packed_normal_detail;
  return decode_xy(from_snorm16(std::int16_t(code & 0xffffu)), from_snorm16(std::int16_t(code >> 16)));
}

inline std::uint32_t pack_unit_vector(const Vec3& v) {
  using namespace packed_normal_detail;
  const float l1 = std::abs(v.x) + std::abs(v.y) + std::abs(v.z);
  if (!(l1 > 0) || !std::isfinite(l1)) return pack(0, 0);  // no direction: +Z
  const Vec3 n = normalize(v / l1);  // rescaled first: denormals survive normalisation
  float x = n.x / (std::abs(n.x) + std::abs(n.y) + std::abs(n.z));
  float y = n.y / (std::abs(n.x) + std::abs(n.y) + std::abs(n.z));
  if (n.z < 0) {
    const float ox = x;
    x = (1.0f - std::abs(y)) * sign_not_zero(ox);
    y = (1.0f - std::abs(ox)) * sign_not_zero(y);
  }
  // The best of the four codes around (x, y).
  const float fx = std::floor(std::clamp(x, -1.0f, 1.0f) * 32767.0f), fy = std::floor(std::clamp(y, -1.0f, 1.0f) * 32767.0f);
  const Vec3d nd(n);
  std::uint32_t best = 0;
  double best_dot = -2.0;
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy) {
      const auto cx = std::int16_t(std::clamp(fx + float(dx), -32767.0f, 32767.0f));
      const auto cy = std::int16_t(std::clamp(fy + float(dy), -32767.0f, 32767.0f));
      const double d = dot(decode_xy_precise(from_snorm16(cx), from_snorm16(cy)), nd);
      if (d > best_dot) {
        best_dot = d;
        best = pack(cx, cy);
      }
    }
  return best;
}

}  // namespace strata
