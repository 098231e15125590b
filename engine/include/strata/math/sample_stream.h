// The random numbers of one camera sample, as 1D and 2D draws: Owen-scrambled Sobol
// (the default) or independent PCG32 numbers (the baseline the bench compares with).
// Either way a pure function of (pixel, sample index, seed).
//
// A pixel's samples are one Sobol sequence (sample i is point i). Two independently
// scrambled half sequences would make the film's half images independent, but each
// half is a coarser net, and their mean has more error at equal samples than the one
// sequence; the film estimates the error from the sequence's prefixes instead
// (film/film.h).
#pragma once

#include "strata/math/path_dimensions.h"
#include "strata/math/rng.h"
#include "strata/math/sampler_type.h"
#include "strata/math/sobol.h"

namespace strata {

class SampleStream {
 public:
  SampleStream(SamplerType type, std::uint32_t px, std::uint32_t py, std::uint32_t sample, std::uint32_t seed)
      : sobol_(type == SamplerType::Sobol),
        ld_(px, py, sample, seed),
        // Seeding PCG costs two splitmix rounds and two steps per camera sample: only
        // for the independent sampler.
        rng_(sobol_ ? Pcg32(0, 0) : Pcg32::for_sample(px, py, sample, seed)) {}

  Point2 next_2d() { return sobol_ ? ld_.next_2d() : Point2{rng_.next_float(), rng_.next_float()}; }
  float next_1d() { return sobol_ ? ld_.next_1d() : rng_.next_float(); }
  /// Passes over the next pair without computing it (a draw the sample does not need,
  /// such as the lens of a pinhole camera), so later pairs keep their dimensions.
  void skip_2d() {
    if (sobol_)
      ld_.skip_2d();
    else
      rng_.next_u32(), rng_.next_u32();
  }

  /// The 2D dimension pair `slot` of path vertex `bounce` (path_dimensions.h): a fixed
  /// pair per (bounce, purpose), whichever draws the path skipped before it, so each
  /// purpose at each depth stays stratified over the pixel's samples.
  Point2 at(std::uint32_t bounce, PathSlot slot) {
    if (!sobol_) return next_2d();  // independent numbers: any order is as good
    return ld_.pair(kCameraPairs + bounce * kSlotsPerBounce + std::uint32_t(slot));
  }
  /// at(bounce, slot) and, as z, a third dimension drawn with it: with Sobol points
  /// the three are jointly stratified (SobolSampler::triple).
  Point3 at_3d(std::uint32_t bounce, PathSlot slot) {
    if (!sobol_) {
      const Point2 p = next_2d();
      return {p.x, p.y, rng_.next_float()};
    }
    return ld_.triple(kCameraPairs + bounce * kSlotsPerBounce + std::uint32_t(slot));
  }
  /// at(bounce, slot).x alone, without computing y.
  float at_1d(std::uint32_t bounce, PathSlot slot) {
    if (!sobol_) return next_2d().x;
    return ld_.first(kCameraPairs + bounce * kSlotsPerBounce + std::uint32_t(slot));
  }

 private:
  bool sobol_;
  SobolSampler ld_;
  Pcg32 rng_;
};

}  // namespace strata
