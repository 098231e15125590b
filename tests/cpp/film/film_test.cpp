// The film's accumulators: single precision (as Cycles' render buffers), precise
// enough that a long render's mean keeps its value.
#include "strata/film/film.h"

#include <gtest/gtest.h>

#include <cmath>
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
    tile.reset(0, 0, 2, 1, film.passes());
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

}  // namespace
}  // namespace strata
