// next_float_up / next_float_down give std::nextafter's result bit for bit: zeros,
// denormals, the largest floats, infinities, NaN and random values of every exponent.
#include "strata/math/float_error.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "strata/math/rng.h"

namespace strata {
namespace {

TEST(FloatError, NextFloatIsNextafterBitForBit) {
  using L = std::numeric_limits<float>;
  std::vector<float> values = {0.0f,         -0.0f,          L::denorm_min(), -L::denorm_min(), L::min(),
                               -L::min(),    L::max(),       -L::max(),       L::infinity(),    -L::infinity(),
                               1.0f,         -1.0f,          0x1.fffffep-1f,  -0x1.fffffep-1f};
  Pcg32 rng(7, 11);
  for (int i = 0; i < 100000; ++i) values.push_back(std::bit_cast<float>(rng.next_u32()));
  int checked = 0;
  for (const float v : values) {
    if (std::isnan(v)) {
      EXPECT_TRUE(std::isnan(next_float_up(v)) && std::isnan(next_float_down(v)));
      continue;
    }
    const float up = std::nextafter(v, L::infinity()), down = std::nextafter(v, -L::infinity());
    ASSERT_EQ(std::bit_cast<std::uint32_t>(next_float_up(v)), std::bit_cast<std::uint32_t>(up)) << v;
    ASSERT_EQ(std::bit_cast<std::uint32_t>(next_float_down(v)), std::bit_cast<std::uint32_t>(down)) << v;
    ++checked;
  }
  EXPECT_GT(checked, 99000);
}

}  // namespace
}  // namespace strata
