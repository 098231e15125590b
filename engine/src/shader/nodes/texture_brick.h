// The Brick Texture: rows of bricks (every `offset_frequency`-th row shifted, every
// `squash_frequency`-th row's bricks `squash` times as wide), each brick tinted by an
// integer noise of its row and number, and mortar between them, as Cycles computes it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "strata/math/vec.h"

namespace strata::shader {

/// Cycles' fast integer noise of a brick's number, in [0, 1).
inline float brick_noise(std::uint32_t n) {
  n = (n + 1013u) & 0x7fffffffu;
  n = (n >> 13) ^ n;
  const std::uint32_t nn = (n * (n * n * 60493u + 19990303u) + 1376312589u) & 0x7fffffffu;
  return 0.5f * (float(nn) / 1073741824.0f);
}

struct BrickSettings {
  float offset = 0.5f, squash = 1.0f;
  int offset_frequency = 2, squash_frequency = 2;
  float scale = 5, mortar_size = 0.02f, mortar_smooth = 0.1f, bias = 0, brick_width = 0.5f, row_height = 0.25f;
};

struct BrickPattern {
  float tint = 0, mortar = 0;
};

inline BrickPattern brick_pattern(const Vec3& p, const BrickSettings& s) {
  float brick_width = s.brick_width, offset = 0.0f;
  const int row = int(std::floor(p.y / s.row_height));
  if (s.offset_frequency != 0 && s.squash_frequency != 0) {
    brick_width *= (row % s.squash_frequency) != 0 ? 1.0f : s.squash;
    offset = (row % s.offset_frequency) != 0 ? 0.0f : brick_width * s.offset;
  }
  const int brick = int(std::floor((p.x + offset) / brick_width));
  // The multiply-adds here are rounded once, as Cycles' compiled code fuses them.
  const float x = std::fma(-brick_width, float(brick), p.x + offset);
  const float y = std::fma(-s.row_height, float(row), p.y);
  const std::uint32_t key = (std::uint32_t(row) << 16) + (std::uint32_t(brick) & 0xFFFFu);
  const float t = brick_noise(key) + s.bias;
  BrickPattern r;
  r.tint = t > 0.0f ? std::min(t, 1.0f) : 0.0f;
  float min_dist = std::min(std::min(x, y), std::min(brick_width - x, s.row_height - y));
  if (min_dist >= s.mortar_size) {
    r.mortar = 0.0f;
  } else if (s.mortar_smooth == 0.0f) {
    r.mortar = 1.0f;
  } else {
    min_dist = 1.0f - min_dist / s.mortar_size;
    const float f = min_dist / s.mortar_smooth, ff = f * f;
    r.mortar = min_dist < s.mortar_smooth ? std::fma(3.0f, ff, -(2.0f * ff * f)) : 1.0f;
  }
  return r;
}

/// The texture's colour: the bricks' two colours mixed by the tint, mortar over them
/// (each weighted sum's second product fused, as Cycles' compiled code rounds it).
inline Vec3 brick_color(const BrickPattern& b, Vec3 color1, const Vec3& color2, const Vec3& mortar) {
  const auto mix = [](const Vec3& a, float wa, const Vec3& b, float wb) {
    return Vec3(std::fma(wb, b.x, wa * a.x), std::fma(wb, b.y, wa * a.y), std::fma(wb, b.z, wa * a.z));
  };
  if (b.mortar != 1.0f) color1 = mix(color1, 1.0f - b.tint, color2, b.tint);
  return mix(color1, 1.0f - b.mortar, mortar, b.mortar);
}

}  // namespace strata::shader
