// The BSDF tests' shared checks (see support/lobe_checks.h).
#include "support/lobe_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "strata/math/rng.h"
#include "support/chi2.h"

namespace strata::test {

Vec3 direction(float theta, float phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

MicrofacetDistribution microfacet_distribution(MicrofacetModel m, float ax, float ay) {
  MicrofacetDistribution d;
  d.model = m;
  d.alpha_x = ax;
  d.alpha_y = ay;
  return d;
}

void check_lobe(const LobeCase& c) {
  for (const float theta_o : kIncidentAngles) {
    const Vec3 wo = direction(theta_o, 0.3f);
    SCOPED_TRACE(c.name + ", theta_o " + std::to_string(theta_o));
    Pcg32 rng(17, 23);
    int mismatched_pdf = 0, mismatched_weight = 0, samples_made = 0;
    double energy = 0, energy2 = 0;
    const int n = 100000, tb = 32, pb = 32;
    std::vector<double> expected = integrate_sphere_bins(
        [&](double x, double y, double z) { return visit(c.lobe, [&](const auto& l) { return double(l.pdf(wo, Vec3{float(x), float(y), float(z)})); }); },
        tb, pb, 16);  // fine integration: the lobes are peaked near grazing
    const auto r = chi2_test(
        [&]() -> int {
          const auto s = visit(c.lobe, [&](const auto& l) { return l.sample(wo, rng.next_float(), rng.next_float(), rng.next_float()); });
          if (!s) return -2;
          ++samples_made;
          const float p = visit(c.lobe, [&](const auto& l) { return l.pdf(wo, s->wi); });
          if (std::abs(p - s->pdf) > 1e-3f * s->pdf + 1e-6f) ++mismatched_pdf;
          const Rgb f = visit(c.lobe, [&](const auto& l) { return l.eval(wo, s->wi); });
          if (std::abs(f.x / s->pdf - s->weight.x) > 1e-3f * s->weight.x + 1e-6f) ++mismatched_weight;
          const double w = s->weight.x * (s->wi.z < 0 ? c.transmitted_scale : 1.0f);
          energy += w;
          energy2 += w * w;
          return sphere_bin(s->wi.x, s->wi.y, s->wi.z, tb, pb);
        },
        expected, n);
    if (c.chi2 && theta_o <= c.chi2_max_theta) {
      EXPECT_GT(r.p_value, 1e-4) << r.summary();
    }
    EXPECT_EQ(mismatched_pdf, 0);
    EXPECT_EQ(mismatched_weight, 0);
    // Energy: E[weight] = integral of f cos (a lost sample counts as zero).
    const double mean = energy / n, sigma = std::sqrt(std::max(0.0, energy2 / n - mean * mean) / n);
    EXPECT_LE(mean, c.max_energy + 4 * sigma + 1e-3);
    if (c.conserves) {
      EXPECT_GT(mean, 0.97);
    }
    // Reciprocity: f(wo, wi) = f(wi, wo), with eval including |cos wi|.
    if (c.reciprocal) {
      Pcg32 r2(5, 9);
      for (int i = 0; i < 200; ++i) {
        const Vec3 wi = direction(1.55f * r2.next_float(), 6.28f * r2.next_float());
        const float a = visit(c.lobe, [&](const auto& l) { return l.eval(wo, wi).x; }) / std::abs(wi.z);
        const float b = visit(c.lobe, [&](const auto& l) { return l.eval(wi, wo).x; }) / std::abs(wo.z);
        ASSERT_NEAR(a, b, 1e-3f * std::max(a, b) + 1e-5f);
      }
    }
  }
}

double sampled_albedo(const AnyLobe& lobe, const Vec3& wo, double* transmitted) {
  Pcg32 rng(11, 3);
  double e = 0, t = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const auto s = visit(lobe, [&](const auto& l) { return l.sample(wo, rng.next_float(), rng.next_float(), rng.next_float()); });
    if (!s) continue;
    const float p = visit(lobe, [&](const auto& l) { return l.pdf(wo, s->wi); });
    EXPECT_NEAR(p, s->pdf, 1e-4f * s->pdf);
    e += s->weight.x;
    if (s->wi.z < 0) t += s->weight.x;
  }
  if (transmitted) *transmitted = t / n;
  return e / n;
}

}  // namespace strata::test
