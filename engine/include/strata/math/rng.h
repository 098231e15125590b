// Random numbers that depend only on (pixel, sample index, seed): a hash picks the
// start of a PCG32 stream, so an image is the same bit for bit whatever the thread
// count, tile order or render region.
#pragma once

#include <cstdint>

namespace strata {

/// A strong 64-bit mix (splitmix64 finaliser).
constexpr std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

/// PCG32 (O'Neill 2014): 64-bit state, 32-bit output, selectable stream.
class Pcg32 {
 public:
  Pcg32(std::uint64_t seed, std::uint64_t stream) {
    inc_ = (stream << 1u) | 1u;
    state_ = 0;
    next_u32();
    state_ += seed;
    next_u32();
  }
  /// The generator for one camera sample.
  static Pcg32 for_sample(std::uint32_t px, std::uint32_t py, std::uint32_t sample, std::uint32_t seed) {
    const std::uint64_t pixel = (std::uint64_t(py) << 32) | px;
    return Pcg32(mix64(pixel ^ mix64(seed + 0x9e3779b97f4a7c15ull)), mix64((std::uint64_t(sample) << 1) ^ seed));
  }
  std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
    const auto rot = std::uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  /// Uniform in [0, 1): 24 random bits, never rounds up to 1.
  float next_float() { return float(next_u32() >> 8) * 0x1p-24f; }

 private:
  std::uint64_t state_ = 0, inc_ = 0;
};

}  // namespace strata
