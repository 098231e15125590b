// The Magic Texture: Blender's nested sines and cosines of a point, `depth` levels
// deep, as Cycles computes them.
#pragma once

#include <cmath>

#include "strata/math/vec.h"

namespace strata::shader {

inline Vec3 magic_texture(const Vec3& p, float scale, int depth, float distortion) {
  constexpr float kTwoPi = 6.28318530717958647692f;
  // Cycles wraps the point into a period first, so that large coordinates keep their
  // precision and never make an infinite argument.
  const float px = std::fmod(p.x, kTwoPi), py = std::fmod(p.y, kTwoPi), pz = std::fmod(p.z, kTwoPi);
  float x = std::sin((px + py + pz) * 5.0f * scale);
  float y = std::cos((-px + py - pz) * 5.0f * scale);
  float z = -std::cos((-px - py + pz) * 5.0f * scale);
  if (depth > 0) {
    x *= distortion;
    z *= distortion;
    // y's scaled value has one use, which Cycles' compiled code fuses with it.
    y = -std::cos(std::fma(-y, distortion, x) + z) * distortion;
    if (depth > 1) x = std::cos(x - y - z) * distortion;
    if (depth > 2) z = std::sin(-x - y - z) * distortion;
    if (depth > 3) x = -std::cos(-x + y - z) * distortion;
    if (depth > 4) y = -std::sin(-x + y + z) * distortion;
    if (depth > 5) y = -std::cos(-x + y + z) * distortion;
    if (depth > 6) x = std::cos(x + y + z) * distortion;
    if (depth > 7) z = std::sin(x + y - z) * distortion;
    if (depth > 8) x = -std::cos(-x - y + z) * distortion;
    if (depth > 9) y = -std::sin(x - y + z) * distortion;
  }
  if (distortion != 0.0f) {
    const float d = distortion * 2.0f;
    x /= d;
    y /= d;
    z /= d;
  }
  return {0.5f - x, 0.5f - y, 0.5f - z};
}

}  // namespace strata::shader
