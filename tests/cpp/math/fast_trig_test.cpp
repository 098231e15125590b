// fast_atan2 and fast_sincos against double precision (math/fast_trig.h).
#include "strata/math/fast_trig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "strata/math/rng.h"

namespace strata {
namespace {

constexpr double kPiD = 3.14159265358979323846;

TEST(FastTrig, Atan2IsWithinTwoUlpEverywhere) {
  Pcg32 rng(3, 9);
  double worst = 0;  // in units in the last place of the exact result
  const auto check = [&](float y, float x) {
    const double exact = std::atan2(double(y), double(x));
    const float magnitude = float(std::abs(exact));
    const double ulp = double(std::nextafter(magnitude, 4.0f)) - double(magnitude);
    const double e = std::abs(double(fast_atan2(y, x)) - exact) / (ulp > 0 ? ulp : 1e-45);
    worst = std::max(worst, e);
    EXPECT_LE(e, 2.0) << y << " " << x;
  };
  for (int i = 0; i < 2000000; ++i) {
    // Magnitudes over 12 decades, every quadrant, ratios near 0, 1 and infinity.
    const float y = std::ldexp(rng.next_float() - 0.5f, int(rng.next_u32() % 40) - 20);
    const float x = std::ldexp(rng.next_float() - 0.5f, int(rng.next_u32() % 40) - 20);
    check(y, x);
  }
  for (const float v : {1.0f, 1e-30f, 3e-39f, 1e30f}) {
    check(v, v), check(-v, v), check(v, -v), check(-v, -v);
    check(0.0f, v), check(0.0f, -v), check(v, 0.0f), check(-v, 0.0f);
  }
  EXPECT_EQ(fast_atan2(0.0f, 0.0f), 0.0f);
  std::printf("fast_atan2: largest error %.3g ulp\n", worst);
}

TEST(FastTrig, SinAndCosAreWithinLibmsErrorUpTo64Pi) {
  Pcg32 rng(5, 1);
  double worst = 0;
  const auto check = [&](float a) {
    float s, c;
    fast_sincos(a, s, c);
    const double es = std::abs(double(s) - std::sin(double(a))), ec = std::abs(double(c) - std::cos(double(a)));
    worst = std::max(worst, std::max(es, ec));
    EXPECT_LE(es, 2e-7) << a;
    EXPECT_LE(ec, 2e-7) << a;
  };
  for (int i = 0; i < 2000000; ++i) check(float((rng.next_float() * 2.0 - 1.0) * 64.0 * kPiD));
  for (int k = -128; k <= 128; ++k) {  // the reduction's seams: multiples of pi/4
    const float a = float(k * kPiD / 4);
    check(a), check(std::nextafter(a, 1e9f)), check(std::nextafter(a, -1e9f));
  }
  check(0.0f), check(1e-30f), check(-3e-39f);
  std::printf("fast_sincos: largest error %.3g\n", worst);
}

}  // namespace
}  // namespace strata
