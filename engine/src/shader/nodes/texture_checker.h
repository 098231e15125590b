// The Checker Texture: unit cubes alternating between two colours, as Cycles computes it.
#pragma once

#include <cmath>
#include <cstdlib>

#include "strata/math/vec.h"

namespace strata::shader {

/// 1 on the first colour's cubes, 0 on the second's.
inline float checker(Vec3 p) {
  // Cycles nudges the point off unit coordinates, where cubes would meet exactly.
  const auto cell = [](float x) { return std::abs(int(std::floor((x + 0.000001f) * 0.999999f))) % 2; };
  const int xi = cell(p.x), yi = cell(p.y), zi = cell(p.z);
  return ((xi == yi) == (zi != 0)) ? 1.0f : 0.0f;
}

}  // namespace strata::shader
