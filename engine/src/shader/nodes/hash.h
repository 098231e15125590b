// Bob Jenkins' lookup3 hash of 1 to 4 integers, and the hashes of floats built on it,
// exactly as Cycles' procedural textures use them (noise gradients, Voronoi points,
// White Noise): the same bits in give the same bits out.
#pragma once

#include <cstdint>
#include <cstring>

#include "noise_point.h"
#include "strata/math/vec.h"

namespace strata::shader {

namespace lookup3 {

inline constexpr std::uint32_t rot(std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

inline constexpr void mix(std::uint32_t& a, std::uint32_t& b, std::uint32_t& c) {
  a -= c; a ^= rot(c, 4);  c += b;
  b -= a; b ^= rot(a, 6);  a += c;
  c -= b; c ^= rot(b, 8);  b += a;
  a -= c; a ^= rot(c, 16); c += b;
  b -= a; b ^= rot(a, 19); a += c;
  c -= b; c ^= rot(b, 4);  b += a;
}

inline constexpr void final_mix(std::uint32_t& a, std::uint32_t& b, std::uint32_t& c) {
  c ^= b; c -= rot(b, 14);
  a ^= c; a -= rot(c, 11);
  b ^= a; b -= rot(a, 25);
  c ^= b; c -= rot(b, 16);
  a ^= c; a -= rot(c, 4);
  b ^= a; b -= rot(a, 14);
  c ^= b; c -= rot(b, 24);
}

/// lookup3's initial value for a key of `n` 32-bit words.
inline constexpr std::uint32_t seed(std::uint32_t n) { return 0xdeadbeefu + (n << 2) + 13u; }

}  // namespace lookup3

inline constexpr std::uint32_t hash_uint(std::uint32_t kx) {
  std::uint32_t a = lookup3::seed(1), b = a, c = a;
  a += kx;
  lookup3::final_mix(a, b, c);
  return c;
}

inline constexpr std::uint32_t hash_uint2(std::uint32_t kx, std::uint32_t ky) {
  std::uint32_t a = lookup3::seed(2), b = a, c = a;
  b += ky;
  a += kx;
  lookup3::final_mix(a, b, c);
  return c;
}

inline constexpr std::uint32_t hash_uint3(std::uint32_t kx, std::uint32_t ky, std::uint32_t kz) {
  std::uint32_t a = lookup3::seed(3), b = a, c = a;
  c += kz;
  b += ky;
  a += kx;
  lookup3::final_mix(a, b, c);
  return c;
}

inline constexpr std::uint32_t hash_uint4(std::uint32_t kx, std::uint32_t ky, std::uint32_t kz, std::uint32_t kw) {
  std::uint32_t a = lookup3::seed(4), b = a, c = a;
  a += kx;
  b += ky;
  c += kz;
  lookup3::mix(a, b, c);
  a += kw;
  lookup3::final_mix(a, b, c);
  return c;
}

/// [0, 2^32 - 1] onto [0, 1], both ends included.
inline float uint_to_float_incl(std::uint32_t n) { return float(n) * (1.0f / float(0xFFFFFFFFu)); }

inline std::uint32_t float_bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// Floats hashed through their bits into [0, 1].
inline float hash_to_float(const Point1& k) { return uint_to_float_incl(hash_uint(float_bits(k[0]))); }
inline float hash_to_float(const Point2& k) {
  return uint_to_float_incl(hash_uint2(float_bits(k[0]), float_bits(k[1])));
}
inline float hash_to_float(const Point3& k) {
  return uint_to_float_incl(hash_uint3(float_bits(k[0]), float_bits(k[1]), float_bits(k[2])));
}
inline float hash_to_float(const Point4& k) {
  return uint_to_float_incl(hash_uint4(float_bits(k[0]), float_bits(k[1]), float_bits(k[2]), float_bits(k[3])));
}

/// A point hashed into one of the same dimension, its components in [0, 1]
/// (Cycles' hash_floatN_to_floatN: Voronoi's feature points).
inline Point1 hash_to_point(const Point1& k) { return {hash_to_float(k)}; }
inline Point2 hash_to_point(const Point2& k) { return {hash_to_float(k), hash_to_float(Point3{k[0], k[1], 1.0f})}; }
inline Point3 hash_to_point(const Point3& k) {
  return {hash_to_float(k), hash_to_float(Point4{k[0], k[1], k[2], 1.0f}),
          hash_to_float(Point4{k[0], k[1], k[2], 2.0f})};
}
inline Point4 hash_to_point(const Point4& k) {
  return {hash_to_float(k), hash_to_float(Point4{k[3], k[0], k[1], k[2]}),
          hash_to_float(Point4{k[2], k[3], k[0], k[1]}), hash_to_float(Point4{k[1], k[2], k[3], k[0]})};
}

/// A point hashed into a colour (Cycles' hash_floatN_to_float3: cell colours, White Noise).
inline Vec3 hash_to_color(const Point1& k) {
  return {hash_to_float(k), hash_to_float(Point2{k[0], 1.0f}), hash_to_float(Point2{k[0], 2.0f})};
}
inline Vec3 hash_to_color(const Point2& k) {
  return {hash_to_float(k), hash_to_float(Point3{k[0], k[1], 1.0f}), hash_to_float(Point3{k[0], k[1], 2.0f})};
}
inline Vec3 hash_to_color(const Point3& k) {
  return {hash_to_float(k), hash_to_float(Point4{k[0], k[1], k[2], 1.0f}),
          hash_to_float(Point4{k[0], k[1], k[2], 2.0f})};
}
inline Vec3 hash_to_color(const Point4& k) {
  return {hash_to_float(k), hash_to_float(Point4{k[2], k[0], k[3], k[1]}),
          hash_to_float(Point4{k[3], k[2], k[1], k[0]})};
}

}  // namespace strata::shader
