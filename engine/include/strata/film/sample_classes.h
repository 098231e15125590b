// The two interleaved classes of a pixel's samples that adaptive sampling compares,
// as Cycles 3.4 splits its one sequence (sample_is_class_A; Christensen, Kensler &
// Kilpatrick 2018, "Progressive Multi-Jittered Sample Sequences", section 10.2.1):
// the parity of the index's odd bits. Every aligned block of 4 indices gives each
// class one aligned pair, stratified in both dimensions of a shuffled (0, 2)-sequence.
// The two classes of one sequence are anti-correlated, so their difference
// overstates the error of their mean; Cycles' thresholds are calibrated with that
// overstatement, so Strata's mean the same. The reported relMSE estimate uses the
// sequence's prefixes instead (film/film.h).
#pragma once

#include <bit>
#include <cstdint>

namespace strata {

/// 0 or 1: the class of sample index `s`.
constexpr int sample_class(std::uint32_t s) { return std::popcount(s & 0xaaaaaaaau) & 1; }

/// How many of the indices 0 .. n-1 are in class 1 (a pixel's samples are always
/// such a prefix).
constexpr std::uint32_t class_one_count(std::uint32_t n) {
  std::uint32_t count = n / 4 * 2;  // each aligned block of 4 holds two
  for (std::uint32_t s = n / 4 * 4; s < n; ++s) count += std::uint32_t(sample_class(s));
  return count;
}

}  // namespace strata
