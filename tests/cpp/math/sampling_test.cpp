// Every warp in math/sampling.h against its pdf (χ²), and the MIS heuristic.
#include "strata/math/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "strata/math/frame.h"
#include "strata/math/rng.h"
#include "strata/math/spherical_rectangle.h"
#include "support/chi2.h"

namespace strata {
namespace {

using test::chi2_test;

constexpr double kAlpha = 1e-4;  // per-test significance: fixed seeds keep it deterministic

// Bins on a grid over [-1,1]^2; expected probability by sub-sampling an indicator.
std::vector<double> square_bins(const std::function<double(double, double)>& density, int n, int sub = 16) {
  std::vector<double> e(std::size_t(n) * n);
  const double cell = 2.0 / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b)
          s += density(-1 + (i + (a + 0.5) / sub) * cell, -1 + (j + (b + 0.5) / sub) * cell);
      e[std::size_t(i) * n + j] = s * cell * cell / (sub * sub);
    }
  return e;
}
int square_bin(double x, double y, int n) {
  const int i = int((x + 1) / 2 * n), j = int((y + 1) / 2 * n);
  if (i < 0 || j < 0 || i >= n || j >= n) return -1;
  return i * n + j;
}

TEST(Sampling, UniformDiskMatchesPdf) {
  Pcg32 rng(1, 2);
  const int n = 16;
  const auto expected = square_bins([](double x, double y) { return x * x + y * y <= 1 ? uniform_disk_pdf() : 0.0; }, n);
  const auto r = chi2_test(
      [&] {
        const Point2 p = sample_uniform_disk(rng.next_float(), rng.next_float());
        return square_bin(p.x, p.y, n);
      },
      expected, 200000);
  EXPECT_GT(r.p_value, kAlpha) << r.summary();
  EXPECT_EQ(r.escaped, 0.0);
}

TEST(Sampling, CosineHemisphereMatchesPdf) {
  Pcg32 rng(3, 4);
  const auto expected = test::integrate_sphere_bins(
      [](double, double, double z) { return cosine_hemisphere_pdf(float(z)); }, 16, 32);
  const auto r = chi2_test(
      [&] {
        const Vec3 d = sample_cosine_hemisphere(rng.next_float(), rng.next_float());
        EXPECT_NEAR(length(d), 1.0f, 1e-5f);
        return test::sphere_bin(d.x, d.y, d.z, 16, 32);
      },
      expected, 300000);
  EXPECT_GT(r.p_value, kAlpha) << r.summary();
}

TEST(Sampling, UniformConeMatchesPdf) {
  // Binned in (1 - cos theta) / (1 - cos theta_max) and phi, whose cells are equal
  // solid angles of the cone: the bin edges fall on the cone's boundary exactly.
  for (const float half_angle : {0.3f, 1.2f, 2.5f}) {
    Pcg32 rng(5, 6);
    const float omc = 1.0f - std::cos(half_angle);
    const int tb = 20, pb = 20;
    const std::vector<double> expected(tb * pb, 1.0 / (tb * pb));
    const auto r = chi2_test(
        [&] {
          const Vec3 d = sample_uniform_cone(rng.next_float(), rng.next_float(), omc);
          const double s = (1.0 - d.z) / omc;
          if (s > 1 + 1e-5) return -1;
          double phi = std::atan2(d.y, d.x);
          if (phi < 0) phi += 2 * M_PI;
          return std::min(tb - 1, int(s * tb)) * pb + std::min(pb - 1, int(phi / (2 * M_PI) * pb));
        },
        expected, 100000);
    EXPECT_GT(r.p_value, kAlpha) << "half angle " << half_angle << ": " << r.summary();
    EXPECT_EQ(r.escaped, 0.0);
    // And the pdf is the inverse of the cone's solid angle.
    EXPECT_NEAR(uniform_cone_pdf(omc) * 2 * M_PI * omc, 1.0, 1e-6);
  }
}

TEST(Sampling, TinyConeKeepsPrecision) {
  // The sun's cone (0.26 degrees half angle): 1 - cos is ~1e-5, where float cos loses
  // most digits. Every sample must stay inside the cone and the pdf must be exact.
  const double half = 0.00459;
  const float omc = float(2 * std::sin(half / 2) * std::sin(half / 2));
  Pcg32 rng(7, 8);
  double max_sin = 0;
  for (int i = 0; i < 100000; ++i) {
    const Vec3 d = sample_uniform_cone(rng.next_float(), rng.next_float(), omc);
    max_sin = std::max(max_sin, std::sqrt(double(d.x) * d.x + double(d.y) * d.y));
  }
  EXPECT_LE(max_sin, std::sin(half) * 1.0001);
  EXPECT_GE(max_sin, std::sin(half) * 0.99);
  EXPECT_NEAR(uniform_cone_pdf(omc) * 2 * M_PI * (1 - std::cos(half)), 1.0, 1e-4);
}

TEST(Sampling, UniformTriangleMatchesPdf) {
  Pcg32 rng(9, 10);
  const int n = 16;  // bins over the unit square of (b1, b2), mapped to [-1,1]^2
  const auto expected = square_bins(
      [](double x, double y) {
        const double b1 = (x + 1) / 2, b2 = (y + 1) / 2;
        return b1 + b2 <= 1 ? 2.0 / 4.0 : 0.0;  // density 2 on the triangle, /4 for the [-1,1]^2 Jacobian
      },
      n);
  const auto r = chi2_test(
      [&] {
        const Point2 b = sample_uniform_triangle(rng.next_float(), rng.next_float());
        EXPECT_GE(b.x, 0.0f);
        EXPECT_GE(b.y, 0.0f);
        EXPECT_LE(b.x + b.y, 1.0f + 1e-6f);
        return square_bin(2 * b.x - 1, 2 * b.y - 1, n);
      },
      expected, 200000);
  EXPECT_GT(r.p_value, kAlpha) << r.summary();
}

TEST(Sampling, RegularPolygonMatchesPdf) {
  for (const int blades : {3, 5, 8}) {
    const float rotation = 0.3f;
    // Inside test for the polygon: on the inner side of every edge.
    auto inside = [&](double x, double y) {
      for (int k = 0; k < blades; ++k) {
        const double a0 = rotation + 2 * M_PI * k / blades, a1 = rotation + 2 * M_PI * (k + 1) / blades;
        const double ex = std::cos(a1) - std::cos(a0), ey = std::sin(a1) - std::sin(a0);
        if (ex * (y - std::sin(a0)) - ey * (x - std::cos(a0)) < 0) return false;
      }
      return true;
    };
    const double area = 0.5 * blades * std::sin(2 * M_PI / blades);
    Pcg32 rng(11, 12);
    const int n = 16;
    const auto expected = square_bins([&](double x, double y) { return inside(x, y) ? 1.0 / area : 0.0; }, n, 64);
    const auto r = chi2_test(
        [&] {
          const Point2 p = sample_regular_polygon(blades, rotation, rng.next_float(), rng.next_float());
          EXPECT_TRUE(inside(p.x * 0.9999, p.y * 0.9999)) << p.x << " " << p.y;
          return square_bin(p.x, p.y, n);
        },
        expected, 200000);
    EXPECT_GT(r.p_value, kAlpha) << blades << " blades: " << r.summary();
  }
}

TEST(Sampling, DiscreteDistributionMatchesPmf) {
  const std::vector<double> w = {1, 0, 3, 0.5, 0, 10, 2};
  DiscreteDistribution d(w);
  double sum = 0;
  for (double x : w) sum += x;
  std::vector<double> expected;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_NEAR(d.pmf(i), w[i] / sum, 1e-7);
    expected.push_back(w[i] / sum);
  }
  Pcg32 rng(13, 14);
  const auto r = chi2_test(
      [&] {
        float remapped = -1;
        const std::size_t i = d.sample(rng.next_float(), &remapped);
        EXPECT_NE(w[i], 0.0) << "a zero-weight entry was chosen";
        EXPECT_GE(remapped, 0.0f);
        EXPECT_LT(remapped, 1.0f);
        return int(i);
      },
      expected, 100000);
  EXPECT_GT(r.p_value, kAlpha) << r.summary();
  // The largest float below 1 must still land on a valid entry.
  EXPECT_EQ(d.sample(0x1.fffffep-1f), 6u);
  EXPECT_TRUE(DiscreteDistribution(std::vector<double>{0, 0}).empty());
}

TEST(Sampling, PowerHeuristicSumsToOneAndNeverOverflows) {
  std::mt19937 gen(15);
  std::uniform_real_distribution<float> log_pdf(-30, 30);
  for (int i = 0; i < 10000; ++i) {
    const float a = std::pow(10.0f, log_pdf(gen)), b = std::pow(10.0f, log_pdf(gen));
    const float wa = power_heuristic(a, b), wb = power_heuristic(b, a);
    ASSERT_TRUE(std::isfinite(wa) && std::isfinite(wb)) << a << " " << b;
    ASSERT_NEAR(wa + wb, 1.0f, 1e-5f) << a << " " << b;
  }
  EXPECT_EQ(power_heuristic(1e38f, 1e-38f), 1.0f);
  EXPECT_EQ(power_heuristic(1e-38f, 1e38f), 0.0f);
  EXPECT_EQ(power_heuristic(0.0f, 1.0f), 0.0f);
  EXPECT_EQ(power_heuristic(1.0f, 0.0f), 1.0f);
  EXPECT_EQ(power_heuristic(1.0f, std::numeric_limits<float>::infinity()), 0.0f);
}

TEST(Rng, DependsOnlyOnPixelSampleAndSeed) {
  Pcg32 a = Pcg32::for_sample(10, 20, 5, 0), b = Pcg32::for_sample(10, 20, 5, 0);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u32(), b.next_u32());
  // Neighbouring pixels, samples and seeds give different streams.
  const auto first = [](std::uint32_t x, std::uint32_t y, std::uint32_t s, std::uint32_t seed) {
    return Pcg32::for_sample(x, y, s, seed).next_u32();
  };
  EXPECT_NE(first(10, 20, 5, 0), first(11, 20, 5, 0));
  EXPECT_NE(first(10, 20, 5, 0), first(10, 21, 5, 0));
  EXPECT_NE(first(10, 20, 5, 0), first(10, 20, 6, 0));
  EXPECT_NE(first(10, 20, 5, 0), first(10, 20, 5, 1));
  Pcg32 c(1, 1);
  for (int i = 0; i < 100000; ++i) {
    const float u = c.next_float();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
  }
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

TEST(SphericalRectangle, SolidAngleMatchesNumericIntegral) {
  const Vec3 corner{-0.4f, -0.2f, 1.0f}, ex{1.3f, 0, 0}, ey{0, 0.8f, 0};
  for (const Vec3 o : {Vec3{0, 0, 0}, Vec3{0.5f, 0.3f, 0.2f}, Vec3{3, -2, -1}}) {
    const auto r = SphericalRectangle::make(o, corner, ex, ey);
    ASSERT_TRUE(r);
    double numeric = 0;
    const int n = 800;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vec3 q = corner + ex * ((i + 0.5f) / n) + ey * ((j + 0.5f) / n);
        const Vec3 d = q - o;
        const double dist = length(d);
        numeric += std::abs(d.z) / (dist * dist * dist) * (1.3 / n) * (0.8 / n);
      }
    EXPECT_NEAR(r->solid_angle(), numeric, 1e-4 * numeric + 1e-6);
    // Samples land on the rectangle.
    Pcg32 rng(1, 3);
    for (int k = 0; k < 1000; ++k) {
      const Vec3 q = r->sample(rng.next_float(), rng.next_float());
      ASSERT_NEAR(q.z, 1.0f, 1e-4f);
      ASSERT_GE(q.x, -0.4f - 1e-4f);
      ASSERT_LE(q.x, 0.9f + 1e-4f);
      ASSERT_GE(q.y, -0.2f - 1e-4f);
      ASSERT_LE(q.y, 0.6f + 1e-4f);
    }
  }
  EXPECT_FALSE(SphericalRectangle::make({0, 0, 1}, corner, ex, ey));  // in the plane
}

/// Solid angle of triangle (a, b, c) seen from the origin, in double (Van Oosterom &
/// Strackee 1983).
double triangle_solid_angle(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const double la = length(a), lb = length(b), lc = length(c);
  const double num = std::abs(dot(a, cross(b, c)));
  const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  double omega = 2 * std::atan2(num, den);
  return omega < 0 ? omega + 4 * M_PI : omega;
}

TEST(SphericalRectangle, SolidAngleMatchesDoublePrecisionEverywhere) {
  // Viewers all around random lamps, down to nearly in their plane and beside them,
  // where the interior angles' pairwise sums approach 0 or 2 pi.
  Pcg32 rng(5, 11);
  int compared = 0;
  for (int i = 0; i < 200000; ++i) {
    const Frame f = Frame::from_normal(normalize(Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f,
                                                      rng.next_float() - 0.5f)));
    const Vec3 ex = f.t * (0.1f + 2 * rng.next_float()), ey = f.b * (0.1f + 2 * rng.next_float());
    const Vec3 corner(rng.next_float() * 4 - 2, rng.next_float() * 4 - 2, rng.next_float() * 4 - 2);
    Vec3 o(rng.next_float() * 6 - 3, rng.next_float() * 6 - 3, rng.next_float() * 6 - 3);
    if (i % 4 == 0) o = o - f.n * dot(o - corner, f.n) * (1 - std::pow(10.0f, -4 * rng.next_float()));  // near the plane
    const auto r = SphericalRectangle::make(o, RectangleFrame::make(corner, ex, ey));
    const Vec3d c0 = Vec3d(corner) - Vec3d(o), c1 = c0 + Vec3d(ex), c2 = c1 + Vec3d(ey), c3 = c0 + Vec3d(ey);
    const double expected = triangle_solid_angle(c0, c1, c2) + triangle_solid_angle(c0, c2, c3);
    if (!r) {
      ASSERT_LT(expected, 1.5 * SphericalRectangle::kMinSolidAngle) << "i " << i;
      continue;
    }
    ++compared;
    ASSERT_NEAR(r->solid_angle(), expected, 3e-4 * expected + 2e-5) << "i " << i;
  }
  EXPECT_GT(compared, 150000);
}

}  // namespace
}  // namespace strata
