// Tabulated inverse CDF of the pixel filter (see film/pixel_filter.h).
#include "strata/film/pixel_filter.h"

#include <algorithm>
#include <cmath>

#include "strata/core/error.h"

namespace strata {

float filter_profile(FilterType type, float width, float x) {
  switch (type) {
    case FilterType::Box:
      return 1.0f;
    case FilterType::Gaussian: {
      // Cycles: the Gaussian spans +-3 sigma over the width.
      const float v = x * 6.0f / width;
      return std::exp(-2.0f * v * v);
    }
    case FilterType::BlackmanHarris: {
      const float v = 2.0f * kPi * (x / width + 0.5f);
      return std::max(0.0f, 0.35875f - 0.48829f * std::cos(v) + 0.14128f * std::cos(2 * v) -
                                0.01168f * std::cos(3 * v));
    }
  }
  return 1.0f;
}

float filter_support(FilterType type, float width) {
  // Cycles widens the table beyond the user's width: x2 for Blackman-Harris, x3 for
  // Gaussian (scene/film.cpp filter_table), so "1.5 px" spans 3 px of samples.
  switch (type) {
    case FilterType::BlackmanHarris:
      return 2.0f * width;
    case FilterType::Gaussian:
      return 3.0f * width;
    case FilterType::Box:
      return width;
  }
  return width;
}

PixelFilter::PixelFilter(FilterType type, float width) : type_(type), width_(filter_support(type, width)) {
  if (!(width > 0) || !std::isfinite(width)) throw Error("render settings: the pixel filter width must be > 0");
  width = width_;
  cdf_.resize(kBins + 1);
  double sum = 0;
  cdf_[0] = 0;
  std::vector<double> acc(kBins + 1, 0.0);
  for (int i = 0; i < kBins; ++i) {
    const float x = (float(i) + 0.5f) / float(kBins) * width - 0.5f * width;
    sum += double(filter_profile(type, width, x));
    acc[i + 1] = sum;
  }
  for (int i = 0; i <= kBins; ++i) cdf_[i] = float(acc[i] / sum);
  cdf_[kBins] = 1.0f;
  bin_width_ = width_ / float(kBins);
  inv_mass_.resize(kBins);
  for (int i = 0; i < kBins; ++i) inv_mass_[i] = cdf_[i + 1] > cdf_[i] ? 1.0f / (cdf_[i + 1] - cdf_[i]) : 0.0f;
  guide_.resize(kCells + 1);
  int bin = 0;
  for (int j = 0; j <= kCells; ++j) {
    const float u = float(j) / float(kCells);
    while (bin < kBins - 1 && cdf_[bin + 1] <= u) ++bin;
    guide_[j] = std::uint16_t(bin);
  }
}

int PixelFilter::search(float u, int lo, int hi) const {
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (cdf_[mid] <= u)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

float PixelFilter::pdf_1d(float x) const {
  const float s = x / width_ + 0.5f;
  if (s < 0 || s >= 1) return 0.0f;
  const int bin = std::min(kBins - 1, int(s * float(kBins)));
  return (cdf_[bin + 1] - cdf_[bin]) * float(kBins) / width_;
}

}  // namespace strata
