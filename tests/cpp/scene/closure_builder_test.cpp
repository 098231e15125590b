// Blender's BSDF nodes to lobes (scene/closure_builder.h): each node and each layer
// of the Principled BSDF becomes the closures Cycles 3.4 sets up, with its
// roughness mapping, split glass, Fresnel colours, Color-pass weights and random walks.
#include "strata/scene/closure_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "strata/math/rng.h"
#include "support/lobe_checks.h"

namespace strata {
namespace {

using namespace test;

TEST(ClosureBuilder, AnisotropyMapsToAlphaAsCycles) {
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

TEST(ClosureBuilder, MetallicPrincipledIsGlossyOnlyAndTransmissionIsGlass) {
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

TEST(ClosureBuilder, ColorPassesWeighTheClearcoatAsCycles) {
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
TEST(ClosureBuilder, RoughGlassIsCyclesSplitOfReflectionAndRefraction) {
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

TEST(ClosureBuilder, MultiscatterGgxGlassIsTheWalkWhereCyclesUsesIt) {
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
