// Rays Embree must never see: Debian's Embree is built with assertions, and a ray with
// a non-finite or huge origin or direction aborts the process from a render thread.
// EmbreeScene answers such rays itself (no hit, not occluded); transforms that would
// turn a valid ray invalid in an instance's space are refused as instances.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "strata/accel/embree_scene.h"

namespace strata {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Affine scaling(float sx, float sy, float sz) {
  Affine a;
  a.m = {sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, sz, 0};
  return a;
}

class RayValidity : public ::testing::TestWithParam<TriangleTest> {};

TEST_P(RayValidity, InvalidRaysHitNothingInsteadOfReachingEmbree) {
  const std::array<Vec3, 4> positions{Vec3{-1, -1, 0}, Vec3{1, -1, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 0}};
  const std::array<std::uint32_t, 3> triangle{0, 1, 2};
  EmbreeScene scene(1, GetParam());
  scene.add_mesh({positions.data(), 3, &triangle, 1});
  scene.add_instance(0, scaling(1, 1, 1));
  scene.add_world_mesh({positions.data(), 3, &triangle, 1});
  scene.commit();
  scene.set_ray_reach(100.0f);

  const Ray good{{0, 0, 5}, {0, 0, -1}, 0, kInf};
  Hit hit;
  ASSERT_TRUE(scene.intersect(good, hit));
  ASSERT_TRUE(scene.occluded(good));
  const std::vector<Ray> bad{
      {{kNaN, 0, 5}, {0, 0, -1}, 0, kInf},      {{0, 0, kInf}, {0, 0, -1}, 0, kInf},
      {{0, 0, 5}, {0, kNaN, -1}, 0, kInf},      {{0, 0, 5}, {0, 0, -kInf}, 0, kInf},
      {{0, 0, 5}, {0, 0, -1e30f}, 0, kInf},     {{0, 0, 5}, {0, 0, -1}, kNaN, kInf},
      {{0, 0, 5}, {0, 0, -1}, 0, kNaN},         {{1e30f, 0, 5}, {-1, 0, 0}, 0, kInf},
      {{0, 0, 5}, {0, 0, -1}, -1.0f, kInf},     // a negative start (Embree asserts tnear >= 0)
      {{0, 0, 101}, {0, 0, -1}, 0, kInf},  // beyond the scene's reach
  };
  for (const Ray& r : bad) {
    EXPECT_FALSE(scene.intersect(r, hit));
    EXPECT_FALSE(scene.occluded(r));
  }
}

INSTANTIATE_TEST_SUITE_P(BothTriangleTests, RayValidity,
                         ::testing::Values(TriangleTest::Watertight, TriangleTest::Embree));

TEST(RayValidity, SingularAndNearlySingularTransformsAreNotInstanced) {
  EXPECT_TRUE(EmbreeScene::can_instance(scaling(1, 1, 1), 1e3f));
  EXPECT_TRUE(EmbreeScene::can_instance(scaling(1e-3f, 1e-3f, 1e-3f), 1e3f));  // millimetre parts
  EXPECT_TRUE(EmbreeScene::can_instance(scaling(-2, 1, 1), 1e3f));           // mirrored
  EXPECT_FALSE(EmbreeScene::can_instance(scaling(1, 1, 0), 1e3f));
  EXPECT_FALSE(EmbreeScene::can_instance(scaling(0, 0, 0), 1e3f));
  EXPECT_FALSE(EmbreeScene::can_instance(scaling(1e-30f, 1e-30f, 1e-30f), 1e3f));
  EXPECT_FALSE(EmbreeScene::can_instance(scaling(1e-12f, 1e-12f, 1e-12f), 1e3f));
  Affine rank_one;
  rank_one.m = {1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 0};
  EXPECT_FALSE(EmbreeScene::can_instance(rank_one, 1e3f));
  // A well-conditioned small scale is fine near the camera but not for rays 1e16 away.
  EXPECT_FALSE(EmbreeScene::can_instance(scaling(1e-3f, 1e-3f, 1e-3f), 1e16f));
}

}  // namespace
}  // namespace strata
