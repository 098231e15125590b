// Perlin's improved gradient noise in 1 to 4 dimensions, with Cycles' gradients, hashes
// and output scales (signed noise over about [-1, 1], unsigned over [0, 1]), and the
// fractal sum of octaves the Noise and Wave textures use.
//
// Cycles' CPU kernel rounds some of these multiply-adds once (its vector code's
// explicit fused multiply-adds, and those its compiler fuses); std::fma rounds the same
// ones once here, so that the values agree with Cycles' to the bit, which the highest
// octaves (up to 2^15 times the coordinate) and the distortion need.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hash.h"
#include "noise_point.h"

namespace strata::shader {

namespace perlin {

/// 6t^5 - 15t^4 + 10t^3, as Cycles' scalar code (1D) rounds it.
inline float fade(float t) { return t * t * t * std::fma(t, std::fma(t, 6.0f, -15.0f), 10.0f); }
/// The same, as Cycles' vector code (2D to 4D) rounds it.
inline float fade_simd(float t) { return (t * t) * (t * std::fma(t, std::fma(t, 6.0f, -15.0f), 10.0f)); }
inline float negate_if(float value, std::uint32_t condition) { return condition != 0 ? -value : value; }
/// (1 - t) a + t b, as Cycles' vector code rounds it.
inline float lerp(float a, float b, float t) { return std::fma(t, b, (1.0f - t) * a); }

/// x - floor(x), and floor(x) as an integer.
inline float floorfrac(float x, int& i) {
  const float f = std::floor(x);
  i = int(f);
  return x - f;
}

inline float grad1(std::uint32_t hash, float x) {
  const std::uint32_t h = hash & 15u;
  const float g = float(1u + (h & 7u));
  return negate_if(g, h & 8u) * x;
}

inline float grad2(std::uint32_t hash, float x, float y) {
  const std::uint32_t h = hash & 7u;
  const float u = h < 4 ? x : y;
  const float v = 2.0f * (h < 4 ? y : x);
  return negate_if(u, h & 1u) + negate_if(v, h & 2u);
}

inline float grad3(std::uint32_t hash, float x, float y, float z) {
  const std::uint32_t h = hash & 15u;
  const float u = h < 8 ? x : y;
  const float vt = (h == 12 || h == 14) ? x : z;
  const float v = h < 4 ? y : vt;
  return negate_if(u, h & 1u) + negate_if(v, h & 2u);
}

inline float grad4(std::uint32_t hash, float x, float y, float z, float w) {
  const std::uint32_t h = hash & 31u;
  const float u = h < 24 ? x : y;
  const float v = h < 16 ? y : z;
  const float s = h < 8 ? z : w;
  return negate_if(u, h & 1u) + negate_if(v, h & 2u) + negate_if(s, h & 4u);
}

inline std::uint32_t u32(int i) { return std::uint32_t(i); }

inline float noise(const Point1& p) {
  int X;
  const float fx = floorfrac(p[0], X);
  const float u = fade(fx);
  const float a = grad1(hash_uint(u32(X)), fx), b = grad1(hash_uint(u32(X + 1)), fx - 1.0f);
  return a + u * (b - a);
}

inline float noise(const Point2& p) {
  int X, Y;
  const float fx = floorfrac(p[0], X), fy = floorfrac(p[1], Y);
  const float u = fade_simd(fx), v = fade_simd(fy);
  const auto g = [&](int i, int j) { return grad2(hash_uint2(u32(X + i), u32(Y + j)), fx - float(i), fy - float(j)); };
  return lerp(lerp(g(0, 0), g(1, 0), u), lerp(g(0, 1), g(1, 1), u), v);
}

/// The corners' gradients trilinearly mixed at (u, v, w), corner (i, j, k) from `g`:
/// along x first, then y, then z, as Cycles' vector code mixes.
template <typename Gradient>
inline float tri_mix(const Gradient& g, float u, float v, float w) {
  const float z0 = lerp(lerp(g(0, 0, 0), g(1, 0, 0), u), lerp(g(0, 1, 0), g(1, 1, 0), u), v);
  const float z1 = lerp(lerp(g(0, 0, 1), g(1, 0, 1), u), lerp(g(0, 1, 1), g(1, 1, 1), u), v);
  return lerp(z0, z1, w);
}

inline float noise(const Point3& p) {
  int X, Y, Z;
  const float fx = floorfrac(p[0], X), fy = floorfrac(p[1], Y), fz = floorfrac(p[2], Z);
  const auto g = [&](int i, int j, int k) {
    return grad3(hash_uint3(u32(X + i), u32(Y + j), u32(Z + k)), fx - float(i), fy - float(j), fz - float(k));
  };
  return tri_mix(g, fade_simd(fx), fade_simd(fy), fade_simd(fz));
}

inline float noise(const Point4& p) {
  int X, Y, Z, W;
  const float fx = floorfrac(p[0], X), fy = floorfrac(p[1], Y), fz = floorfrac(p[2], Z), fw = floorfrac(p[3], W);
  const float s = fade_simd(fw);
  // Cycles' vectorised 4D noise mixes along w first, then along x, y and z.
  const auto g = [&](int i, int j, int k) {
    const auto at = [&](int l) {
      return grad4(hash_uint4(u32(X + i), u32(Y + j), u32(Z + k), u32(W + l)), fx - float(i), fy - float(j),
                   fz - float(k), fw - float(l));
    };
    return lerp(at(0), at(1), s);
  };
  return tri_mix(g, fade_simd(fx), fade_simd(fy), fade_simd(fz));
}

/// Cycles' (the OSL developers') factors that bring each dimension's noise to about [-1, 1].
template <int N>
inline constexpr float kScale = N == 1 ? 0.2500f : (N == 2 ? 0.6616f : (N == 3 ? 0.9820f : 0.8344f));

}  // namespace perlin

/// Signed noise, about [-1, 1]; 0 where the gradient sum is not finite.
template <int N>
inline float snoise(const Point<N>& p) {
  const float r = perlin::noise(p);
  return perlin::kScale<N> * (std::isfinite(r) ? r : 0.0f);
}

/// snoise(p) + offset, the scaling fused into the sum as Cycles' compiled code does.
template <int N>
inline float snoise_plus(const Point<N>& p, float offset) {
  const float r = perlin::noise(p);
  return std::fma(perlin::kScale<N>, std::isfinite(r) ? r : 0.0f, offset);
}

/// Unsigned noise, about [0, 1] (fused where Cycles' compiled code fuses it).
template <int N>
inline float unoise(const Point<N>& p) {
  if constexpr (N == 2 || N == 3) return std::fma(0.5f, snoise<N>(p), 0.5f);
  else return 0.5f * snoise<N>(p) + 0.5f;
}

/// Octaves of unsigned noise at doubling frequencies, each `roughness` times the last's
/// amplitude, normalised; a fractional `octaves` blends in one more octave.
template <int N>
inline float fractal_noise(const Point<N>& p, float octaves, float roughness) {
  float fscale = 1.0f, amp = 1.0f, maxamp = 0.0f, sum = 0.0f;
  octaves = std::clamp(octaves, 0.0f, 15.0f);
  const float rough = std::clamp(roughness, 0.0f, 1.0f);
  const int n = int(octaves);
  for (int i = 0; i <= n; ++i) {
    sum = std::fma(unoise<N>(p * fscale), amp, sum);
    maxamp += amp;
    amp *= rough;
    fscale *= 2.0f;
  }
  const float rmd = octaves - std::floor(octaves);
  if (rmd == 0.0f) return sum / maxamp;
  const float sum2 = std::fma(unoise<N>(p * fscale), amp, sum) / (maxamp + amp);
  return std::fma(1.0f - rmd, sum / maxamp, rmd * sum2);
}

}  // namespace strata::shader
