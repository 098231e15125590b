// Bounds on the rounding error of float arithmetic (Higham; pbrt-v4 section 6.8).
#pragma once

#include <limits>

namespace strata {

/// gamma(n) = n u / (1 - n u), u = 2^-24: the bound on n rounded float operations.
constexpr float error_gamma(int n) {
  constexpr float u = std::numeric_limits<float>::epsilon() * 0.5f;
  return (float(n) * u) / (1.0f - float(n) * u);
}

}  // namespace strata
