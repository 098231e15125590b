// Owen-scrambled Sobol points in pairs of dimensions (Burley 2020, "Practical
// Hash-based Owen Scrambling"): the first two Sobol dimensions form a (0, 2)-sequence,
// every 2D pair a path uses (lens, light position, BSDF direction ...) gets its own
// hash-based nested uniform scramble and its own shuffle of the sample index, so no
// two uses share a dimension and every pair stays stratified in 2D. A pure function
// of (pixel, sample index, seed, pair), like the independent generator it replaces.
#pragma once

#include <array>
#include <cstdint>

#include "strata/math/rng.h"
#include "strata/math/sampling.h"

namespace strata {

namespace sobol_detail {

constexpr std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

/// Laine & Karras' hash: a permutation that only lets lower bits affect higher ones;
/// on reversed bits it is a nested uniform (Owen) scramble.
constexpr std::uint32_t laine_karras(std::uint32_t x, std::uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

constexpr std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  return reverse_bits(laine_karras(reverse_bits(x), seed));
}

/// Sobol's second dimension with its bits reversed. Its generator matrix is Pascal's
/// triangle mod 2, so bit j of the reversed result is the XOR of the index bits i
/// with j a bit-subset of i (Lucas' theorem): a superset-sum transform, 5 steps.
constexpr std::uint32_t sobol_dim1_reversed(std::uint32_t x) {
  x ^= (x & 0xaaaaaaaau) >> 1;
  x ^= (x & 0xccccccccu) >> 2;
  x ^= (x & 0xf0f0f0f0u) >> 4;
  x ^= (x & 0xff00ff00u) >> 8;
  x ^= (x & 0xffff0000u) >> 16;
  return x;
}

/// Sobol's third dimension (primitive polynomial x^2 + x + 1, m = 1, 3; Joe & Kuo's
/// direction numbers): the XOR of direction numbers v_k over the index's set bits,
/// a byte of the index at a time.
struct SobolDim2Tables {
  std::uint32_t byte[4][256] = {};
  constexpr SobolDim2Tables() {
    std::uint32_t m[33] = {0, 1, 3};
    for (int k = 3; k <= 32; ++k) m[k] = (m[k - 1] << 1) ^ (m[k - 2] << 2) ^ m[k - 2];
    std::uint32_t v[32] = {};
    for (int k = 0; k < 32; ++k) v[k] = m[k + 1] << (31 - k);
    for (int b = 0; b < 4; ++b)
      for (int x = 0; x < 256; ++x)
        for (int i = 0; i < 8; ++i)
          if (x >> i & 1) byte[b][x] ^= v[8 * b + i];
  }
};
inline constexpr SobolDim2Tables kSobolDim2{};

constexpr std::uint32_t sobol_dim2(std::uint32_t x) {
  return kSobolDim2.byte[0][x & 0xffu] ^ kSobolDim2.byte[1][x >> 8 & 0xffu] ^ kSobolDim2.byte[2][x >> 16 & 0xffu] ^
         kSobolDim2.byte[3][x >> 24];
}

constexpr std::uint32_t hash32(std::uint32_t a, std::uint32_t b) {
  return std::uint32_t(mix64((std::uint64_t(a) << 32) ^ b ^ 0x9e3779b97f4a7c15ull) >> 32);
}

}  // namespace sobol_detail

/// The random numbers of one camera sample, handed out as 2D pairs.
class SobolSampler {
 public:
  SobolSampler(std::uint32_t px, std::uint32_t py, std::uint32_t sample, std::uint32_t seed)
      : pixel_(std::uint32_t(mix64((std::uint64_t(py) << 32 | px) ^ (std::uint64_t(seed) * 0x2545f4914f6cdd1dull)))),
        sample_reversed_(sobol_detail::reverse_bits(sample)) {}

  /// The next pair of dimensions, both uniform in [0, 1).
  Point2 next_2d() { return pair(pair_++); }
  void skip_2d() { ++pair_; }
  /// Pair of dimensions `index` (its own scramble and shuffle), uniform in [0, 1)^2.
  Point2 pair(std::uint32_t index_of_pair) const {
    const Shuffled s = shuffled(index_of_pair);
    return {to_unit(s.dim0()), to_unit(s.dim1())};
  }
  /// Pair `index_of_pair` and, as z, Sobol's third dimension of the same shuffled
  /// index, scrambled apart: the three form a (1, m, 3)-net, so the points with z in
  /// any interval keep x and y stratified (a lobe picked by z draws its direction
  /// from the stratified x, y; bsdf/bsdf.h).
  Point3 triple(std::uint32_t index_of_pair) const {
    const Shuffled s = shuffled(index_of_pair);
    return {to_unit(s.dim0()), to_unit(s.dim1()), to_unit(s.dim2())};
  }
  /// The first dimension of pair `index_of_pair` alone (pair(i).x, a third cheaper),
  /// for purposes that use one number (light selection, Russian roulette).
  float first(std::uint32_t index_of_pair) const { return to_unit(shuffled(index_of_pair).dim0()); }
  /// One dimension: the first of a fresh pair.
  float next_1d() { return next_2d().x; }
  std::uint32_t pairs_used() const { return pair_; }

 private:
  /// A pair's shuffled sample index and its seed. The sample order is shuffled per
  /// pair (decorrelates the pairs), then each dimension scrambled: an Owen scramble is
  /// reverse(laine_karras(reverse(v))), so for dimension 0 (reverse(index)) and the
  /// reversed dimension 1 the inner reversals cancel.
  struct Shuffled {
    std::uint32_t seed, index;
    std::uint32_t dim0() const {
      return sobol_detail::reverse_bits(sobol_detail::laine_karras(index, seed ^ 0x68bc21ebu));
    }
    std::uint32_t dim1() const {
      using namespace sobol_detail;
      return reverse_bits(laine_karras(sobol_dim1_reversed(index), seed ^ 0x02e5be93u));
    }
    std::uint32_t dim2() const {
      using namespace sobol_detail;
      return reverse_bits(laine_karras(reverse_bits(sobol_dim2(index)), seed ^ 0x8f3c1d27u));
    }
  };
  Shuffled shuffled(std::uint32_t index_of_pair) const {
    using namespace sobol_detail;
    const std::uint32_t seed = hash32(pixel_, index_of_pair);
    return {seed, reverse_bits(laine_karras(sample_reversed_, seed))};  // owen_scramble(sample)
  }
  static float to_unit(std::uint32_t v) { return float(v >> 8) * 0x1p-24f; }
  std::uint32_t pixel_;
  std::uint32_t sample_reversed_;  ///< the sample index with its bits reversed (for its Owen scramble)
  std::uint32_t pair_ = 0;
};

}  // namespace strata
