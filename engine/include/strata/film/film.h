// The film: one single-precision accumulator per requested pass and a sample count
// per pixel (as Cycles keeps its render buffers: half the memory of doubles, which a
// 1920 x 1080 frame with Cycles' light passes and the path classes filled with ~1 GB).
// A tile sums a round's samples of a pixel in double, so the film adds one value per
// pixel and round. Tiles accumulate privately and merge in one locked step, so pixels
// can be read while the render runs, and each pixel's sum is formed in the same order
// on any thread count (bit-identical images).
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "strata/film/film_desc.h"

namespace strata {

struct PassSpec {
  std::string name;
  int channels = 4;
  bool first_sample_only = false;  ///< holds sample 0's value: read without averaging
  int divide_by = -1;   ///< read as this pass's sum over that pass's sum (Cycles' light passes)
  bool hidden = false;  ///< an accumulator other passes need, not offered to users
};

/// One tile's samples of one round, before they are merged into the film.
struct TileBuffer {
  int x0 = 0, y0 = 0, width = 0, height = 0;  ///< in region pixels
  std::vector<std::vector<double>> passes;    ///< per pass: width*height*channels
  std::vector<std::uint32_t> counts;          ///< samples per pixel
  /// Adaptive sampling only: Combined RGB of the samples of class 1
  /// (film/sample_classes.h), 3 per pixel.
  std::vector<double> class_one;

  /// Sized for a w x h tile at (x0_, y0_); zeroed unless `every_pixel`: the caller
  /// then writes every value of every pixel (and count) before merging it.
  void reset(int x0_, int y0_, int w, int h, const std::vector<PassSpec>& specs, bool with_classes,
             bool every_pixel = false);
};

class Film {
 public:
  /// `with_classes`: keep the class sums adaptive sampling compares.
  Film(const FilmDesc& desc, std::vector<PassSpec> passes, bool with_classes = false);

  const std::vector<PassSpec>& passes() const { return passes_; }
  int pass_index(const std::string& name) const;  ///< -1 when absent
  int width() const { return width_; }
  int height() const { return height_; }

  /// Adds a tile's round. Its samples must continue each pixel's prefix 0 .. n-1 and
  /// every power of two must end a round (AdaptiveSchedule::round_end): the film
  /// keeps Combined's sums over each pixel's largest power-of-two prefix and its
  /// first half (a round that passes a power of two leaves the pixel out of the error
  /// estimate until two more powers of two have ended rounds).
  void merge(const TileBuffer& tile);
  /// Pass `index` divided by each pixel's sample count; rows bottom-up.
  void read(int index, float* dst, std::size_t float_count) const;
  /// Estimated relMSE of Combined without a reference. A pixel's samples are one
  /// sequence whose aligned power-of-two blocks are nets of their own: the
  /// difference of the two halves of its largest power-of-two prefix gives the
  /// variance of their mean per channel, divided by (v^2 + 0.01) as relMSE is, where v
  /// is a stand-in for the true value that a pixel's own rare bright sample does not
  /// inflate and that still counts a region's rare bright samples (see film.cpp).
  /// Large images are evaluated on a regular subset of ~65k pixels. NaN before two
  /// samples.
  double estimate_relmse() const;
  /// Adaptive sampling: clears `active[i]` for every pixel whose own error, and that
  /// of its 8 neighbours, is below `threshold` (Cycles' measure: the difference of the
  /// full and the class-1 image, summed over RGB, over the square root of the sum of
  /// the full image). Returns the number of pixels still active. Needs `with_classes`.
  std::size_t update_active_pixels(float threshold, std::vector<std::uint8_t>& active) const;
  std::size_t memory_bytes() const;

 private:
  int width_, height_;
  std::vector<PassSpec> passes_;
  std::vector<std::vector<float>> sums_;
  std::vector<std::uint32_t> counts_;
  // Combined RGB summed over the first half of each pixel's largest power-of-two
  // prefix and over the prefix itself (the rest is the samples past it).
  std::vector<float> prefix_half_, prefix_full_;
  std::vector<float> class_one_;  ///< adaptive sampling: Combined RGB of class 1
  mutable std::mutex mutex_;
};

}  // namespace strata
