// Every single BSDF lobe at several roughnesses and incident angles (down to
// grazing), through check_lobe() (support/lobe_checks.h), and what each lobe adds of
// its own: anisotropy's rotation, the clearcoat's sampling, refraction without
// Fresnel, the smooth interfaces. The random-walk lobes are microfacet_walk_test.cpp's,
// their mixtures bsdf_mixture_test.cpp's.
#include "strata/bsdf/lobes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "strata/math/rng.h"
#include "support/chi2.h"
#include "support/lobe_checks.h"

namespace strata {
namespace {

using namespace test;

TEST(Lobes, Lambert) { check_lobe({"lambert", LambertLobe{}, true, true}); }

TEST(Lobes, OrenNayar) {
  for (float s : {0.2f, 1.0f}) check_lobe({"oren-nayar " + std::to_string(s), OrenNayarLobe(s), true, false});
}

TEST(Lobes, PrincipledDiffuseAndSheen) {
  // Disney's retro-reflection adds energy at grazing angles for rough surfaces, by
  // design and in Cycles alike; without roughness the lobe stays below one.
  check_lobe({"principled diffuse r0", PrincipledDiffuseLobe{0.0f}, true, false});
  check_lobe({"principled diffuse r0.5", PrincipledDiffuseLobe{0.5f}, true, false, true, 1.1});
  check_lobe({"principled diffuse r1", PrincipledDiffuseLobe{1.0f}, true, false, true, 1.6});
  check_lobe({"sheen", SheenLobe{}, true, false});
}

TEST(Lobes, Translucent) { check_lobe({"translucent", TranslucentLobe{}, false, true}); }

TEST(Lobes, MicrofacetReflection) {
  for (MicrofacetModel m : {MicrofacetModel::GGX, MicrofacetModel::Beckmann})
    for (float a : {0.1f, 0.5f, 1.0f}) {
      const bool ggx = m == MicrofacetModel::GGX;
      check_lobe({std::string(ggx ? "ggx " : "beckmann ") + std::to_string(a),
                  MicrofacetReflectionLobe{microfacet_distribution(m, a, a), Fresnel{}}, true, false, true, 1.0, a < 0.3f ? 1.5f : 2.0f});
    }
  // Anisotropic, and with a Fresnel term.
  Fresnel f;
  f.mode = Fresnel::Mode::Dielectric;
  f.ior = 1.5f;
  check_lobe({"ggx aniso", MicrofacetReflectionLobe{microfacet_distribution(MicrofacetModel::GGX, 0.15f, 0.6f), f}, true, false});
  // Nearly smooth: too peaked to bin, still consistent pointwise.
  check_lobe({"ggx 0.01", MicrofacetReflectionLobe{microfacet_distribution(MicrofacetModel::GGX, 0.01f, 0.01f), Fresnel{}}, true, false,
              false});
}

MicrofacetReflectionLobe rotated(MicrofacetModel m, float ax, float ay, float turns) {
  MicrofacetReflectionLobe l{microfacet_distribution(m, ax, ay), Fresnel{}};
  l.set_rotation(2.0f * kPi * turns);
  return l;
}

TEST(Lobes, AnisotropicMicrofacetReflectionRotated) {
  // Sampling follows the pdf with the tangent turned (viewer at phi 0.3, so the
  // turn changes the lobe seen): GGX visible normals and Beckmann, stretched both ways.
  for (MicrofacetModel m : {MicrofacetModel::GGX, MicrofacetModel::Beckmann})
    for (const auto& [ax, ay] : {std::pair{0.08f, 0.5f}, std::pair{0.6f, 0.15f}})
      for (float turns : {0.125f, 0.3f, -0.4f}) {
        const bool ggx = m == MicrofacetModel::GGX;
        check_lobe({std::string(ggx ? "ggx" : "beckmann") + " aniso " + std::to_string(ax) + "/" + std::to_string(ay) +
                        " turned " + std::to_string(turns),
                    rotated(m, ax, ay, turns), true, false, true, 1.0,
                    // Beckmann samples D cos, not visible normals: at 89 degrees its narrow
                    // axis is too peaked to bin (as for the isotropic lobes below 0.3).
                    ggx ? 2.0f : 1.5f});
      }
}

TEST(Lobes, AnisotropicRotationTurnsTheTangentCounterClockwise) {
  // Cycles turns T about N by 2 pi rotation (right hand): alpha_x then runs along
  // (cos, sin, 0) of the frame. A half vector leaning that way must see the density
  // the unrotated lobe has leaning along x; turned a quarter, alpha_x and alpha_y swap.
  const float ax = 0.5f, ay = 0.1f, turns = 0.125f, phi = 2.0f * kPi * turns;
  const MicrofacetReflectionLobe plain{microfacet_distribution(MicrofacetModel::GGX, ax, ay), Fresnel{}};
  const MicrofacetReflectionLobe turned = rotated(MicrofacetModel::GGX, ax, ay, turns);
  const Vec3 wo = normalize(Vec3(0.2f, -0.1f, 1.0f));
  for (const float lean : {0.2f, 0.5f, 0.9f}) {
    const Vec3 h_plain = normalize(Vec3(lean, 0, 1)), h_turned = normalize(Vec3(lean * std::cos(phi), lean * std::sin(phi), 1));
    // wi mirrored about the half vector, with wo turned along.
    const Vec3 wo_turned{wo.x * std::cos(phi) - wo.y * std::sin(phi), wo.x * std::sin(phi) + wo.y * std::cos(phi), wo.z};
    const float a = plain.eval(wo, reflect(wo, h_plain)).x, b = turned.eval(wo_turned, reflect(wo_turned, h_turned)).x;
    EXPECT_NEAR(a, b, 1e-4f * a + 1e-7f) << "lean " << lean;
    // The mirror turn (clockwise) sees a different density.
    const Vec3 h_wrong = normalize(Vec3(lean * std::cos(phi), -lean * std::sin(phi), 1));
    EXPECT_GT(std::abs(turned.eval(wo, reflect(wo, h_wrong)).x - plain.eval(wo, reflect(wo, h_plain)).x), 1e-3f * a);
  }
  const MicrofacetReflectionLobe quarter = rotated(MicrofacetModel::GGX, ax, ay, 0.25f);
  const MicrofacetReflectionLobe swapped{microfacet_distribution(MicrofacetModel::GGX, ay, ax), Fresnel{}};
  Pcg32 rng(3, 4);
  for (int i = 0; i < 100; ++i) {
    const Vec3 o = direction(1.5f * rng.next_float(), 6.28f * rng.next_float());
    const Vec3 w = direction(1.5f * rng.next_float(), 6.28f * rng.next_float());
    const float q = quarter.eval(o, w).x, sw = swapped.eval(o, w).x;
    ASSERT_NEAR(q, sw, 1e-4f * sw + 1e-6f);
    ASSERT_NEAR(quarter.pdf(o, w), swapped.pdf(o, w), 1e-4f * swapped.pdf(o, w) + 1e-6f);
  }
}

TEST(Lobes, MicrofacetReflectionWithoutFresnelKeepsMostEnergyWhenSmooth) {
  // GGX with F = 1 at low roughness: single scattering loses almost nothing.
  const MicrofacetReflectionLobe lobe{microfacet_distribution(MicrofacetModel::GGX, 0.1f, 0.1f), Fresnel{}};
  Pcg32 rng(1, 1);
  double e = 0;
  const Vec3 wo = direction(0.5f, 0);
  for (int i = 0; i < 100000; ++i) {
    const auto s = lobe.sample(wo, rng.next_float(), rng.next_float(), 0);
    if (s) e += s->weight.x;
  }
  EXPECT_GT(e / 100000, 0.97);
  EXPECT_LE(e / 100000, 1.001);
}

/// The Principled clearcoat's Fresnel (Cycles 3.4: F0 0.04, IOR 1.5).
Fresnel clearcoat_fresnel() {
  Fresnel f;
  f.mode = Fresnel::Mode::Principled;
  f.f0 = Rgb(0.04f);
  f.ior = 1.5f;
  return f;
}

TEST(Lobes, Clearcoat) {
  const Fresnel f = clearcoat_fresnel();
  // Pointwise consistency, energy and reciprocity; no χ²: the lobe samples GGX's
  // normals but states GTR1's pdf, as Cycles 3.4 does (see bsdf/lobes.h); the χ² of
  // what it draws is ClearcoatSamplesGgxVisibleNormalsOfItsAlpha.
  for (float a : {0.001f, 0.05f, 0.3f, 1.0f})
    check_lobe({"clearcoat " + std::to_string(a), ClearcoatLobe{a, f}, true, false, false});
}

TEST(Lobes, ClearcoatSamplesGgxVisibleNormalsOfItsAlpha) {
  // What the clearcoat's sample() draws, against the density it really has: GGX's
  // visible normals of the same alpha, mirrored (the pdf it states is GTR1's, as
  // Cycles 3.4's; Lobes.Clearcoat checks that one pointwise). Down to alpha 0.05;
  // below, the peak is too narrow to bin.
  const Fresnel f = clearcoat_fresnel();
  for (float a : {0.05f, 0.3f, 1.0f}) {
    const ClearcoatLobe coat{a, f};
    const MicrofacetReflectionLobe ggx{microfacet_distribution(MicrofacetModel::GGX, a, a), Fresnel{}};
    for (const float theta_o : kIncidentAngles) {
      if (a < 0.3f && theta_o > 1.5f) continue;  // the peak at 89 degrees: too narrow to bin
      const Vec3 wo = direction(theta_o, 0.3f);
      const int tb = 32, pb = 32;
      const auto expected = test::integrate_sphere_bins(
          [&](double x, double y, double z) { return double(ggx.pdf(wo, Vec3{float(x), float(y), float(z)})); }, tb,
          pb, 16);
      Pcg32 rng(29, 31);
      const auto r = test::chi2_test(
          [&]() -> int {
            const auto s = coat.sample(wo, rng.next_float(), rng.next_float(), rng.next_float());
            if (!s) return -2;
            return test::sphere_bin(s->wi.x, s->wi.y, s->wi.z, tb, pb);
          },
          expected, 100000);
      EXPECT_GT(r.p_value, 1e-4) << "alpha " << a << " theta_o " << theta_o << ": " << r.summary();
    }
  }
}

TEST(Lobes, RoughDielectric) {
  for (float eta : {1.5f, 1.0f / 1.5f})
    for (float a : {0.1f, 0.4f, 0.9f}) {
      // As Cycles', transmitted light carries no radiance 1/eta^2: R + T conserves energy.
      check_lobe({"dielectric eta " + std::to_string(eta) + " alpha " + std::to_string(a),
                  MicrofacetDielectricLobe{microfacet_distribution(MicrofacetModel::GGX, a, a), eta, true, true}, false, false, true, 1.0,
                  a < 0.3f ? 1.5f : 2.0f, 1.0f});
    }
}

TEST(Lobes, RoughRefractionWithoutFresnel) {
  // Cycles' refraction closure: all light refracted (up to masking and total internal
  // reflection), without radiance's 1 / eta^2 (as Cycles). Its pdf also covers
  // pairs sample() never makes (facets facing away, as Cycles evaluates them): no χ².
  for (float eta : {1.5f, 1.0f / 1.5f})
    for (float a : {0.1f, 0.4f}) {
      check_lobe({"refraction without Fresnel, eta " + std::to_string(eta) + " alpha " + std::to_string(a),
                  MicrofacetDielectricLobe{microfacet_distribution(MicrofacetModel::GGX, a, a), eta, false, true, false}, false, false,
                  false, 1.0, 2.0f, 1.0f});
    }
  // Cycles 3.4's bsdf_microfacet_ggx_eval_transmit leaving glass of 1.45 along the
  // normal (alpha 0.25): 0.20686 at 20 degrees outside, where the facet faces both
  // directions, and 0.00726 at 59 degrees, where it faces away: Strata's own values.
  const float eta_out = 1.0f / 1.45f;
  const MicrofacetDielectricLobe out{microfacet_distribution(MicrofacetModel::GGX, 0.25f, 0.25f), eta_out, false, true, false};
  const auto cycles = [&](float degrees) {
    const float t = degrees * kPi / 180.0f;
    return out.eval({0, 0, 1}, {std::sin(t), 0, -std::cos(t)}).x;
  };
  EXPECT_NEAR(cycles(20.0f), 0.20686f, 2e-4f);
  EXPECT_NEAR(cycles(59.0f), 0.00726f, 2e-5f);
  // Without the facets' Fresnel it passes the light a Fresnel-weighted refraction
  // reflects: at 63 degrees onto glass of 1.5, about 10 % more.
  const Vec3 wo = direction(1.1f, 0.3f);
  double t_off = 0, t_on = 0;
  sampled_albedo(MicrofacetDielectricLobe{microfacet_distribution(MicrofacetModel::GGX, 0.1f, 0.1f), 1.5f, false, true, false}, wo, &t_off);
  sampled_albedo(MicrofacetDielectricLobe{microfacet_distribution(MicrofacetModel::GGX, 0.1f, 0.1f), 1.5f, false, true, true}, wo, &t_on);
  EXPECT_GT(t_off, t_on * 1.08);
  EXPECT_LT(t_off, 1.0);
}

TEST(Lobes, SmoothDielectricAndMirror) {
  Pcg32 rng(3, 3);
  for (const float eta : {1.5f, 1.0f / 1.5f}) {
    const SpecularDielectricLobe glass{eta, true, true};
    for (const float theta : kIncidentAngles) {
      const Vec3 wo = direction(theta, 1.0f);
      double reflected = 0, transmitted = 0;
      const int n = 20000;
      for (int i = 0; i < n; ++i) {
        const auto s = glass.sample(wo, 0, 0, rng.next_float());
        ASSERT_TRUE(s);
        ASSERT_TRUE(s->delta);
        if (s->wi.z > 0) {
          ASSERT_NEAR(s->wi.x, -wo.x, 1e-6f);
          reflected += s->weight.x;
        } else {
          // Snell: eta sin(theta_t) = sin(theta_i)
          const float sin_t = std::sqrt(s->wi.x * s->wi.x + s->wi.y * s->wi.y);
          ASSERT_NEAR(eta * sin_t, std::sin(theta), 1e-4f);
          transmitted += s->weight.x;  // no radiance 1 / eta^2, as Cycles
        }
      }
      EXPECT_NEAR((reflected + transmitted) / n, 1.0, 1e-6) << "eta " << eta << " theta " << theta;
      EXPECT_NEAR(reflected / n, fresnel_dielectric(wo.z, eta), 0.02);
    }
  }
  const SpecularReflectionLobe mirror{};
  const auto s = mirror.sample(direction(0.7f, 0.2f), 0, 0, 0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->weight.x, 1.0f);
  EXPECT_NEAR(s->wi.z, std::cos(0.7f), 1e-6f);
}

TEST(Fresnel, DielectricLimits) {
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-4f);
  EXPECT_NEAR(fresnel_dielectric(0.0f, 1.5f), 1.0f, 1e-4f);
  EXPECT_EQ(fresnel_dielectric(0.1f, 1.0f / 1.5f), 1.0f);  // total internal reflection
  Fresnel p;
  p.mode = Fresnel::Mode::Principled;
  p.f0 = {0.9f, 0.5f, 0.1f};
  p.ior = 1.5f;
  EXPECT_NEAR(p.eval(1.0f).y, 0.5f, 1e-5f);
  EXPECT_NEAR(p.eval(0.0f).y, 1.0f, 1e-5f);
}

}  // namespace
}  // namespace strata
