// Every BSDF lobe at several roughnesses and incident angles (down to grazing):
// χ² of sample() against pdf(), pdf() equal to the pdf sample() returned, sample
// weights equal to eval / pdf, energy never above one (and equal to one where the
// model conserves energy), reciprocity where the model is reciprocal.
#include "strata/bsdf/lobes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "strata/bsdf/bsdf.h"
#include "strata/math/rng.h"
#include "strata/math/frame.h"
#include "strata/scene/closure_builder.h"
#include "support/chi2.h"

namespace strata {
namespace {

Vec3 direction(float theta, float phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

const float kIncidentAngles[] = {0.05f, 0.6f, 1.1f, 1.45f, 1.55f};  // 1.55 rad: 89 degrees

struct LobeCase {
  std::string name;
  AnyLobe lobe;
  bool reciprocal;
  bool conserves;        ///< all energy reflected or transmitted (within a tolerance)
  bool chi2 = true;      ///< too peaked to bin: pointwise checks only
  double max_energy = 1.0;  ///< the model's own bound on the integral of f cos
  float chi2_max_theta = 2.0f;  ///< above this incidence the peak is too narrow to bin
  float transmitted_scale = 1.0f;  ///< eta^2: undoes the radiance scaling for the energy check
};

template <typename F>
auto visit(const AnyLobe& l, F&& f) {
  return std::visit(std::forward<F>(f), l);
}

void check_lobe(const LobeCase& c) {
  for (const float theta_o : kIncidentAngles) {
    const Vec3 wo = direction(theta_o, 0.3f);
    SCOPED_TRACE(c.name + ", theta_o " + std::to_string(theta_o));
    Pcg32 rng(17, 23);
    int mismatched_pdf = 0, mismatched_weight = 0, samples_made = 0;
    double energy = 0, energy2 = 0;
    const int n = 100000, tb = 32, pb = 32;
    std::vector<double> expected = test::integrate_sphere_bins(
        [&](double x, double y, double z) { return visit(c.lobe, [&](const auto& l) { return double(l.pdf(wo, Vec3{float(x), float(y), float(z)})); }); },
        tb, pb, 16);  // fine integration: the lobes are peaked near grazing
    const auto r = test::chi2_test(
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
          return test::sphere_bin(s->wi.x, s->wi.y, s->wi.z, tb, pb);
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

MicrofacetDistribution dist(MicrofacetModel m, float ax, float ay) {
  MicrofacetDistribution d;
  d.model = m;
  d.alpha_x = ax;
  d.alpha_y = ay;
  return d;
}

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
                  MicrofacetReflectionLobe{dist(m, a, a), Fresnel{}}, true, false, true, 1.0, a < 0.3f ? 1.5f : 2.0f});
    }
  // Anisotropic, and with a Fresnel term.
  Fresnel f;
  f.mode = Fresnel::Mode::Dielectric;
  f.ior = 1.5f;
  check_lobe({"ggx aniso", MicrofacetReflectionLobe{dist(MicrofacetModel::GGX, 0.15f, 0.6f), f}, true, false});
  // Nearly smooth: too peaked to bin, still consistent pointwise.
  check_lobe({"ggx 0.01", MicrofacetReflectionLobe{dist(MicrofacetModel::GGX, 0.01f, 0.01f), Fresnel{}}, true, false,
              false});
}

MicrofacetReflectionLobe rotated(MicrofacetModel m, float ax, float ay, float turns) {
  MicrofacetReflectionLobe l{dist(m, ax, ay), Fresnel{}};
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
  const MicrofacetReflectionLobe plain{dist(MicrofacetModel::GGX, ax, ay), Fresnel{}};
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
  const MicrofacetReflectionLobe swapped{dist(MicrofacetModel::GGX, ay, ax), Fresnel{}};
  Pcg32 rng(3, 4);
  for (int i = 0; i < 100; ++i) {
    const Vec3 o = direction(1.5f * rng.next_float(), 6.28f * rng.next_float());
    const Vec3 w = direction(1.5f * rng.next_float(), 6.28f * rng.next_float());
    const float q = quarter.eval(o, w).x, sw = swapped.eval(o, w).x;
    ASSERT_NEAR(q, sw, 1e-4f * sw + 1e-6f);
    ASSERT_NEAR(quarter.pdf(o, w), swapped.pdf(o, w), 1e-4f * swapped.pdf(o, w) + 1e-6f);
  }
}

// The renderer's threads share each material's prebuilt Bsdf: its eval, pdf and sample
// must not depend on what other threads asked it. Two threads alternate between
// viewers on one Principled Bsdf (five closures, viewer-dependent sample weights) and
// must get the single-threaded pdfs bit for bit. Shown failing (thousands of
// mismatches) with a per-viewer cache of the closures' weights kept in the Bsdf.
TEST(Bsdf, SharedBsdfGivesTheSameValuesOnManyThreads) {
  ClosureDesc p;
  p.type = ClosureType::Principled;
  p.roughness = 0.3f;
  p.metallic = 0.3f;
  p.sheen = 0.8f;
  p.clearcoat = 1.0f;
  p.transmission = 0.2f;
  const Bsdf bsdf = build_bsdf({p});
  ASSERT_GT(bsdf.size(), 2);
  Pcg32 rng(3, 4);
  std::vector<std::pair<Vec3, Vec3>> pairs(64);
  for (auto& [wo, wi] : pairs) {
    wo = direction(1.4f * rng.next_float(), 6.28f * rng.next_float());
    wi = direction(1.4f * rng.next_float(), 6.28f * rng.next_float());
  }
  std::vector<float> expected;
  for (const auto& [wo, wi] : pairs) expected.push_back(bsdf.pdf(wo, wi));
  std::atomic<int> mismatches{0};
  const auto hammer = [&](int offset) {
    for (int round = 0; round < 10000; ++round)
      for (std::size_t k = offset; k < pairs.size(); k += 2)
        for (int ask = 0; ask < 3; ++ask)  // as a path vertex asks: light's eval, sample, its eval
          if (bsdf.pdf(pairs[k].first, pairs[k].second) != expected[k]) ++mismatches;
  };
  std::thread a(hammer, 0), b(hammer, 1);
  a.join();
  b.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(Bsdf, AnisotropyMapsToAlphaAsCycles) {
  // Cycles 3.4 (svm_closure.h): Principled aspect = sqrt(1 - 0.9 a), alpha_x = r^2 /
  // aspect, alpha_y = r^2 aspect; Anisotropic BSDF alpha_x = r^2 (1 - a), alpha_y =
  // r^2 / (1 - a) (a < 0: the other way round); rotation in turns of the tangent.
  const auto microfacet = [](const Bsdf& b) { return std::get<MicrofacetReflectionLobe>(b.closure(0).lobe); };
  ClosureDesc p;
  p.type = ClosureType::Principled;
  p.metallic = 1;
  p.roughness = 0.4f;
  p.anisotropic = 0.5f;
  p.anisotropic_rotation = 0.125f;
  const MicrofacetReflectionLobe lp = microfacet(build_bsdf({p}));
  EXPECT_NEAR(lp.dist.alpha_x, 0.16f / std::sqrt(0.55f), 1e-6f);
  EXPECT_NEAR(lp.dist.alpha_y, 0.16f * std::sqrt(0.55f), 1e-6f);
  EXPECT_NEAR(lp.rotation.cos, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(lp.rotation.sin, std::sqrt(0.5f), 1e-6f);
  ClosureDesc a;
  a.type = ClosureType::Anisotropic;
  a.color = {1, 1, 1};
  a.roughness = 0.4f;
  a.anisotropic = 0.5f;
  MicrofacetReflectionLobe la = microfacet(build_bsdf({a}));
  EXPECT_NEAR(la.dist.alpha_x, 0.08f, 1e-6f);
  EXPECT_NEAR(la.dist.alpha_y, 0.32f, 1e-6f);
  a.anisotropic = -0.5f;
  la = microfacet(build_bsdf({a}));
  EXPECT_NEAR(la.dist.alpha_x, 0.32f, 1e-6f);
  EXPECT_NEAR(la.dist.alpha_y, 0.08f, 1e-6f);
  a.type = ClosureType::Glossy;  // Blender 3.4's Glossy BSDF has no anisotropy
  la = microfacet(build_bsdf({a}));
  EXPECT_EQ(la.dist.alpha_x, la.dist.alpha_y);
}

TEST(Lobes, MicrofacetReflectionWithoutFresnelKeepsMostEnergyWhenSmooth) {
  // GGX with F = 1 at low roughness: single scattering loses almost nothing.
  const MicrofacetReflectionLobe lobe{dist(MicrofacetModel::GGX, 0.1f, 0.1f), Fresnel{}};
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

// Multiscatter GGX (the random walk, bsdf/microfacet_walk.h): a white conductor or
// glass keeps all light at every roughness and incidence (the walk stops after 10
// bounces: within 1 %), where single scattering loses up to ~60 %; eval and sample
// estimate the same f cos for white lobes (where Cycles' choices do not separate
// them); pdf() is the one sample() states. No χ²: the walk's density has no closed form.
double walk_albedo(const AnyLobe& lobe, const Vec3& wo, double* transmitted = nullptr) {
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

TEST(Lobes, MultiscatterGgxWalkWhiteFurnace) {
  for (float r : {0.05f, 0.2f, 0.4f, 0.6f, 0.8f, 1.0f}) {
    const MicrofacetReflectionLobe single{dist(MicrofacetModel::GGX, r * r, r * r), Fresnel{}};
    std::printf("white furnace, multiscatter (single) GGX, roughness %.2f:", r);
    for (float theta : {0.0f, 0.5f, 1.0f, 1.3f, 1.45f, 1.55f}) {
      const Vec3 wo = direction(theta, 0.2f);
      const double m = walk_albedo(white_walk(r * r), wo), s1 = walk_albedo(single, wo);
      std::printf(" %.4f (%.4f)", m, s1);
      EXPECT_NEAR(m, 1.0, 0.01) << "roughness " << r << " theta " << theta;
    }
    std::printf("\n");
  }
}

// eval's expected f cos against the walk's: for a white lobe both estimate the same
// light up to roughness 0.7 (within 2.5 %). At roughness 1 and 17° eval integrates
// to 0.86 of the walk's albedo: so does Cycles 3.4's own mf_eval_glossy (0.8589;
// 0.9795 at roughness 0.7, 17°), compiled from its kernel source and integrated the
// same way, and a Principled metal of roughness 1 renders as Cycles' does (README).
TEST(Lobes, MultiscatterGgxWalkEvalMatchesSample) {
  for (float r : {0.3f, 0.7f})
    for (float theta : {0.3f, 1.2f}) {
      const Vec3 wo = direction(theta, 0.2f);
      MultiscatterGgxLobe lobe = white_walk(r * r);
      lobe.set_rotation(0.4f);
      const double s = walk_albedo(lobe, wo), e = eval_integral(lobe, wo, 1.0f, false);
      EXPECT_NEAR(e, s, 0.025) << "roughness " << r << " theta " << theta;
    }
}

MultiscatterGgxGlassLobe white_glass(float alpha, float eta) {
  MultiscatterGgxGlassLobe lobe;
  lobe.alpha = alpha;
  lobe.eta = eta;
  return lobe;
}

TEST(Lobes, MultiscatterGgxGlassWalkWhiteFurnace) {
  // A white dielectric walk loses nothing but the walks that stay longer than 10
  // bounces; single-scattering GGX glass (energy counted without its 1 / eta^2) loses
  // up to 66 % (eta 1/1.5, roughness 1, 83 degrees).
  for (float eta : {1.5f, 1.0f / 1.5f})
    for (float r : {0.1f, 0.4f, 0.7f, 1.0f}) {
      const MicrofacetDielectricLobe single{dist(MicrofacetModel::GGX, r * r, r * r), eta, true, true};
      std::printf("white furnace, multiscatter (single) GGX glass, eta %.3f roughness %.2f:", eta, r);
      for (float theta : {0.0f, 0.6f, 1.1f, 1.45f}) {
        const Vec3 wo = direction(theta, 0.2f);
        const double m = walk_albedo(white_glass(r * r, eta), wo);
        double t1 = 0;
        const double s1 = walk_albedo(single, wo, &t1);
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
// its kernel source and integrated the same way, session 4: 0.798, 0.482 and 1.027
// at wo 0.7 rad for eta 1.5 / roughness 0.8, eta 1/1.5 / 0.3 and 1/1.5 / 0.8).
TEST(Lobes, MultiscatterGgxGlassWalkEvalMatchesSampleAndCycles) {
  struct Case { float eta, r, theta; };
  for (const Case c : {Case{1.5f, 0.3f, 0.2f}, Case{1.5f, 0.5f, 0.7f}, Case{1.5f, 0.8f, 1.2f},
                       Case{1.0f / 1.5f, 0.3f, 0.7f}, Case{1.0f / 1.5f, 0.5f, 0.7f}}) {
    const AnyLobe lobe = white_glass(c.r * c.r, c.eta);
    const Vec3 wo = direction(c.theta, 0.2f);
    double transmitted = 0;
    const double reflected = walk_albedo(lobe, wo, &transmitted) - transmitted;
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
// expected value of rough glass (test_rough_glass.py: the floor through the sphere
// 9.6 % brighter with independent walks), so Strata's streams are seeded alike.
TEST(Lobes, MultiscatterGgxWalksOfAPathAreCyclesCorrelatedStreams) {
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
    const MicrofacetReflectionLobe ggx{dist(MicrofacetModel::GGX, a, a), Fresnel{}};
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
                  MicrofacetDielectricLobe{dist(MicrofacetModel::GGX, a, a), eta, true, true}, false, false, true, 1.0,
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
                  MicrofacetDielectricLobe{dist(MicrofacetModel::GGX, a, a), eta, false, true, false}, false, false,
                  false, 1.0, 2.0f, 1.0f});
    }
  // Cycles 3.4's bsdf_microfacet_ggx_eval_transmit leaving glass of 1.45 along the
  // normal (alpha 0.25): 0.20686 at 20 degrees outside, where the facet faces both
  // directions, and 0.00726 at 59 degrees, where it faces away: Strata's own values.
  const float eta_out = 1.0f / 1.45f;
  const MicrofacetDielectricLobe out{dist(MicrofacetModel::GGX, 0.25f, 0.25f), eta_out, false, true, false};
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
  walk_albedo(MicrofacetDielectricLobe{dist(MicrofacetModel::GGX, 0.1f, 0.1f), 1.5f, false, true, false}, wo, &t_off);
  walk_albedo(MicrofacetDielectricLobe{dist(MicrofacetModel::GGX, 0.1f, 0.1f), 1.5f, false, true, true}, wo, &t_on);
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

// --- Mixtures --------------------------------------------------------------------

/// A red Principled plastic with sheen: diffuse, sheen and specular closures.
ClosureDesc sheen_plastic() {
  ClosureDesc c;
  c.type = ClosureType::Principled;
  c.color = {0.8f, 0.3f, 0.2f};
  c.roughness = 0.4f;
  c.sheen = 0.5f;
  return c;
}

TEST(Bsdf, PrincipledMixtureSamplesItsOwnPdf) {
  const ClosureDesc c = sheen_plastic();
  // No clearcoat: it samples GGX but states GTR1's pdf, as Cycles does (Lobes.Clearcoat).
  const Bsdf b = build_bsdf({c});
  EXPECT_EQ(b.size(), 3);  // diffuse, sheen, specular
  for (const float theta : {0.3f, 1.2f, 1.5f}) {
    const Vec3 wo = direction(theta, 0.4f);
    Pcg32 rng(8, 8);
    const int tb = 32, pb = 32;
    const auto expected = test::integrate_sphere_bins(
        [&](double x, double y, double z) { return double(b.pdf(wo, Vec3{float(x), float(y), float(z)})); }, tb, pb, 6);
    double energy = 0;
    const int n = 100000;
    const auto r = test::chi2_test(
        [&]() -> int {
          const auto s = b.sample(wo, rng.next_float(), rng.next_float(), rng.next_float(), rng.next_float());
          if (!s) return -2;
          EXPECT_NEAR(b.pdf(wo, s->wi), s->pdf, 1e-3f * s->pdf);
          energy += luminance(s->weight);
          return test::sphere_bin(s->wi.x, s->wi.y, s->wi.z, tb, pb);
        },
        expected, n);
    if (theta < 1.4f) {  // at grazing the clearcoat peak is too narrow to bin
      EXPECT_GT(r.p_value, 1e-4) << "theta " << theta << ": " << r.summary();
    }
    EXPECT_LT(energy / n, 1.0);
  }
}

TEST(Bsdf, ASampleCarriesTheMixturesEvalWhereItComputedIt) {
  // The path tracer reads a sample's value (the mixture's eval in wi, split by lobe
  // family) for its pass split and bump shadowing instead of evaluating again: it must
  // be eval(wo, wi), and absent where a random walk drew the eval's numbers.
  ClosureDesc c = sheen_plastic();
  c.transmission = 0.3f;
  c.transmission_roughness = 0.2f;
  const Bsdf b = build_bsdf({c});
  Pcg32 rng(4, 2);
  int with_value = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 wo = direction(1.5f * rng.next_float(), 6.28f * rng.next_float());
    const auto s = b.sample(wo, rng.next_float(), rng.next_float(), rng.next_float(), rng.next_float());
    if (!s) continue;
    ASSERT_EQ(s->value.has_value(), !s->delta);
    if (!s->value) continue;
    ++with_value;
    const BsdfEval e = b.eval(wo, s->wi);
    for (int ch = 0; ch < 3; ++ch) {
      ASSERT_NEAR(s->value->diffuse[ch], e.diffuse[ch], 1e-6f * e.diffuse[ch] + 1e-9f);
      ASSERT_NEAR(s->value->glossy[ch], e.glossy[ch], 1e-6f * e.glossy[ch] + 1e-9f);
      ASSERT_NEAR(s->value->transmission[ch], e.transmission[ch], 1e-6f * e.transmission[ch] + 1e-9f);
    }
    ASSERT_NEAR(s->value->pdf, e.pdf, 1e-6f * e.pdf);
  }
  EXPECT_GT(with_value, 10000);
  ClosureDesc walk;
  walk.type = ClosureType::Glossy;
  walk.distribution = Distribution::MultiscatterGGX;
  walk.roughness = 0.5f;
  c.transmission = 0;
  const Bsdf with_walk = build_bsdf({c, walk});
  for (int i = 0; i < 1000; ++i) {
    const auto s = with_walk.sample(direction(0.7f, 0.2f), rng.next_float(), rng.next_float(), rng.next_float(),
                                    rng.next_float());
    if (s) {
      ASSERT_FALSE(s->value.has_value());
    }
  }
}

TEST(Bsdf, SingleLambertDirectPathEqualsTheMixturePath) {
  // One Lambert closure takes Bsdf's direct path; the same closure split into two
  // halves takes the general mixture path. Both must give the same BSDF, in world
  // space with different diffuse and glossy frames, and sample their own pdf.
  ClosureDesc c;
  c.color = {0.8f, 0.3f, 0.2f};
  c.roughness = 0;
  const Bsdf single = build_bsdf({c});
  c.weight = {0.5f, 0.5f, 0.5f};
  const Bsdf halves = build_bsdf({c, c});
  ASSERT_EQ(single.size(), 1);
  ASSERT_EQ(halves.size(), 2);
  const ShadingFrames frames{Frame::from_normal(normalize(Vec3(0.2f, -0.4f, 0.9f))),
                             Frame::from_normal(normalize(Vec3(-0.3f, 0.1f, 0.95f)))};
  Pcg32 rng(3, 9);
  for (const float theta : {0.1f, 0.9f, 1.5f, 1.7f}) {
    const Vec3 wo = frames.diffuse.to_world(direction(theta, 0.7f));
    for (int k = 0; k < 2000; ++k) {
      const Vec3 wi = frames.diffuse.to_world(direction(std::acos(1 - 2 * rng.next_float()), 6.3f * rng.next_float()));
      const BsdfEval a = single.eval(frames, wo, wi), b = halves.eval(frames, wo, wi);
      ASSERT_NEAR(a.pdf, b.pdf, 1e-6f) << theta;
      ASSERT_NEAR(a.pdf, single.pdf(frames, wo, wi), 1e-7f);
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(a.diffuse[ch], b.diffuse[ch], 1e-6f) << theta;
      ASSERT_TRUE(is_black(a.glossy) && is_black(a.transmission));
    }
    const int tb = 16, pb = 16;
    const auto expected = test::integrate_sphere_bins(
        [&](double x, double y, double z) {
          return double(single.pdf(frames, wo, frames.diffuse.to_world(Vec3{float(x), float(y), float(z)})));
        },
        tb, pb, 6);
    int made = 0;
    const auto r = test::chi2_test(
        [&]() -> int {
          const auto s = single.sample(frames, wo, rng.next_float(), rng.next_float(), rng.next_float(), 0.5f);
          if (!s) return -2;
          ++made;
          EXPECT_NEAR(single.pdf(frames, wo, s->wi), s->pdf, 1e-4f * s->pdf);
          EXPECT_NEAR(s->weight.x, 0.8f, 1e-6f);
          EXPECT_FALSE(s->delta || s->transmission);
          const Vec3 l = frames.diffuse.to_local(s->wi);
          return test::sphere_bin(l.x, l.y, l.z, tb, pb);
        },
        expected, 20000);
    if (theta < 1.57f) {
      EXPECT_GT(r.p_value, 1e-4) << "theta " << theta << ": " << r.summary();
      EXPECT_EQ(made, 20000);
    } else {
      EXPECT_EQ(made, 0);  // seen from below its frame: no reflection
    }
  }
}

TEST(Bsdf, DefensiveSamplingPicksEveryClosureWithAnEighthOfTheSum) {
  // Lambert (sample weight 1) and a faint Glossy (0.01): defensive sampling, as at
  // Cycles' camera vertex, picks the glossy lobe with weight max(0.01, 1.01 / 8),
  // and the mixture's pdf is the one its samples state.
  ClosureDesc diffuse;
  diffuse.color = {1.0f, 1.0f, 1.0f};
  ClosureDesc glossy;
  glossy.type = ClosureType::Glossy;
  glossy.distribution = Distribution::GGX;
  glossy.roughness = 0.3f;
  glossy.color = {0.01f, 0.01f, 0.01f};
  for (const bool on : {false, true}) {
    const Bsdf plain = build_bsdf({diffuse, glossy});
    Bsdf b = plain;
    b.set_defensive_sampling(on);
    const Vec3 wo = direction(0.6f, 0.3f);
    Pcg32 rng(5, 7);
    int glossy_picks = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
      const auto s = b.sample(wo, rng.next_float(), rng.next_float(), rng.next_float(), rng.next_float());
      if (!s) continue;
      if (s->scatter == Scatter::Glossy) ++glossy_picks;
      ASSERT_NEAR(b.pdf(wo, s->wi), s->pdf, 1e-4f * s->pdf);
      // A view asked for defensive sampling (the path tracer's camera vertex) is that Bsdf.
      if (on) {
        ASSERT_EQ(BsdfView(plain, ShadingFrames::local(), wo, true).pdf(s->wi), b.pdf(wo, s->wi));
      }
    }
    const double expected = on ? (1.01 / 8) / (1.0 + 1.01 / 8) : 0.01 / 1.01;
    const double sigma = std::sqrt(expected * (1 - expected) / n);
    EXPECT_NEAR(double(glossy_picks) / n, expected, 4 * sigma) << (on ? "defensive" : "plain");
  }
}

TEST(Bsdf, MetallicPrincipledIsGlossyOnlyAndTransmissionIsGlass) {
  ClosureDesc c;
  c.type = ClosureType::Principled;
  c.metallic = 1;
  c.roughness = 0.3f;
  Bsdf b = build_bsdf({c});
  EXPECT_EQ(b.size(), 1);
  EXPECT_TRUE(is_black(b.diffuse_color()));
  c.metallic = 0;
  c.transmission = 1;
  c.roughness = 0;
  b = build_bsdf({c});
  // Full transmission: Cycles' glass, a mirror and a refraction closure, no separate specular.
  ASSERT_EQ(b.size(), 2);
  EXPECT_TRUE(std::holds_alternative<SpecularReflectionLobe>(b.closure(0).lobe));
  EXPECT_TRUE(b.closure(1).dielectric);
  EXPECT_FALSE(b.has_non_delta());
}

TEST(Bsdf, ColorPassesWeighTheClearcoatAsCycles) {
  // Cycles 3.4 gives the Principled clearcoat closure the Principled's own weight and
  // folds 0.25 x Clearcoat into its value, so GlossCol counts it at full weight (1 for
  // the specular layer + 1 for the clearcoat, whatever Clearcoat is; materials.blend's
  // clearcoat sphere: Cycles GlossCol 2.0) while the light it reflects is a quarter.
  for (const float clearcoat : {1.0f, 0.3f}) {
    ClosureDesc c;
    c.type = ClosureType::Principled;
    c.color = {0.05f, 0.25f, 0.05f};
    c.clearcoat = clearcoat;
    c.clearcoat_roughness = 0.1f;
    const Bsdf b = build_bsdf({c});
    Rgb diffuse, glossy, transmission;
    b.split_colors(0.7f, diffuse, glossy, transmission);
    EXPECT_FLOAT_EQ(glossy.x, 2.0f) << "clearcoat " << clearcoat;
    EXPECT_FLOAT_EQ(diffuse.y, 0.25f);
    EXPECT_TRUE(is_black(transmission));
    // Its share of the light stays 0.25 x Clearcoat: the closure's weight.
    EXPECT_FLOAT_EQ(b.closure(b.size() - 1).weight.x, 0.25f * clearcoat);
  }
}

// Cycles 3.4 builds rough glass (Glass BSDF, Principled GGX transmission) as two
// closures: reflection weighted by the Fresnel at the shading normal, refraction by
// max(1e-4, 1 - that), neither with a Fresnel over its facets; Principled's
// refraction takes Roughness combined with Transmission Roughness, its reflection
// Roughness and no base colour.
TEST(Bsdf, RoughGlassIsCyclesSplitOfReflectionAndRefraction) {
  ClosureDesc p;
  p.type = ClosureType::Principled;
  p.transmission = 1;
  p.roughness = 0.3f;
  p.transmission_roughness = 0.5f;
  p.ior = 1.45f;
  p.color = {0.5f, 1.0f, 1.0f};
  Bsdf b = build_bsdf({p});
  ASSERT_EQ(b.size(), 2);
  const auto* refl = std::get_if<MicrofacetReflectionLobe>(&b.closure(0).lobe);
  const auto* refr = std::get_if<MicrofacetDielectricLobe>(&b.closure(1).lobe);
  ASSERT_TRUE(refl && refr);
  EXPECT_FLOAT_EQ(refl->dist.alpha_x, 0.09f);
  EXPECT_FLOAT_EQ(refr->dist.alpha_x, 0.65f * 0.65f);
  EXPECT_TRUE(!refr->reflect && refr->refract && !refr->fresnel);
  EXPECT_FLOAT_EQ(b.closure(0).weight.x, 1.0f);  // no base colour on the reflection
  EXPECT_FLOAT_EQ(b.closure(1).weight.x, 0.5f);
  for (const float theta : {0.2f, 0.9f, 1.3f}) {
    const Vec3 wo = direction(theta, 0.4f);
    const float F = fresnel_dielectric(wo.z, 1.45f);
    Pcg32 rng(4, 4);
    for (int k = 0; k < 500; ++k) {
      const Vec3 wi = direction(std::acos(1 - 2 * rng.next_float()), 6.3f * rng.next_float());
      const BsdfEval e = b.eval(wo, wi);
      const Rgb r = refl->eval(wo, wi) * F, t = refr->eval(wo, wi) * std::max(1e-4f, 1.0f - F) * Rgb(0.5f, 1, 1);
      ASSERT_NEAR(e.glossy.y, r.y, 1e-5f + 1e-4f * r.y) << theta;
      ASSERT_NEAR(e.transmission.x, t.x, 1e-5f + 1e-4f * t.x) << theta;
    }
    // The mixture's pdf is the one its samples state (no χ²: the refraction closure's
    // pdf also covers pairs its sampling never makes, as Cycles', Lobes.RoughRefractionWithoutFresnel).
    for (int k = 0; k < 20000; ++k) {
      const auto s = b.sample(wo, rng.next_float(), rng.next_float(), rng.next_float(), rng.next_float());
      if (!s) continue;
      ASSERT_NEAR(b.pdf(wo, s->wi), s->pdf, 1e-3f * s->pdf) << theta;
    }
  }
  // From inside, the split and the reflection's Fresnel see the inverted index.
  b.set_exiting(true);
  EXPECT_FLOAT_EQ(b.closure(0).view.eta, 1.0f / 1.45f);
  EXPECT_FLOAT_EQ(std::get<MicrofacetReflectionLobe>(b.closure(0).lobe).fresnel.ior, 1.0f / 1.45f);
  EXPECT_FLOAT_EQ(std::get<MicrofacetDielectricLobe>(b.closure(1).lobe).eta, 1.0f / 1.45f);
  // The Glass BSDF's GGX: the same split, one roughness, no Fresnel colour; the
  // Refraction BSDF: the refraction closure alone, without Fresnel.
  ClosureDesc g;
  g.type = ClosureType::Glass;
  g.roughness = 0.4f;
  g.ior = 1.45f;
  b = build_bsdf({g});
  ASSERT_EQ(b.size(), 2);
  EXPECT_EQ(std::get<MicrofacetReflectionLobe>(b.closure(0).lobe).fresnel.mode, Fresnel::Mode::One);
  EXPECT_EQ(b.closure(0).view.kind, ViewWeight::Kind::Fresnel);
  EXPECT_EQ(b.closure(1).view.kind, ViewWeight::Kind::OneMinusFresnel);
  g.type = ClosureType::Refraction;
  b = build_bsdf({g});
  ASSERT_EQ(b.size(), 1);
  EXPECT_FALSE(std::get<MicrofacetDielectricLobe>(b.closure(0).lobe).fresnel);
  EXPECT_EQ(b.closure(0).view.kind, ViewWeight::Kind::None);
}

TEST(Bsdf, MultiscatterGgxGlassIsTheWalkWhereCyclesUsesIt) {
  // Glass BSDF, Multiscatter GGX: the walk, its colour on later bounces, no Fresnel colours.
  ClosureDesc glass;
  glass.type = ClosureType::Glass;
  glass.distribution = Distribution::MultiscatterGGX;
  glass.roughness = 0.5f;
  glass.ior = 1.45f;
  glass.color = {0.9f, 0.8f, 0.7f};
  Bsdf b = build_bsdf({glass});
  ASSERT_EQ(b.size(), 1);
  const auto* walk = std::get_if<MultiscatterGgxGlassLobe>(&b.closure(0).lobe);
  ASSERT_NE(walk, nullptr);
  EXPECT_FLOAT_EQ(walk->alpha, 0.25f);
  EXPECT_FLOAT_EQ(walk->eta, 1.45f);
  EXPECT_FALSE(walk->colours.fresnel);
  EXPECT_FLOAT_EQ(walk->colours.color.y, 0.8f);
  EXPECT_TRUE(b.closure(0).dielectric && b.has_stochastic_lobes() && b.has_transmission_lobes());
  b.set_exiting(true);
  EXPECT_FLOAT_EQ(std::get<MultiscatterGgxGlassLobe>(b.closure(0).lobe).eta, 1.0f / 1.45f);
  // Principled transmission under Multiscatter GGX: the walk with Roughness (not
  // Transmission Roughness), the Principled Fresnel towards cspec0, base colour on refractions.
  ClosureDesc p;
  p.type = ClosureType::Principled;
  p.distribution = Distribution::MultiscatterGGX;
  p.transmission = 1;
  p.roughness = 0.4f;
  p.transmission_roughness = 0.9f;
  p.specular_tint = 0.5f;
  p.color = {0.5f, 1.0f, 1.0f};
  b = build_bsdf({p});
  ASSERT_EQ(b.size(), 1);
  walk = std::get_if<MultiscatterGgxGlassLobe>(&b.closure(0).lobe);
  ASSERT_NE(walk, nullptr);
  EXPECT_FLOAT_EQ(walk->alpha, 0.16f);
  EXPECT_TRUE(walk->colours.fresnel);
  EXPECT_FLOAT_EQ(walk->colours.color.x, 0.5f);
  EXPECT_FLOAT_EQ(walk->colours.cspec0.x, 0.75f);  // base x tint + (1 - tint)
  EXPECT_EQ(b.closure(0).scale.kind, SampleScale::Kind::ViewFresnel);
  // Up to roughness 0.05 Cycles 3.4 builds single-scattering GGX glass instead.
  p.roughness = 0.05f;
  b = build_bsdf({p});
  for (int i = 0; i < b.size(); ++i) EXPECT_FALSE(std::holds_alternative<MultiscatterGgxGlassLobe>(b.closure(i).lobe));
}

}  // namespace
}  // namespace strata
