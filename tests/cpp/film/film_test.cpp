// The film's accumulators: single precision (as Cycles' render buffers), precise
// enough that a long render's mean keeps its value.
#include "strata/film/film.h"
#include "strata/render/adaptive_schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <vector>

namespace strata {
namespace {

TEST(Film, SinglePrecisionSumsKeepALongRendersMean) {
  // 1024 rounds of 16 samples (16384 spp) of a pixel whose samples are all 0.7 + 1e-4
  // (the same value every round: the rounding never averages out). The film adds one
  // round sum (summed in double) per round to its float: the mean comes back 7.6e-6
  // relative away. Summing every sample into a float would land ~3e-4 away. The film
  // holds 4 bytes per channel.
  FilmDesc desc;
  desc.full_width = desc.width = 2;
  desc.full_height = desc.height = 1;
  Film film(desc, {PassSpec{"Combined", 4}});
  const double value = 0.7 + 1e-4;
  TileBuffer tile;
  for (int round = 0; round < 1024; ++round) {
    tile.reset(0, 0, 2, 1, film.passes(), false);
    for (int x = 0; x < 2; ++x) {
      for (int c = 0; c < 4; ++c) tile.passes[0][4 * x + c] = 16 * value * (x + 1);
      tile.counts[x] = 16;
    }
    film.merge(tile);
  }
  std::vector<float> px(8);
  film.read(0, px.data(), px.size());
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(px[4 * x + c], value * (x + 1), 2e-5 * value * (x + 1)) << x << " " << c;
  EXPECT_LT(film.memory_bytes(), 2 * (4 + 3) * sizeof(double) + 2 * 2 * sizeof(std::uint32_t));
}

/// A 1x1 film fed rounds ending at `ends` with samples of value `first` before index
/// `split` and `second` from there on; its relMSE estimate.
double estimate_after_rounds(std::initializer_list<std::uint32_t> ends, std::uint32_t split, double first,
                             double second) {
  FilmDesc desc;
  desc.full_width = desc.width = desc.full_height = desc.height = 1;
  Film film(desc, {PassSpec{"Combined", 4}});
  TileBuffer tile;
  std::uint32_t done = 0;
  for (const std::uint32_t next : ends) {
    tile.reset(0, 0, 1, 1, film.passes(), false);
    for (std::uint32_t s = done; s < next; ++s)
      for (int c = 0; c < 3; ++c) tile.passes[0][c] += s < split ? first : second;
    tile.counts[0] = next - done;
    film.merge(tile);
    done = next;
  }
  return film.estimate_relmse();
}

TEST(Film, ARoundPastAPowerOfTwoLeavesThePixelOutOfTheEstimateUntilItHasPrefixesAgain) {
  // 0 -> 48 passes 32 without ending on it: the prefix of 32 is unknown, and at 64
  // so is its first half; the estimate has no pixel (NaN), not a wrong value.
  EXPECT_TRUE(std::isnan(estimate_after_rounds({1, 2, 4, 8, 16, 48, 64}, 32, 1, 3)));
  // At 128 both the prefix of 128 and its half, the prefix of 64, are known again:
  // halves 2 (32 x 1, 32 x 3) and 3, Var(mean) 1/4, mean (32 + 96 x 3) / 128 = 2.5.
  EXPECT_NEAR(estimate_after_rounds({1, 2, 4, 8, 16, 48, 64, 128}, 32, 1, 3), 0.25 / (2.5 * 2.5 + 0.01), 1e-6);
}

/// A 1x1 film fed in the session's rounds with samples of value `first` before index
/// `split` and `second` from there on; its relMSE estimate.
double estimate_of_two_levels(std::uint32_t samples, std::uint32_t split, double first, double second) {
  FilmDesc desc;
  desc.full_width = desc.width = desc.full_height = desc.height = 1;
  Film film(desc, {PassSpec{"Combined", 4}});
  TileBuffer tile;
  for (std::uint32_t done = 0, next; done < samples; done = next) {
    next = AdaptiveSchedule::round_end(done, samples);
    tile.reset(0, 0, 1, 1, film.passes(), false);
    for (std::uint32_t s = done; s < next; ++s)
      for (int c = 0; c < 3; ++c) tile.passes[0][c] += s < split ? first : second;
    tile.counts[0] = next - done;
    film.merge(tile);
  }
  return film.estimate_relmse();
}

TEST(Film, ErrorEstimateComparesTheHalvesOfThePowerOfTwoPrefix) {
  // 64 samples, the first 32 of value 1, the rest 3: halves 1 and 3, Var(mean)
  // (3 - 1)^2 / 4 = 1 over (mean^2 + 0.01) = 4.01.
  EXPECT_NEAR(estimate_of_two_levels(64, 32, 1, 3), 1 / 4.01, 1e-6);
  // 100 samples of which 64 are the prefix (1 before 32, 3 after): Var(prefix) 1,
  // scaled to 100 samples by 64 / 100, over (2.36^2 + 0.01).
  EXPECT_NEAR(estimate_of_two_levels(100, 32, 1, 3), 0.64 / (2.36 * 2.36 + 0.01), 1e-6);
}

}  // namespace
}  // namespace strata
