// atan2 and sincos as inline polynomials, for the per-sample trigonometry of the
// spherical rectangle (math/spherical_rectangle.h) and the concentric disk
// (math/sampling.h), where libm's calls (through wrappers) showed in profiles.
// Accuracy is libm's class (tests/cpp/math/fast_trig_test.cpp checks it against double
// precision). Finite inputs only.
#pragma once

#include <cmath>

namespace strata {

/// atan2(y, x) in [-pi, pi]; 0 for (0, 0).
inline float fast_atan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  if (!(hi > 0)) return 0.0f;
  // atan on [0, 1] as t + t^3 P(t^2), degree 17, fitted for the smallest largest
  // relative error (1.7e-8 before float rounding; the leading 1 exact for small t).
  const float t = lo / hi, t2 = t * t;
  float p = 0.0029206809f;
  p = p * t2 - 0.016367886f;
  p = p * t2 + 0.043211795f;
  p = p * t2 - 0.075522095f;
  p = p * t2 + 0.10666002f;
  p = p * t2 - 0.14211054f;
  p = p * t2 + 0.19993773f;
  p = p * t2 - 0.33333153f;
  float a = t + t * t2 * p;
  // pi / 2 and pi as float plus their remainders (float pi lies 8.7e-8 above pi).
  if (ay > ax) a = (1.57079637f - a) - 4.37113883e-8f;
  if (x < 0) a = (3.14159274f - a) - 8.74227766e-8f;
  return std::copysign(a, y);
}

/// sin(a) and cos(a): the argument reduced by multiples j of pi/2 in three parts (the
/// first two short enough that j times them is exact for |j| < 2^8), then Cephes'
/// minimax polynomials on [-pi/4, pi/4].
inline void fast_sincos(float a, float& s, float& c) {
  const float j = std::nearbyint(a * 0.636619772f);
  const float r = ((a - j * 1.5703125f) - j * 4.83870506e-4f) + j * 4.37113883e-8f;
  const float r2 = r * r;
  const float sr = r + r * r2 * ((-1.9515296e-4f * r2 + 8.3321609e-3f) * r2 - 1.6666655e-1f);
  const float cr = 1.0f - 0.5f * r2 + r2 * r2 * ((2.4433157e-5f * r2 - 1.3887316e-3f) * r2 + 4.1666646e-2f);
  const int q = int(j) & 3;
  const float s0 = q & 1 ? cr : sr, c0 = q & 1 ? sr : cr;
  s = q & 2 ? -s0 : s0;
  c = (q + 1) & 2 ? -c0 : c0;
}

}  // namespace strata
