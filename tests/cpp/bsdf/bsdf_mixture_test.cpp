// Lobe mixtures (bsdf/bsdf.h): sampling by sample weight with the whole mixture's
// pdf, the value a sample carries, the single-Lambert shortcut, defensive sampling,
// and a Bsdf shared by threads. The mixtures are built from closures as a material's
// are (scene/closure_builder.h).
#include "strata/bsdf/bsdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <atomic>
#include <thread>

#include "strata/math/frame.h"
#include "strata/math/rng.h"
#include "strata/scene/closure_builder.h"
#include "support/chi2.h"
#include "support/lobe_checks.h"

namespace strata {
namespace {

using namespace test;

// The renderer's threads share each material's prebuilt Bsdf: its eval, pdf and sample
// must not depend on what other threads asked it. Two threads alternate between
// viewers on one Principled Bsdf (five closures, viewer-dependent sample weights) and
// must get the single-threaded pdfs bit for bit, which a per-viewer cache of the
// closures' weights kept in the Bsdf would break.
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

}  // namespace
}  // namespace strata
