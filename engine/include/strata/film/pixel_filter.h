// Pixel filter by importance sampling (as Cycles does): each camera sample is offset
// from the pixel centre with density proportional to the separable filter f(x) f(y)
// and counts with weight 1 in its own pixel only, so pixels stay independent and a
// render region matches the same pixels of a full render exactly.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "strata/film/filter_type.h"
#include "strata/math/sampling.h"

namespace strata {

/// The 1D filter profile on [-support/2, support/2], as Cycles defines it.
float filter_profile(FilterType type, float support, float x);
/// The support of a filter of the user's `width`, as Cycles builds its filter table.
float filter_support(FilterType type, float width);

class PixelFilter {
 public:
  PixelFilter(FilterType type, float width);
  /// Offset from the pixel centre, in pixels, for random numbers (u1, u2).
  Point2 sample(float u1, float u2) const { return {sample_1d(u1), sample_1d(u2)}; }
  /// Density of a 1D offset produced by sample_1d (integrates to 1 over the support).
  float pdf_1d(float x) const;
  float sample_1d(float u) const {
    // The bin b with cdf_[b] <= u < cdf_[b + 1] (the last such b where bins are empty),
    // then linear inside it. The bin is monotone in u, so it lies between the guide's
    // picks at the ends of u's cell; a binary search only where a cell spans several
    // bins (the filter's faint tails). Inline, and a multiply by the bin's stored
    // reciprocal instead of a divide: the camera's two draws overlap.
    const int j = std::clamp(int(u * float(kCells)), 0, kCells - 1);
    int lo = guide_[j];
    const int hi = guide_[j + 1];  // cdf_[lo] <= u
    if (hi - lo <= 1)
      lo += int(hi > lo && cdf_[hi] <= u);
    else
      lo = search(u, lo, hi);
    return (float(lo) + (u - cdf_[lo]) * inv_mass_[lo]) * bin_width_ - 0.5f * width_;
  }
  float support() const { return width_; }  ///< in pixels

 private:
  static constexpr int kBins = 1024;
  /// Guide cells: u in [j / kCells, (j + 1) / kCells) picks a bin between guide_[j] and
  /// guide_[j + 1]. Finer than the bins, so that where most samples land a cell spans
  /// one or two bins and the pick is a compare, not a search (a power of two: u * kCells
  /// is exact).
  static constexpr int kCells = 4096;
  FilterType type_;
  float width_;  ///< the support
  /// The bin in [lo, hi] holding u, by binary search.
  int search(float u, int lo, int hi) const;
  float bin_width_;         ///< width_ / kBins
  std::vector<float> cdf_;  ///< kBins + 1 entries, piecewise-constant density per bin
  /// 1 / (cdf_[b + 1] - cdf_[b]), and 0 for empty bins (sampled at their start).
  std::vector<float> inv_mass_;
  /// kCells + 1 entries: the bin sample_1d picks at u = j / kCells.
  std::vector<std::uint16_t> guide_;
};

}  // namespace strata
