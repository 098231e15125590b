// Secondary-ray origins that do not re-hit the surface they leave: Wächter & Binder
// (Ray Tracing Gems, ch. 6) move the point along the geometric normal by a number of
// float ULPs that scales with its coordinates, and by a tiny absolute step near the
// origin. The point must be rebuilt from barycentrics, not from o + t d.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "strata/math/vec.h"

namespace strata {

/// `n` is the geometric normal on the side the new ray leaves to (need not be unit).
inline Vec3 offset_ray_origin(const Vec3& p, const Vec3& n) {
  constexpr float kOrigin = 1.0f / 32.0f, kFloatScale = 1.0f / 65536.0f, kIntScale = 256.0f;
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    const auto offset = std::int32_t(kIntScale * n[k]);
    const auto bits = std::bit_cast<std::int32_t>(p[k]);
    const float moved = std::bit_cast<float>(bits + (p[k] < 0 ? -offset : offset));
    out[k] = std::abs(p[k]) < kOrigin ? p[k] + kFloatScale * n[k] : moved;
  }
  return out;
}

}  // namespace strata
