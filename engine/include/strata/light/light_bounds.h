// What the light tree knows of an emitter or a group of emitters (Conty Estevez &
// Kulla 2018; pbrt-v4's LightBounds): a box around them, a cone bounding their
// emission normals (axis, theta_o), how far beyond a normal they emit (theta_e), and
// their power. From these, importance() bounds from above what the group can send to
// a shading point: power x a bound on the emitter cosine / squared distance x a bound
// on the receiver cosine. Only ratios of importances are used, so the common scale
// does not matter, but every emitter type must be on the same one (power).
#pragma once

#include <limits>

#include "strata/light/light.h"
#include "strata/math/vec.h"

namespace strata {

struct EmissiveTriangle;

struct LightBounds {
  Vec3 lo{std::numeric_limits<float>::infinity()}, hi{-std::numeric_limits<float>::infinity()};
  Vec3 axis{0.0f, 0.0f, 1.0f};  ///< unit
  float cos_o = 1.0f;  ///< every emission normal is within acos(cos_o) of axis
  float cos_e = 0.0f;  ///< light leaves within acos(cos_e) of its normal (0: a hemisphere)
  float phi = 0.0f;    ///< power used for selection (luminance)
  bool two_sided = false;  ///< emits on both sides of its normals

  bool empty() const { return !(phi > 0); }
  Vec3 centre() const { return (lo + hi) * 0.5f; }
};

/// Bounds of a lamp (not a sun: suns are chosen outside the tree). Point lamps emit
/// in every direction; spots only inside their cone; area lamps on their front side.
LightBounds light_bounds(const Light& light);
LightBounds triangle_bounds(const EmissiveTriangle& triangle);
/// The smallest bounds containing both (box, cone, power summed).
LightBounds union_bounds(const LightBounds& a, const LightBounds& b);

/// cos(max(0, a - b)) for angles a, b in [0, pi] given by their sines and cosines:
/// the cosine of the smallest angle a direction within b of another can make.
inline float cos_sub_clamped(float sin_a, float cos_a, float sin_b, float cos_b) {
  return cos_a > cos_b ? 1.0f : cos_a * cos_b + sin_a * sin_b;
}
inline float sin_sub_clamped(float sin_a, float cos_a, float sin_b, float cos_b) {
  return cos_a > cos_b ? 0.0f : sin_a * cos_b - cos_a * sin_b;
}
inline float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }

}  // namespace strata
