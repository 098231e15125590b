// The low-discrepancy sampler: every 2D pair a path uses is a (0, m, 2)-net over each
// aligned power-of-two block of a pixel's samples (each elementary interval holds
// exactly one point), far more even than independent random points, and a pure
// function of (pixel, sample, seed).
#include "strata/math/sobol.h"

#include <gtest/gtest.h>

#include <vector>

#include "strata/math/sample_stream.h"

namespace strata {
namespace {

std::vector<Point2> pair_points(SamplerType type, int pair, int first, int step, int count) {
  std::vector<Point2> pts;
  for (int i = 0; i < count; ++i) {
    SampleStream s(type, 17, 42, std::uint32_t(first + i * step), 3);
    Point2 p{};
    for (int k = 0; k <= pair; ++k) p = s.next_2d();
    pts.push_back(p);
  }
  return pts;
}

/// The largest count in any elementary interval of area 1/n (shapes 2^a x 2^b).
int worst_elementary_interval(const std::vector<Point2>& pts, int log2n) {
  int worst = 0;
  for (int a = 0; a <= log2n; ++a) {
    const int nx = 1 << a, ny = 1 << (log2n - a);
    std::vector<int> cells(std::size_t(nx) * ny, 0);
    for (const Point2& p : pts) worst = std::max(worst, ++cells[std::size_t(int(p.y * ny)) * nx + int(p.x * nx)]);
  }
  return worst;
}

TEST(Sobol, EveryPairIsANetOverEachPowerOfTwoBlock) {
  for (int pair = 0; pair < 12; ++pair) {
    // The first 256 samples: a (0, 8, 2)-net, one point per elementary interval.
    EXPECT_EQ(worst_elementary_interval(pair_points(SamplerType::Sobol, pair, 0, 1, 256), 8), 1) << "pair " << pair;
    // And the next 256 (the film's error estimate compares such blocks, film/film.h).
    EXPECT_EQ(worst_elementary_interval(pair_points(SamplerType::Sobol, pair, 256, 1, 256), 8), 1) << "pair " << pair;
    // Any power-of-two prefix is a net too (progressive rendering stays stratified).
    EXPECT_EQ(worst_elementary_interval(pair_points(SamplerType::Sobol, pair, 0, 1, 64), 6), 1) << "pair " << pair;
  }
  // Independent points crowd: some interval of area 1/256 holds several.
  EXPECT_GE(worst_elementary_interval(pair_points(SamplerType::Independent, 0, 0, 1, 256), 8), 4);
}

/// `dimension` against the XOR of the direction numbers v over each index's set bits,
/// for the first 4096 indices and random ones.
template <typename Dimension>
void expect_direction_numbers(const std::uint32_t (&v)[32], Dimension dimension) {
  Pcg32 rng(1, 2);
  for (int k = 0; k < 100000; ++k) {
    const std::uint32_t index = k < 4096 ? std::uint32_t(k) : rng.next_u32();
    std::uint32_t r = 0;
    for (int i = 0; i < 32; ++i)
      if (index >> i & 1u) r ^= v[i];
    ASSERT_EQ(dimension(index), r) << index;
  }
}

TEST(Sobol, FastSecondDimensionMatchesTheDirectionNumbers) {
  // Reference: XOR of Sobol's direction numbers v_0 = 2^31, v_i = v_{i-1} ^ (v_{i-1} >> 1).
  std::uint32_t v[32];
  v[0] = 1u << 31;
  for (int i = 1; i < 32; ++i) v[i] = v[i - 1] ^ (v[i - 1] >> 1);
  expect_direction_numbers(
      v, [](std::uint32_t i) { return sobol_detail::reverse_bits(sobol_detail::sobol_dim1_reversed(i)); });
}

TEST(Sobol, ThirdDimensionMatchesJoeKuosDirectionNumbers) {
  // Reference: x^2 + x + 1 with m = 1, 3, m_k = 2 m_(k-1) ^ 4 m_(k-2) ^ m_(k-2), XORed
  // bit by bit; its first points in index order are 0, 1/2, 3/4, 1/4, 3/8 (Gray-code
  // order: the textbook table's 0, 1/2, 1/4, 3/4, 5/8).
  std::uint32_t m[33] = {0, 1, 3}, v[32];
  for (int k = 3; k <= 32; ++k) m[k] = (m[k - 1] << 1) ^ (m[k - 2] << 2) ^ m[k - 2];
  for (int k = 0; k < 32; ++k) v[k] = m[k + 1] << (31 - k);
  EXPECT_EQ(sobol_detail::sobol_dim2(4), 3u << 29);
  expect_direction_numbers(v, [](std::uint32_t i) { return sobol_detail::sobol_dim2(i); });
}

TEST(Sobol, TriplesAreJointlyStratified) {
  // A triple's first 2^m points form a (1, m, 3)-net: every elementary box of
  // volume 2^(1 - m) holds exactly 2 of them. So those a lobe picks by z (z below its
  // probability) keep x and y stratified.
  for (int slot : {0, 4, 9}) {
    for (int log2n : {6, 8}) {
      const int n = 1 << log2n;
      std::vector<Point3> pts;
      for (int i = 0; i < n; ++i)
        pts.push_back(SampleStream(SamplerType::Sobol, 5, 9, std::uint32_t(i), 7)
                          .at_3d(std::uint32_t(slot), PathSlot::BsdfDirection));
      int worst = 0, least = n;
      for (int a = 0; a < log2n; ++a)
        for (int b = 0; a + b < log2n; ++b) {
          const int c = log2n - 1 - a - b, nx = 1 << a, ny = 1 << b, nz = 1 << c;
          std::vector<int> cells(std::size_t(nx) * ny * nz, 0);
          for (const Point3& p : pts) ++cells[(std::size_t(int(p.z * nz)) * ny + int(p.y * ny)) * nx + int(p.x * nx)];
          for (int k : cells) worst = std::max(worst, k), least = std::min(least, k);
        }
      EXPECT_EQ(worst, 2) << "slot " << slot << " 2^" << log2n;
      EXPECT_EQ(least, 2) << "slot " << slot << " 2^" << log2n;
    }
  }
}

TEST(Sobol, PairsAreDecorrelated) {
  // Two pairs of the same sample must not repeat each other's points.
  const auto a = pair_points(SamplerType::Sobol, 2, 0, 1, 512), b = pair_points(SamplerType::Sobol, 3, 0, 1, 512);
  double cov = 0, ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i].x / a.size();
    mb += b[i].x / b.size();
  }
  for (std::size_t i = 0; i < a.size(); ++i) cov += (a[i].x - ma) * (b[i].x - mb) / a.size();
  EXPECT_LT(std::abs(cov / (1.0 / 12.0)), 0.15);
}

TEST(Sobol, DeterministicAndInRange) {
  for (std::uint32_t s = 0; s < 1000; ++s) {
    SampleStream a(SamplerType::Sobol, 5, 6, s, 7), b(SamplerType::Sobol, 5, 6, s, 7);
    for (int k = 0; k < 40; ++k) {
      const Point2 p = a.next_2d(), q = b.next_2d();
      ASSERT_EQ(p.x, q.x);
      ASSERT_EQ(p.y, q.y);
      ASSERT_GE(p.x, 0.0f);
      ASSERT_LT(p.x, 1.0f);
      ASSERT_GE(p.y, 0.0f);
      ASSERT_LT(p.y, 1.0f);
    }
  }
  // The one-number draw is the pair's first number, bit for bit, for both samplers.
  for (const SamplerType type : {SamplerType::Sobol, SamplerType::Independent})
    for (std::uint32_t s = 0; s < 256; ++s)
      for (std::uint32_t bounce = 0; bounce < 6; ++bounce)
        for (const PathSlot slot : {PathSlot::LightSelect, PathSlot::Roulette, PathSlot::LobeChoice}) {
          SampleStream a(type, 3, 9, s, 11), b(type, 3, 9, s, 11);
          ASSERT_EQ(a.at_1d(bounce, slot), b.at(bounce, slot).x);
          ASSERT_EQ(a.at(bounce, slot).x, b.at(bounce, slot).x);  // and the streams stay in step
        }
  // Another pixel or seed gives another scramble.
  SampleStream a(SamplerType::Sobol, 5, 6, 0, 7), b(SamplerType::Sobol, 6, 6, 0, 7), c(SamplerType::Sobol, 5, 6, 0, 8);
  const Point2 pa = a.next_2d(), pb = b.next_2d(), pc = c.next_2d();
  EXPECT_NE(pa.x, pb.x);
  EXPECT_NE(pa.x, pc.x);
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

// Each (bounce, purpose) has its own pair, whatever the path drew before: a vertex
// that skips its light sample (a mirror) must not shift the BSDF draws of later
// vertices, or each purpose gets a different pair from sample to sample and loses
// its stratification over the pixel's samples.
TEST(Sobol, PathSlotsAreFixedPerBounceAndPurpose) {
  std::vector<Point2> skipping, drawing;
  for (std::uint32_t i = 0; i < 256; ++i) {
    SampleStream a(SamplerType::Sobol, 5, 9, i, 1), b(SamplerType::Sobol, 5, 9, i, 1);
    a.next_2d();
    a.next_2d();  // the camera's pairs
    b.next_2d();
    b.next_2d();
    // Sample i's path drew a light sample at vertex 0 in `b` only, and in `a` only
    // every other sample (mirror and diffuse hits mixed).
    if (i % 2) a.at(0, PathSlot::LightPosition);
    b.at(0, PathSlot::LightSelect);
    b.at(0, PathSlot::LightPosition);
    skipping.push_back(a.at(1, PathSlot::BsdfDirection));
    drawing.push_back(b.at(1, PathSlot::BsdfDirection));
    EXPECT_EQ(skipping.back().x, drawing.back().x);
    EXPECT_EQ(skipping.back().y, drawing.back().y);
  }
  EXPECT_EQ(worst_elementary_interval(skipping, 8), 1);  // still a (0, 8, 2)-net
  // Distinct (bounce, slot) give distinct pairs.
  SampleStream s(SamplerType::Sobol, 5, 9, 0, 1);
  const Point2 p = s.at(2, PathSlot::LobeChoice), q = s.at(2, PathSlot::BsdfDirection),
               r = s.at(3, PathSlot::LobeChoice);
  EXPECT_NE(p.x, q.x);
  EXPECT_NE(p.x, r.x);
}

}  // namespace
}  // namespace strata
