// The pixel filter's sampled offsets against its pdf, and the pdf against the filter.
#include "strata/film/pixel_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "strata/math/rng.h"
#include "support/chi2.h"

namespace strata {
namespace {

// sample_1d inverts the tabulated CDF: non-decreasing in u (a guide table that
// started its search past the right bin would step back), from one edge of the
// support to the other (within a bin: the table's flat tails).
TEST(PixelFilter, SampleIsAMonotoneInverse) {
  for (const FilterType type : {FilterType::Box, FilterType::Gaussian, FilterType::BlackmanHarris}) {
    const PixelFilter filter(type, 1.5f);
    const float half = 0.5f * filter.support(), bin = filter.support() / 1024;
    EXPECT_NEAR(filter.sample_1d(0.0f), -half, bin);
    EXPECT_NEAR(filter.sample_1d(1.0f), half, bin);
    const int n = 1 << 20;
    float previous = filter.sample_1d(0.0f);
    for (int i = 1; i <= n; ++i) {
      const float x = filter.sample_1d(float(i) / float(n));
      ASSERT_GE(x, previous) << "u = " << float(i) / float(n);
      previous = x;
    }
  }
}

// sample_1d is the exact inverse of the CDF of pdf_1d, in the faint tails too (where a
// guide cell spans hundreds of bins and the search is a binary one): the CDF at each
// sampled offset gives its u back.
TEST(PixelFilter, SampleInvertsTheCdfOfItsPdfEverywhere) {
  for (const FilterType type : {FilterType::Box, FilterType::Gaussian, FilterType::BlackmanHarris}) {
    const PixelFilter filter(type, 1.5f);
    const int bins = 1024;
    const double support = filter.support(), w = support / bins;
    std::vector<double> cdf(bins + 1, 0.0);
    const auto centre = [&](int k) { return float((k + 0.5) * w - 0.5 * support); };
    for (int k = 0; k < bins; ++k) cdf[k + 1] = cdf[k] + double(filter.pdf_1d(centre(k))) * w;
    double worst = 0;
    const int n = 1 << 20;
    for (int i = 0; i < n; ++i) {
      // Uniform u, and u packed into the first and last 1e-3 (the tails).
      const double v = (i + 0.5) / n;
      const float u = float(i % 3 == 0 ? v : i % 3 == 1 ? 1e-3 * v : 1 - 1e-3 * v);
      const float x = filter.sample_1d(u);
      const int k = std::clamp(int((x / support + 0.5) * bins), 0, bins - 1);
      const double at = cdf[k] + double(filter.pdf_1d(centre(k))) * (x - (centre(k) - 0.5 * w));
      worst = std::max(worst, std::abs(at - double(u)));
    }
    EXPECT_LT(worst, 2e-6) << int(type);
  }
}

TEST(PixelFilter, SamplesFollowTheFilterProfile) {
  for (const FilterType type : {FilterType::Box, FilterType::Gaussian, FilterType::BlackmanHarris}) {
    for (const float width : {1.0f, 1.5f, 3.0f}) {
      const PixelFilter filter(type, width);
      const float support = filter_support(type, width);
      // Expected bin probabilities from the analytic profile, normalised.
      const int bins = 50;
      std::vector<double> expected(bins);
      double total = 0;
      for (int i = 0; i < bins; ++i) {
        double s = 0;
        for (int k = 0; k < 64; ++k) {
          const float x = ((i + (k + 0.5f) / 64) / bins - 0.5f) * support;
          s += filter_profile(type, support, x);
        }
        expected[i] = s;
        total += s;
      }
      for (double& e : expected) e /= total;
      Pcg32 rng(21, 22);
      const auto r = test::chi2_test(
          [&] {
            const float x = filter.sample_1d(rng.next_float());
            EXPECT_LE(std::abs(x), 0.5f * support + 1e-5f);
            const int b = int((x / support + 0.5f) * bins);
            return b >= bins ? bins - 1 : b;
          },
          expected, 200000);
      EXPECT_GT(r.p_value, 1e-4) << int(type) << " width " << width << ": " << r.summary();
      // The pdf integrates to one over the support.
      double integral = 0;
      for (int i = 0; i < 10000; ++i)
        integral += filter.pdf_1d(((i + 0.5f) / 10000 - 0.5f) * support) * support / 10000;
      EXPECT_NEAR(integral, 1.0, 1e-3);
    }
  }
}

TEST(PixelFilter, BlackmanHarrisIsPeakedAndBoxIsFlat) {
  const PixelFilter bh(FilterType::BlackmanHarris, 1.5f), box(FilterType::Box, 1.0f);
  // Cycles' widths: Blackman-Harris 1.5 px spans 3 px, a Gaussian 1.5 px spans 4.5 px.
  EXPECT_FLOAT_EQ(bh.support(), 3.0f);
  EXPECT_FLOAT_EQ(PixelFilter(FilterType::Gaussian, 1.5f).support(), 4.5f);
  EXPECT_GT(bh.pdf_1d(1.2f), 0.0f);
  EXPECT_GT(bh.pdf_1d(0.0f), 3 * bh.pdf_1d(1.0f));
  EXPECT_NEAR(box.pdf_1d(-0.4f), box.pdf_1d(0.4f), 1e-4);
  EXPECT_EQ(box.pdf_1d(0.6f), 0.0f);
  EXPECT_THROW(PixelFilter(FilterType::Gaussian, 0.0f), std::exception);
}

}  // namespace
}  // namespace strata
