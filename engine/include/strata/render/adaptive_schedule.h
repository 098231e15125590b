// When adaptive sampling checks pixels and what it compares with, as Cycles 3.4
// (Integrator::get_adaptive_sampling, AdaptiveSampling::need_filter) decides, so a
// threshold means the same noise level in both engines:
// - threshold 0 is automatic: max(0.001, 1 / samples);
// - min samples 0 is automatic: max(4, ceil(16 / threshold^0.3)), i.e. 32 at 0.1,
//   64 at 0.01; otherwise at least 4;
// - the per-pixel error |mean - half mean| / (1e-4 + sqrt(mean)) is compared with
//   5x the threshold (Cycles' "arbitrary factor" that keeps old thresholds' meaning);
// - pixels are checked after every 16 samples, once the last sample's index is
//   above min samples.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace strata {

struct AdaptiveSchedule {
  static constexpr std::uint32_t kStep = 16;

  float threshold = 0;           ///< the user's, or the automatic one
  std::uint32_t min_samples = 4;

  AdaptiveSchedule(float user_threshold, std::uint32_t user_min_samples, std::uint32_t samples) {
    threshold = user_threshold > 0 ? user_threshold : std::max(0.001f, 1.0f / float(std::max(samples, 1u)));
    min_samples = user_min_samples > 0
                      ? std::max(4u, user_min_samples)
                      : std::max(4u, std::uint32_t(std::ceil(16.0f / std::pow(threshold, 0.3f))));
  }

  /// What the per-pixel error is compared with.
  float error_limit() const { return 5.0f * threshold; }

  /// After `done` samples per pixel: is this a checkpoint?
  bool check_after(std::uint32_t done) const { return done % kStep == 0 && done - 1 > min_samples; }

  /// Progressive rounds end at 1, 2, 4, 8, 16 samples and then at every multiple of
  /// kStep, so every checkpoint and every power of two ends a round (the film keeps
  /// sums of power-of-two prefixes, film/film.h).
  static std::uint32_t round_end(std::uint32_t done, std::uint32_t samples) {
    const std::uint32_t next = done < kStep ? std::max(1u, 2 * done) : (done / kStep + 1) * kStep;
    return std::min(samples, next);
  }
};

}  // namespace strata
