// 32-bit unit vectors: error over 10^7 random directions, special cases, and the
// lecture's spheremap code side by side (docs/accuracy.md's table comes from this test's
// output: ctest -R PackedNormal -V).
#include "strata/math/packed_normal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "strata/math/rng.h"

namespace strata {
namespace {

/// The lecture's spheremap transform (Lambert azimuthal), 2 x 16-bit unorm.
std::uint32_t spheremap_pack(const Vec3& n) {
  const float f = std::sqrt(8.0f * n.z + 8.0f);  // 0 at n.z = -1: the division below fails
  const float ex = n.x / f + 0.5f, ey = n.y / f + 0.5f;
  const auto q = [](float v) { return std::uint32_t(std::clamp(v, 0.0f, 1.0f) * 65535.0f + 0.5f); };
  return q(ex) | (q(ey) << 16);
}
Vec3 spheremap_unpack(std::uint32_t c) {
  const float ex = float(c & 0xffffu) / 65535.0f, ey = float(c >> 16) / 65535.0f;
  const float fx = ex * 4 - 2, fy = ey * 4 - 2;
  const float f = fx * fx + fy * fy;
  const float g = std::sqrt(std::max(0.0f, 1 - f / 4));
  return {fx * g, fy * g, 1 - f / 2};
}

/// Plain octahedral with rounding (no search), 2 x 16-bit snorm.
std::uint32_t octahedral_round_pack(const Vec3& n) {
  const float l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
  float x = n.x / l1, y = n.y / l1;
  if (n.z < 0) {
    const float ox = x;
    x = (1 - std::abs(y)) * (ox < 0 ? -1.0f : 1.0f);
    y = (1 - std::abs(ox)) * (y < 0 ? -1.0f : 1.0f);
  }
  return std::uint32_t(std::uint16_t(std::int16_t(std::round(x * 32767)))) |
         (std::uint32_t(std::uint16_t(std::int16_t(std::round(y * 32767)))) << 16);
}

double angle_degrees(const Vec3& a, const Vec3& b) {
  // atan2 of |a x b| and a.b stays accurate for tiny angles, unlike acos.
  const Vec3d ad(a), bd(b);
  return std::atan2(length(cross(ad, bd)), dot(ad, bd)) * 180.0 / M_PI;
}

struct ErrorStats {
  double max = 0, mean = 0;
  int non_finite = 0;
};

template <typename Pack, typename Unpack>
ErrorStats measure(Pack pack, Unpack unpack, int n) {
  Pcg32 rng(2026, 12);
  ErrorStats s;
  for (int i = 0; i < n; ++i) {
    const float z = 1 - 2 * rng.next_float(), phi = 2 * float(M_PI) * rng.next_float();
    const float r = std::sqrt(std::max(0.0f, 1 - z * z));
    const Vec3 v = normalize(Vec3{r * std::cos(phi), r * std::sin(phi), z});
    const Vec3 d = unpack(pack(v));
    if (!is_finite(d)) {
      ++s.non_finite;
      continue;
    }
    const double e = angle_degrees(v, d);
    s.max = std::max(s.max, e);
    s.mean += e / n;
  }
  return s;
}

TEST(PackedNormal, ErrorOverTenMillionDirections) {
  const int n = 10'000'000;
  const ErrorStats ours = measure(pack_unit_vector, unpack_unit_vector, n);
  const ErrorStats rounded = measure(octahedral_round_pack, unpack_unit_vector, n);
  const ErrorStats sphere = measure(spheremap_pack, spheremap_unpack, n);
  std::printf("| code | max error | mean error |\n|---|---|---|\n");
  std::printf("| spheremap (lecture), 2x16 bit | %.5f deg | %.5f deg |\n", sphere.max, sphere.mean);
  std::printf("| octahedral, rounded | %.5f deg | %.5f deg |\n", rounded.max, rounded.mean);
  std::printf("| octahedral, best of 4 codes (Strata) | %.5f deg | %.5f deg |\n", ours.max, ours.mean);
  std::printf("| ideal 32-bit code (limit) | 0.00192 deg | |\n");
  EXPECT_EQ(ours.non_finite, 0);
  EXPECT_LE(ours.max, 0.0025);
  EXPECT_LT(ours.max, rounded.max);
  EXPECT_LT(ours.mean, 0.0015);
}

TEST(PackedNormal, AxesAreExactAndEveryInputIsFinite) {
  for (const Vec3 axis : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}})
    EXPECT_EQ(unpack_unit_vector(pack_unit_vector(axis)), axis) << axis.x << " " << axis.y << " " << axis.z;
  const float denorm = std::numeric_limits<float>::denorm_min();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const Vec3 v : {Vec3{0, 0, 0}, Vec3{denorm, 0, 0}, Vec3{denorm, -denorm, denorm}, Vec3{0, 0, -denorm},
                       Vec3{nan, 0, 1}, Vec3{inf, 0, 0}, Vec3{1e-30f, 1e-30f, -1e-30f}, Vec3{3e38f, 3e38f, 3e38f}}) {
    const Vec3 d = unpack_unit_vector(pack_unit_vector(v));
    ASSERT_TRUE(is_finite(d));
    ASSERT_NEAR(length(d), 1.0f, 1e-6f);
  }
  // A denormal direction keeps its direction.
  EXPECT_EQ(unpack_unit_vector(pack_unit_vector(Vec3{0, 0, -denorm})), (Vec3{0, 0, -1}));
  // The lecture's code divides 0 by 0 at -Z (the reason not to use it): its encoding
  // is NaN there and what comes back is not even a unit vector.
  EXPECT_TRUE(std::isnan(0.0f / std::sqrt(8.0f * -1.0f + 8.0f)));
  EXPECT_GT(std::abs(length(spheremap_unpack(spheremap_pack({0, 0, -1}))) - 1.0f), 0.5f);
}

}  // namespace
}  // namespace strata
