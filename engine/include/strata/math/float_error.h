// Bounds on the rounding error of float arithmetic (Higham; pbrt-v4 section 6.8).
#pragma once

#include <bit>
#include <cstdint>
#include <limits>

namespace strata {

/// gamma(n) = n u / (1 - n u), u = 2^-24: the bound on n rounded float operations.
constexpr float error_gamma(int n) {
  constexpr float u = std::numeric_limits<float>::epsilon() * 0.5f;
  return (float(n) * u) / (1.0f - float(n) * u);
}

/// The next float above v (std::nextafter(v, +inf), inline: libm's call ran six
/// times a bounce for the ray offsets); +inf and NaN stay, -0 steps up like +0.
constexpr float next_float_up(float v) {
  if (v != v || v == std::numeric_limits<float>::infinity()) return v;
  if (v == 0.0f) v = 0.0f;  // -0 to +0
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
  return std::bit_cast<float>(v >= 0.0f ? bits + 1 : bits - 1);
}

/// The next float below v (std::nextafter(v, -inf)); -inf and NaN stay, +0 steps down
/// like -0.
constexpr float next_float_down(float v) {
  if (v != v || v == -std::numeric_limits<float>::infinity()) return v;
  if (v == 0.0f) v = -0.0f;
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
  return std::bit_cast<float>(v > 0.0f ? bits - 1 : bits + 1);
}

}  // namespace strata
