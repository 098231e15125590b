// Normal-map math and the reflection clamp (scene/shading.h).
#include "strata/scene/shading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "strata/math/rng.h"

namespace strata {
namespace {

void expect_near(const Vec3& a, const Vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(NormalMap, FlatMapAndStrengthZeroGiveTheSmoothNormal) {
  const Vec3 n{0.1f, 0.2f, 1.3f}, t{1.1f, 0.0f, -0.1f};  // unnormalized, as interpolated
  const Vec3 smooth = normalize(n);
  expect_near(tangent_space_normal(n, t, 1.0f, Rgb(0.5f, 0.5f, 1.0f), 1.0f), smooth, 1e-6f);
  expect_near(tangent_space_normal(n, t, 1.0f, Rgb(0.9f, 0.1f, 0.6f), 0.0f), smooth, 1e-6f);
}

TEST(NormalMap, AxesFollowTangentAndSignedBitangent) {
  const Vec3 n{0, 0, 1}, t{1, 0, 0};
  // (x, y, z) = 2 colour - 1: pure +x tilts to the tangent, pure +y to sign * cross(n, t).
  expect_near(tangent_space_normal(n, t, 1.0f, Rgb(1.0f, 0.5f, 0.5f), 1.0f), Vec3(1, 0, 0), 1e-6f);
  expect_near(tangent_space_normal(n, t, 1.0f, Rgb(0.5f, 1.0f, 0.5f), 1.0f), Vec3(0, 1, 0), 1e-6f);
  // A mirrored UV island (sign -1) flips the bitangent, not the tangent.
  expect_near(tangent_space_normal(n, t, -1.0f, Rgb(0.5f, 1.0f, 0.5f), 1.0f), Vec3(0, -1, 0), 1e-6f);
  expect_near(tangent_space_normal(n, t, -1.0f, Rgb(1.0f, 0.5f, 0.5f), 1.0f), Vec3(1, 0, 0), 1e-6f);
  // Strength scales x, y and moves z towards 1: half strength of a 45-degree tilt.
  const float c = 0.5f + 0.5f * std::sqrt(0.5f);
  const Vec3 half = tangent_space_normal(n, t, 1.0f, Rgb(c, 0.5f, c), 0.5f);
  const float x = 0.5f * std::sqrt(0.5f), z = 1.0f + 0.5f * (std::sqrt(0.5f) - 1.0f);
  expect_near(half, normalize(Vec3(x, 0, z)), 1e-5f);
}

TEST(NormalMap, BitangentUsesUnnormalizedNormalAndTangent) {
  // Scaled n and t change the mix of the axes exactly as Blender's formula does.
  const Vec3 n{0, 0, 2}, t{3, 0, 0};
  const Rgb c(0.75f, 0.75f, 0.75f);  // (0.5, 0.5, 0.5)
  const Vec3 expected = normalize(t * 0.5f + cross(n, t) * 0.5f + n * 0.5f);
  expect_near(tangent_space_normal(n, t, 1.0f, c, 1.0f), expected, 1e-6f);
}

TEST(EnsureValidReflection, ReflectionsStayAboveTheSurface) {
  Pcg32 rng(7, 1);
  const Vec3 ng{0, 0, 1};
  int bent = 0, short_of_threshold = 0;
  for (int i = 0; i < 100000; ++i) {
    // Every other view grazing, 1e-5 to 1e-2 above the surface (silhouettes).
    const float wz = i % 2 ? rng.next_float() + 1e-3f : std::pow(10.0f, -5.0f + 3.0f * rng.next_float());
    const Vec3 wo = normalize(Vec3(2 * rng.next_float() - 1, 2 * rng.next_float() - 1, wz));
    Vec3 n = normalize(Vec3(2 * rng.next_float() - 1, 2 * rng.next_float() - 1, 2 * rng.next_float() - 0.3f));
    if (!(length(n) > 0.5f)) continue;
    const Vec3 r0 = n * (2 * dot(n, wo)) - wo;
    const float threshold = std::min(0.9f * dot(ng, wo), 0.01f);
    const Vec3 m = ensure_valid_reflection(ng, wo, n);
    ASSERT_NEAR(length(m), 1.0f, 1e-4f);
    const Vec3 r = m * (2 * dot(m, wo)) - wo;
    // Never below the surface; Cycles' closed form aims at `threshold` and lands
    // within float error of it or, for a few configurations, a little short of it.
    ASSERT_GT(dot(r, ng), 0.0f) << "n " << n.x << " " << n.y << " " << n.z;
    if (dot(r, ng) < threshold - 1e-3f) ++short_of_threshold;
    if (dot(r0, ng) >= threshold) {
      ASSERT_EQ(m.x, n.x);  // valid normals are untouched
      ASSERT_EQ(m.z, n.z);
    } else {
      ++bent;
    }
  }
  EXPECT_GT(bent, 1000);  // the test exercised the bending branch
  EXPECT_LT(short_of_threshold, bent / 20) << short_of_threshold << " of " << bent;
  std::printf("ensure_valid_reflection: %d of 100000 bent, %d short of the threshold (still above)\n", bent,
              short_of_threshold);
}

TEST(BumpShadowing, CyclesTerm) {
  const Vec3 ng{0, 0, 1};
  // Mapped normal equal to ng: no shadowing at any light direction above.
  EXPECT_EQ(bump_shadowing_term(ng, ng, normalize(Vec3(1, 0, 0.2f))), 1.0f);
  // A normal tilted towards a grazing light: g = (ng.wi) / ((n.wi)(ng.n)) < 1 darkens it.
  const Vec3 n = normalize(Vec3(0.5f, 0, 1)), wi = normalize(Vec3(1, 0, 0.1f));
  const float g = dot(ng, wi) / (dot(n, wi) * dot(ng, n));
  ASSERT_LT(g, 1.0f);
  EXPECT_NEAR(bump_shadowing_term(ng, n, wi), -g * g * g + g * g + g, 1e-6f);
  EXPECT_LT(bump_shadowing_term(ng, n, wi), 1.0f);
  // Tilted away from a light that still lights it: the unshadowed side, 1.
  EXPECT_EQ(bump_shadowing_term(ng, normalize(Vec3(-0.1f, 0, 1)), normalize(Vec3(1, 0, 0.5f))), 1.0f);
  // Light behind the mapped normal: 0 (the lobe is black there anyway).
  EXPECT_EQ(bump_shadowing_term(ng, normalize(Vec3(-0.5f, 0, 1)), wi), 0.0f);
}

}  // namespace
}  // namespace strata
