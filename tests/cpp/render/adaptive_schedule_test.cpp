// Adaptive sampling decides as Cycles 3.4 does (render/adaptive_schedule.h), so a
// noise threshold gives the same stopping point in both engines.
#include "strata/render/adaptive_schedule.h"

#include <gtest/gtest.h>

#include <bit>

namespace strata {
namespace {

TEST(AdaptiveSchedule, AutomaticMinSamplesAreCycles) {
  // Cycles' own table: threshold 0.1 -> 32, 0.01 -> 64 min samples.
  EXPECT_EQ(AdaptiveSchedule(0.1f, 0, 1024).min_samples, 32u);
  EXPECT_EQ(AdaptiveSchedule(0.01f, 0, 1024).min_samples, 64u);
  EXPECT_EQ(AdaptiveSchedule(0.03f, 0, 1024).min_samples, 46u);
  EXPECT_EQ(AdaptiveSchedule(0.01f, 100, 1024).min_samples, 100u);
  EXPECT_EQ(AdaptiveSchedule(0.01f, 1, 1024).min_samples, 4u);
}

TEST(AdaptiveSchedule, ThresholdZeroIsAutomaticAndTheLimitIsFiveTimesIt) {
  EXPECT_FLOAT_EQ(AdaptiveSchedule(0.0f, 0, 256).threshold, 1.0f / 256);
  EXPECT_FLOAT_EQ(AdaptiveSchedule(0.0f, 0, 4096).threshold, 0.001f);
  EXPECT_FLOAT_EQ(AdaptiveSchedule(0.02f, 0, 256).error_limit(), 0.1f);
}

TEST(AdaptiveSchedule, ChecksEvery16SamplesOnceTheLastIndexIsAboveMinSamples) {
  const AdaptiveSchedule s(0.1f, 0, 1024);  // min samples 32: Cycles filters after sample index 47 first
  EXPECT_FALSE(s.check_after(16));
  EXPECT_FALSE(s.check_after(32));
  EXPECT_FALSE(s.check_after(40));
  EXPECT_TRUE(s.check_after(48));
  EXPECT_FALSE(s.check_after(50));
  EXPECT_TRUE(s.check_after(64));
}

TEST(AdaptiveSchedule, EveryCheckpointEndsARound) {
  const AdaptiveSchedule s(0.03f, 0, 1000);
  std::uint32_t done = 0, checks = 0;
  for (std::uint32_t next; done < 1000; done = next) {
    next = AdaptiveSchedule::round_end(done, 1000);
    ASSERT_GT(next, done);
    ASSERT_LE(next - done, AdaptiveSchedule::kStep);
    for (std::uint32_t k = done + 1; k < next; ++k) {
      ASSERT_FALSE(s.check_after(k)) << "checkpoint " << k << " inside a round";
      // The film's prefix sums are taken at round ends (film/film.h).
      ASSERT_FALSE(std::has_single_bit(k)) << "power of two " << k << " inside a round";
    }
    checks += s.check_after(next);
  }
  EXPECT_EQ(done, 1000u);
  EXPECT_EQ(checks, (992u - 48u) / 16u + 1u);  // 48, 64, ..., 992
  EXPECT_EQ(AdaptiveSchedule::round_end(0, 1000), 1u);
  EXPECT_EQ(AdaptiveSchedule::round_end(8, 1000), 16u);
  EXPECT_EQ(AdaptiveSchedule::round_end(16, 1000), 32u);
}

}  // namespace
}  // namespace strata
