// Points of 1 to 4 dimensions, in which the N-dimensional procedural textures (Noise,
// Voronoi, Musgrave, White Noise) are written once for every dimension, with the
// component-wise arithmetic Cycles' float2/float3/float4 have.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "strata/math/vec.h"

namespace strata::shader {

/// (Arithmetic templates take std::size_t N, so that std::array's size deduces.)
template <int N>
using Point = std::array<float, N>;
using Point1 = Point<1>;
using Point2 = Point<2>;
using Point3 = Point<3>;
using Point4 = Point<4>;

template <std::size_t N>
inline Point<N> operator+(Point<N> a, const Point<N>& b) {
  for (std::size_t i = 0; i < N; ++i) a[i] += b[i];
  return a;
}
template <std::size_t N>
inline Point<N> operator-(Point<N> a, const Point<N>& b) {
  for (std::size_t i = 0; i < N; ++i) a[i] -= b[i];
  return a;
}
template <std::size_t N>
inline Point<N> operator*(Point<N> a, float s) {
  for (std::size_t i = 0; i < N; ++i) a[i] *= s;
  return a;
}
/// a / s as Cycles divides: its float2 and float4 multiply by 1 / s.
template <std::size_t N>
inline Point<N> operator/(Point<N> a, float s) {
  if constexpr (N == 2 || N == 4) {
    const float inv = 1.0f / s;
    for (std::size_t i = 0; i < N; ++i) a[i] *= inv;
  } else {
    for (std::size_t i = 0; i < N; ++i) a[i] /= s;
  }
  return a;
}
/// a - s in every component (Cycles' float_n - float).
template <std::size_t N>
inline Point<N> minus(Point<N> a, float s) {
  for (std::size_t i = 0; i < N; ++i) a[i] -= s;
  return a;
}
template <std::size_t N>
inline Point<N> floor(Point<N> a) {
  for (std::size_t i = 0; i < N; ++i) a[i] = std::floor(a[i]);
  return a;
}
/// The dot product summed and rounded as Cycles' float2 (one fused multiply-add),
/// float3 and float4 (the SSE4.1 dot product's pairwise sums) do.
template <std::size_t N>
inline float dot(const Point<N>& a, const Point<N>& b) {
  if constexpr (N == 1) return a[0] * b[0];
  else if constexpr (N == 2) return std::fma(a[0], b[0], a[1] * b[1]);
  else if constexpr (N == 3) return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
  else return (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]);
}
template <std::size_t N>
inline float length(const Point<N>& a) { return std::sqrt(dot(a, a)); }
template <std::size_t N>
inline float distance(const Point<N>& a, const Point<N>& b) { return length(a - b); }
template <std::size_t N>
inline Point<N> normalize(const Point<N>& a) { return a / length(a); }

/// The first N components of a vector and a fourth coordinate w: the point an
/// N-dimensional texture reads (1D: w alone; 4D: the vector and w).
template <int N>
inline Point<N> point_of(const Vec3& v, float w) {
  if constexpr (N == 1) return {w};
  else if constexpr (N == 2) return {v.x, v.y};
  else if constexpr (N == 3) return {v.x, v.y, v.z};
  else return {v.x, v.y, v.z, w};
}

/// A point's first three components as a vector (zero beyond N) and its w (4D only).
template <int N>
inline Vec3 vector_of(const Point<N>& p) {
  Vec3 v(0.0f);
  if constexpr (N >= 2) v = Vec3(p[0], p[1], 0.0f);
  if constexpr (N >= 3) v.z = p[2];
  return v;
}

}  // namespace strata::shader
