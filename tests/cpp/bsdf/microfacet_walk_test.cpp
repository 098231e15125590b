// Multiscatter GGX, the random walks of bsdf/microfacet_walk.h, through their lobes:
// a white conductor or glass keeps all light at every roughness and incidence (the
// walk stops after 10 bounces: within 1 %); eval and sample estimate the same f cos
// for white lobes (where Cycles' choices do not separate them); pdf() is the one
// sample() states; a path's walks draw Cycles' correlated streams. No χ²: the walk's
// density has no closed form.
#include "strata/bsdf/microfacet_walk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "strata/bsdf/lobes.h"
#include "strata/math/rng.h"
#include "support/lobe_checks.h"

namespace strata {
namespace {

using namespace test;

/// Integral of eval over the sphere by uniform directions; transmission times `t_scale`.
double eval_integral(const AnyLobe& lobe, const Vec3& wo, float t_scale, bool sphere) {
  Pcg32 rng(7, 5);
  double e = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const float z = sphere ? 1.0f - 2.0f * rng.next_float() : rng.next_float();
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 2.0f * kPi * rng.next_float();
    const Vec3 wi{r * std::cos(phi), r * std::sin(phi), z};
    e += visit(lobe, [&](const auto& l) { return l.eval(wo, wi).x; }) * (wi.z < 0 ? t_scale : 1.0f);
  }
  return e / n * (sphere ? 4.0 : 2.0) * kPi;
}

MultiscatterGgxLobe white_walk(float alpha) {
  MultiscatterGgxLobe lobe;
  lobe.alpha_x = lobe.alpha_y = alpha;
  return lobe;
}

TEST(MicrofacetWalk, MultiscatterGgxWalkWhiteFurnace) {
  for (float r : {0.05f, 0.2f, 0.4f, 0.6f, 0.8f, 1.0f}) {
    const MicrofacetReflectionLobe single{microfacet_distribution(MicrofacetModel::GGX, r * r, r * r), Fresnel{}};
    std::printf("white furnace, multiscatter (single) GGX, roughness %.2f:", r);
    for (float theta : {0.0f, 0.5f, 1.0f, 1.3f, 1.45f, 1.55f}) {
      const Vec3 wo = direction(theta, 0.2f);
      const double m = sampled_albedo(white_walk(r * r), wo), s1 = sampled_albedo(single, wo);
      std::printf(" %.4f (%.4f)", m, s1);
      EXPECT_NEAR(m, 1.0, 0.01) << "roughness " << r << " theta " << theta;
    }
    std::printf("\n");
  }
}

// eval's expected f cos against the walk's: for a white lobe both estimate the same
// light up to roughness 0.7. Rougher, eval integrates to less than the walk's albedo,
// as Cycles 3.4's own mf_eval_glossy does (docs/accuracy.md), so it is not compared there.
TEST(MicrofacetWalk, MultiscatterGgxWalkEvalMatchesSample) {
  for (float r : {0.3f, 0.7f})
    for (float theta : {0.3f, 1.2f}) {
      const Vec3 wo = direction(theta, 0.2f);
      MultiscatterGgxLobe lobe = white_walk(r * r);
      lobe.set_rotation(0.4f);
      const double s = sampled_albedo(lobe, wo), e = eval_integral(lobe, wo, 1.0f, false);
      EXPECT_NEAR(e, s, 0.025) << "roughness " << r << " theta " << theta;
    }
}

MultiscatterGgxGlassLobe white_glass(float alpha, float eta) {
  MultiscatterGgxGlassLobe lobe;
  lobe.alpha = alpha;
  lobe.eta = eta;
  return lobe;
}

TEST(MicrofacetWalk, MultiscatterGgxGlassWalkWhiteFurnace) {
  // A white dielectric walk loses nothing but the walks that stay longer than 10
  // bounces; single-scattering GGX glass (energy counted without its 1 / eta^2),
  // printed beside it, loses much of its light when rough.
  for (float eta : {1.5f, 1.0f / 1.5f})
    for (float r : {0.1f, 0.4f, 0.7f, 1.0f}) {
      const MicrofacetDielectricLobe single{microfacet_distribution(MicrofacetModel::GGX, r * r, r * r), eta, true, true};
      std::printf("white furnace, multiscatter (single) GGX glass, eta %.3f roughness %.2f:", eta, r);
      for (float theta : {0.0f, 0.6f, 1.1f, 1.45f}) {
        const Vec3 wo = direction(theta, 0.2f);
        const double m = sampled_albedo(white_glass(r * r, eta), wo);
        double t1 = 0;
        const double s1 = sampled_albedo(single, wo, &t1);
        std::printf(" %.4f (%.4f)", m, s1);
        EXPECT_NEAR(m, 1.0, 0.01) << "eta " << eta << " roughness " << r << " theta " << theta;
      }
      std::printf("\n");
    }
}

// The glass walk's eval and sample are Cycles' and, as there, estimate different
// functions (bsdf/microfacet_walk.h): no χ² of one against the other. Reflection,
// where Cycles' choices hardly separate them, must agree; over the whole sphere eval
// must integrate to what Cycles 3.4's own mf_eval_glass integrates to (compiled from
// its kernel source and integrated the same way: the references below, at wo 0.7 rad).
TEST(MicrofacetWalk, MultiscatterGgxGlassWalkEvalMatchesSampleAndCycles) {
  struct Case { float eta, r, theta; };
  for (const Case c : {Case{1.5f, 0.3f, 0.2f}, Case{1.5f, 0.5f, 0.7f}, Case{1.5f, 0.8f, 1.2f},
                       Case{1.0f / 1.5f, 0.3f, 0.7f}, Case{1.0f / 1.5f, 0.5f, 0.7f}}) {
    const AnyLobe lobe = white_glass(c.r * c.r, c.eta);
    const Vec3 wo = direction(c.theta, 0.2f);
    double transmitted = 0;
    const double reflected = sampled_albedo(lobe, wo, &transmitted) - transmitted;
    const double e = eval_integral(lobe, wo, 1.0f, false);
    EXPECT_NEAR(e, reflected, 0.05 * reflected + 0.001)
        << "eta " << c.eta << " roughness " << c.r << " theta " << c.theta;
  }
  struct Reference { float eta, r; double cycles; };
  for (const Reference c : {Reference{1.5f, 0.8f, 0.798}, Reference{1.0f / 1.5f, 0.3f, 0.482},
                            Reference{1.0f / 1.5f, 0.8f, 1.027}}) {
    const double e = eval_integral(white_glass(c.r * c.r, c.eta), direction(0.7f, 0.2f), 1.0f, true);
    EXPECT_NEAR(e, c.cycles, 0.015 * c.cycles) << "eta " << c.eta << " roughness " << c.r;
  }
}

// Cycles 3.4 draws a shading point's walks from its 32-bit LCG (kernel/sample/lcg.h)
// seeded with pixel hash + sample x 0xb4bc3953 + 16 per bounce (PRNG_BOUNCE_NUM),
// so the walks of consecutive path vertices are correlated; that moves the
// expected value of rough glass (test_rough_glass.py), so Strata's streams are
// seeded alike.
TEST(MicrofacetWalk, MultiscatterGgxWalksOfAPathAreCyclesCorrelatedStreams) {
  const auto cycles_uniform = [](std::uint32_t& state) {
    state = 1103515245u * state + 12345u;
    return float(state) * (1.0f / float(0xFFFFFFFFu));
  };
  for (std::uint32_t base : {0u, 12345u, 0xdeadbeefu})
    for (std::uint32_t vertex : {0u, 1u, 7u}) {
      std::uint32_t state = 1103515245u * (base + 16u * (vertex + 1u)) + 12345u;  // Cycles' lcg_state_init
      WalkRandom walk = WalkRandom::at_vertex(base, vertex);
      for (int i = 0; i < 8; ++i) EXPECT_EQ(walk.uniform(), cycles_uniform(state)) << base << " " << vertex << " " << i;
    }
  // What the seeding does: of light through a slab of rough glass (roughness 0.6,
  // eta 1.45, the test scene's), refracted at its top and then at its bottom (two
  // consecutive vertices), Cycles' seeding lets 1.3 % leave within 8 degrees of the
  // normal, independent walks 5.7 %.
  const MultiscatterGgxGlassLobe top = white_glass(0.36f, 1.45f), bottom = white_glass(0.36f, 1.0f / 1.45f);
  const Vec3 wo = direction(0.3f, 0.2f);
  Pcg32 rng(7, 3);
  const int n = 400000;
  const auto straight_through = [&](bool cycles) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
      const std::uint32_t base = rng.next_u32();
      WalkRandom first = WalkRandom::at_vertex(base, 0);
      WalkRandom second = cycles ? WalkRandom::at_vertex(base, 1) : WalkRandom::at_vertex(rng.next_u32(), 1);
      if (const auto a = top.sample(wo, first); a && a->wi.z < 0)
        if (const auto b = bottom.sample(-a->wi, second); b && b->wi.z < -0.99f) ++count;
    }
    return double(count) / n;
  };
  const double cycles = straight_through(true), independent = straight_through(false);
  std::printf("slab: light leaving within 8 degrees of the normal, Cycles' seeding %.4f, independent walks %.4f\n",
              cycles, independent);
  EXPECT_NEAR(cycles, 0.0127, 0.002);
  EXPECT_NEAR(independent, 0.0571, 0.003);
}

}  // namespace
}  // namespace strata
