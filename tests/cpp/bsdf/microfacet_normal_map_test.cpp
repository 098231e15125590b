// Microfacet-based normal mapping (bsdf/microfacet_normal_map.h): a white Lambertian
// facet reflects all light at any tilt (pointwise: the whole model is then a
// Lambertian around wg); sample() follows pdf() (χ², the pdf it returns, weights equal
// to eval / pdf, lost samples equal to the pdf's missing mass) for diffuse, glossy and
// mixed BSDFs at moderate and extreme tilts; the facets' weights and shadowing.
#include "strata/bsdf/microfacet_normal_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "strata/math/rng.h"
#include "strata/scene/closure_builder.h"
#include "support/chi2.h"

namespace strata {
namespace {

Vec3 direction(float theta, float phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

constexpr float kDeg = kPi / 180.0f;

/// A macro normal off the axes, so that the frames are exercised.
const Vec3 kWg = normalize(Vec3(0.3f, -0.2f, 0.9f));

Vec3 to_world(const Vec3& local) { return Frame::from_normal(kWg).to_world(local); }

Bsdf lambert() {
  ClosureDesc c;
  c.type = ClosureType::Diffuse;
  c.color = {1.0f, 1.0f, 1.0f};
  c.roughness = 0.0f;  // Lambert (Oren-Nayar above 0)
  return build_bsdf({c});
}

Bsdf glossy(float roughness, Distribution d) {
  ClosureDesc c;
  c.type = ClosureType::Glossy;
  c.distribution = d;
  c.color = {1.0f, 1.0f, 1.0f};
  c.roughness = roughness;
  return build_bsdf({c});
}

Bsdf principled() {
  ClosureDesc c;
  c.type = ClosureType::Principled;
  c.color = {0.8f, 0.5f, 0.2f};
  c.roughness = 0.4f;
  return build_bsdf({c});
}

TEST(MicrofacetNormalMap, FacetWeightsAndShadowing) {
  const Bsdf b = lambert();
  const Vec3 wp = to_world(direction(60 * kDeg, 0.0f));  // tilted towards +x (local)
  // Seen from straight above, the ray always meets the perturbed facet and nothing is shadowed.
  const MicrofacetNormalMap m(b, kWg, wp, kWg);
  EXPECT_NEAR(m.lambda_p(Vec3(0, 0, 1)), 1.0f, 1e-6f);
  EXPECT_NEAR(m.g1(Vec3(0, 0, 1), false), 1.0f, 1e-6f);
  // From the side the facet faces away from (-x), the tangent facet (facing -x) shows.
  const Vec3 from_left = direction(20 * kDeg, kPi);
  EXPECT_GT(1.0f - m.lambda_p(from_left), 0.3f);
  EXPECT_NEAR(m.g1(from_left, false), 1.0f, 1e-6f);  // both facets face it: nothing hides
  // Lower on that side the perturbed facet turns its back: only the tangent facet shows.
  EXPECT_NEAR(m.lambda_p(direction(70 * kDeg, kPi)), 0.0f, 1e-6f);
  EXPECT_EQ(m.g1(direction(70 * kDeg, kPi), false), 0.0f);
  // Leaving towards +x at a low angle, light meets the tangent facet: G1 < 1.
  const Vec3 to_right = direction(80 * kDeg, 0.0f);
  EXPECT_LT(m.g1(to_right, false), 0.6f);
  EXPECT_EQ(m.g1(to_right, true), 0.0f);  // the tangent facet cannot send light that way
  EXPECT_EQ(m.g1(direction(100 * kDeg, 0.0f), false), 0.0f);  // below the surface
}

TEST(MicrofacetNormalMap, WhiteLambertianFacetIsALambertianAtAnyTilt) {
  // The single scattering is cos(tilt) x a Lambertian around wg, the multiple
  // scattering the rest: f cos = cos(wi) / pi at every pair of directions.
  const Bsdf b = lambert();
  Pcg32 rng(3, 7);
  double worst = 0;
  for (const float tilt_deg : {1.0f, 20.0f, 45.0f, 70.0f, 80.0f, 88.0f})
    for (const float tilt_phi : {0.0f, 2.0f})
      for (const float theta_o : {0.0f, 0.5f, 1.0f, 1.4f, 1.55f}) {
        const Vec3 wp = to_world(direction(tilt_deg * kDeg, tilt_phi));
        const Vec3 wo = to_world(direction(theta_o, 0.7f));
        const MicrofacetNormalMap m(b, kWg, wp, wo);
        for (int i = 0; i < 400; ++i) {
          const Vec3 wi_local = direction(1.57f * rng.next_float(), 6.283f * rng.next_float());
          const BsdfEval e = m.eval(to_world(wi_local));
          const double expected = wi_local.z * kInvPi;
          worst = std::max(worst, std::abs(e.total().x - expected) / expected);
          ASSERT_NEAR(e.total().x, expected, 2e-4 * expected + 1e-6)
              << "tilt " << tilt_deg << ", theta_o " << theta_o << ", wi " << wi_local.x << " " << wi_local.y << " "
              << wi_local.z;
          EXPECT_EQ(e.glossy.x, 0.0f);  // a diffuse lobe stays diffuse
        }
      }
  std::printf("white Lambertian facet, 80 directions x 60 cases: largest |f cos - cos/pi| / (cos/pi) = %.2e\n", worst);
}

struct Case {
  std::string name;
  Bsdf bsdf;
  float tilt_deg;
  double min_energy, max_energy;  ///< the model's bounds on the integral of f cos
  bool delta = false;  ///< a mirror: energy only (its samples have no density to bin)
};

void check(const Case& c) {
  for (const float theta_o : {0.1f, 0.7f, 1.2f, 1.5f})
    for (const float tilt_phi : {0.4f, 3.0f}) {
      SCOPED_TRACE(c.name + ", tilt " + std::to_string(c.tilt_deg) + " phi " + std::to_string(tilt_phi) +
                   ", theta_o " + std::to_string(theta_o));
      const Vec3 wp = to_world(direction(c.tilt_deg * kDeg, tilt_phi));
      const Vec3 wo = to_world(direction(theta_o, 1.1f));
      const MicrofacetNormalMap m(c.bsdf, kWg, wp, wo);
      const Frame geo = Frame::from_normal(kWg);
      const int tb = 24, pb = 32, n = 150000;
      const auto expected = test::integrate_sphere_bins(
          [&](double x, double y, double z) { return double(m.pdf(to_world(Vec3(float(x), float(y), float(z))))); },
          tb, pb, 10);
      double mass = 0;
      for (double e : expected) mass += e;
      Pcg32 rng(11, 5);
      int mismatched_pdf = 0, mismatched_weight = 0;
      double energy = 0, energy2 = 0;
      const auto r = test::chi2_test(
          [&]() -> int {
            const Point2 uf{rng.next_float(), rng.next_float()};
            const auto s = m.sample(uf, rng.next_float(), rng.next_float(), rng.next_float(), rng.next_float());
            if (!s) return -2;
            if (s->delta) {
              energy += s->weight.x;
              energy2 += s->weight.x * s->weight.x;
              return -2;
            }
            const BsdfEval e = m.eval(s->wi);
            if (std::abs(e.pdf - s->pdf) > 1e-3f * s->pdf + 1e-6f) ++mismatched_pdf;
            if (std::abs(e.total().x / e.pdf - s->weight.x) > 1e-3f * s->weight.x + 1e-6f) ++mismatched_weight;
            const double w = s->weight.x;
            energy += w;
            energy2 += w * w;
            const Vec3 l = geo.to_local(s->wi);
            return test::sphere_bin(l.x, l.y, l.z, tb, pb);
          },
          expected, n);
      EXPECT_EQ(mismatched_pdf, 0);
      EXPECT_EQ(mismatched_weight, 0);
      if (!c.delta) {
        EXPECT_GT(r.p_value, 1e-4) << r.summary();
        // Samples the walk loses (below the surface) are exactly the pdf's missing mass.
        EXPECT_NEAR(r.escaped, 1.0 - mass, 0.01) << r.summary();
      }
      const double mean = energy / n, sigma = std::sqrt(std::max(0.0, energy2 / n - mean * mean) / n);
      EXPECT_LE(mean, c.max_energy + 4 * sigma + 2e-3);
      EXPECT_GE(mean, c.min_energy - 4 * sigma - 2e-3);
      std::printf("%s tilt %.0f phi %.1f theta_o %.2f: energy %.4f, p %.3g, lost %.4f\n", c.name.c_str(), c.tilt_deg,
                  tilt_phi, theta_o, mean, r.p_value, r.escaped);
    }
}

TEST(MicrofacetNormalMap, LambertSamplesItsPdfAndConservesEnergy) {
  for (const float tilt : {30.0f, 80.0f}) check({"lambert", lambert(), tilt, 1.0, 1.0});
}

TEST(MicrofacetNormalMap, GlossySamplesItsPdf) {
  // Glossy lobes' returning light is integrated over 32 fixed samples of the lobe:
  // close to, not exactly, the model's. Single-scattering GGX loses light at every
  // bounce between the facets. (Multiscatter GGX's random walk has no exact pdf to
  // check against: the microsurface weights its samples by eval / pdf, see docs/settings.md.)
  for (const float tilt : {30.0f, 75.0f}) check({"ggx 0.5", glossy(0.5f, Distribution::GGX), tilt, 0.4, 1.0});
  // A mirror's returning light is exact: all of it leaves.
  check({"mirror", glossy(0.0f, Distribution::GGX), 60.0f, 0.995, 1.0, true});
}

TEST(MicrofacetNormalMap, PrincipledMixtureSamplesItsPdf) {
  for (const float tilt : {30.0f, 75.0f}) check({"principled", principled(), tilt, 0.2, 1.0});
}

TEST(MicrofacetNormalMap, NeedsATiltAndNoTransmission) {
  const Bsdf b = lambert();
  EXPECT_FALSE(MicrofacetNormalMap::engages(b, kWg, kWg));
  EXPECT_TRUE(MicrofacetNormalMap::engages(b, kWg, to_world(direction(0.01f, 0.0f))));
  ClosureDesc glass;
  glass.type = ClosureType::Glass;
  EXPECT_FALSE(MicrofacetNormalMap::engages(build_bsdf({glass}), kWg, to_world(direction(0.5f, 0.0f))));
}

}  // namespace
}  // namespace strata
