// The Gradient Texture's seven ramps of a point, as Cycles computes them (the node
// clamps the result to [0, 1]), with the multiply-adds its compiled code fuses rounded
// once.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "strata/math/vec.h"

namespace strata::shader {

/// Blender's gradient types, in the order of their names (texture_nodes.cpp).
enum class GradientType : std::uint8_t { Linear, Quadratic, Easing, Diagonal, Spherical, QuadraticSphere, Radial };

inline float gradient(const Vec3& p, GradientType type) {
  constexpr float kTwoPi = 6.28318530717958647692f;
  switch (type) {
    case GradientType::Linear: return p.x;
    case GradientType::Quadratic: {
      const float r = std::max(p.x, 0.0f);
      return r * r;
    }
    case GradientType::Easing: {
      const float r = std::min(std::max(p.x, 0.0f), 1.0f);
      const float t = r * r;
      return std::fma(3.0f, t, -(2.0f * t * r));
    }
    case GradientType::Diagonal: return (p.x + p.y) * 0.5f;
    case GradientType::Radial: return std::atan2(p.y, p.x) / kTwoPi + 0.5f;
    case GradientType::Spherical:
    case GradientType::QuadraticSphere: {
      // Biased so that a unit vector gives exactly 0.
      const float r = std::max(0.999999f - std::sqrt(std::fma(p.z, p.z, std::fma(p.x, p.x, p.y * p.y))), 0.0f);
      return type == GradientType::QuadraticSphere ? r * r : r;
    }
  }
  return 0.0f;
}

}  // namespace strata::shader
