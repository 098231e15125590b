// Pass accumulation (see film/film.h).
#include "strata/film/film.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "strata/core/error.h"
#include "strata/film/sample_classes.h"

namespace strata {

void TileBuffer::reset(int x0_, int y0_, int w, int h, const std::vector<PassSpec>& specs, bool with_classes,
                       bool every_pixel) {
  x0 = x0_;
  y0 = y0_;
  width = w;
  height = h;
  passes.resize(specs.size());
  const std::size_t pixels = std::size_t(w) * h;
  if (every_pixel) {  // all of it is written before the merge: no zeroing (~1 ms a round at 128^2, 12 passes)
    for (std::size_t p = 0; p < specs.size(); ++p) passes[p].resize(pixels * specs[p].channels);
    counts.resize(pixels);
  } else {
    for (std::size_t p = 0; p < specs.size(); ++p) passes[p].assign(pixels * specs[p].channels, 0.0);
    counts.assign(pixels, 0);
  }
  class_one.assign(with_classes ? pixels * 3 : 0, 0.0);
}

Film::Film(const FilmDesc& desc, std::vector<PassSpec> passes, bool with_classes)
    : width_(desc.width), height_(desc.height), passes_(std::move(passes)) {
  const std::size_t pixels = std::size_t(width_) * std::size_t(height_);
  sums_.resize(passes_.size());
  for (std::size_t p = 0; p < passes_.size(); ++p) sums_[p].assign(pixels * passes_[p].channels, 0.0f);
  counts_.assign(pixels, 0);
  prefix_half_.assign(pixels * 3, 0.0f);
  prefix_full_.assign(pixels * 3, 0.0f);
  if (with_classes) class_one_.assign(pixels * 3, 0.0f);
}

int Film::pass_index(const std::string& name) const {
  for (std::size_t p = 0; p < passes_.size(); ++p)
    if (passes_[p].name == name) return int(p);
  return -1;
}

void Film::merge(const TileBuffer& tile) {
  std::lock_guard lock(mutex_);
  if (!class_one_.empty() && tile.class_one.size() != tile.counts.size() * 3)
    throw Error("film: adaptive sampling needs the tile's class sums");
  const int combined_channels = passes_.empty() ? 0 : passes_[0].channels;
  for (int y = 0; y < tile.height; ++y) {
    const std::size_t film_row = std::size_t(tile.y0 + y) * width_ + tile.x0;
    const std::size_t tile_row = std::size_t(y) * tile.width;
    for (std::size_t p = 0; p < passes_.size(); ++p) {
      const int c = passes_[p].channels;
      float* dst = sums_[p].data() + film_row * c;
      const double* src = tile.passes[p].data() + tile_row * c;
      for (int i = 0; i < tile.width * c; ++i) dst[i] += float(src[i]);
    }
    for (int x = 0; x < tile.width; ++x) {
      const std::size_t i = film_row + x;
      const std::uint32_t before = counts_[i];
      counts_[i] += tile.counts[tile_row + x];
      if (!class_one_.empty())
        for (int c = 0; c < 3; ++c) class_one_[3 * i + c] += float(tile.class_one[3 * (tile_row + x) + c]);
      if (combined_channels == 0 || counts_[i] == before) continue;
      if (!std::has_single_bit(counts_[i])) {
        // A round that passed a power of two without ending on it: that prefix's sums
        // are lost, so the pixel stays out of the estimate until two more powers of
        // two have ended rounds (NaN marks it).
        if (std::bit_floor(counts_[i]) > before) prefix_full_[3 * i] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      // A new power-of-two prefix: its half is the previous prefix.
      for (int c = 0; c < 3; ++c) {
        prefix_half_[3 * i + c] = prefix_full_[3 * i + c];
        prefix_full_[3 * i + c] = sums_[0][i * combined_channels + c];
      }
    }
  }
}

void Film::read(int index, float* dst, std::size_t float_count) const {
  if (index < 0 || std::size_t(index) >= passes_.size()) throw Error("film: no such pass");
  const int c = passes_[index].channels;
  const std::size_t pixels = std::size_t(width_) * height_;
  if (float_count != pixels * c)
    throw Error("film: pass '" + passes_[index].name + "' needs " + std::to_string(pixels * c) +
                " floats, the destination holds " + std::to_string(float_count));
  std::lock_guard lock(mutex_);
  const float* src = sums_[index].data();
  if (const int d = passes_[index].divide_by; d >= 0) {
    const float* den = sums_[d].data();
    for (std::size_t i = 0; i < pixels * c; ++i) dst[i] = den[i] != 0 ? float(double(src[i]) / den[i]) : 0.0f;
    return;
  }
  for (std::size_t i = 0; i < pixels; ++i) {
    const double inv = passes_[index].first_sample_only ? 1.0 : (counts_[i] ? 1.0 / double(counts_[i]) : 0.0);
    for (int k = 0; k < c; ++k) dst[i * c + k] = float(double(src[i * c + k]) * inv);
  }
}

namespace {

/// Sums of `values` over the (2r+1)^2 window around each pixel, skipping pixels
/// that are not `valid`, and how many were summed: two separable running-sum passes.
void window_sums(const std::vector<float>& values, const std::vector<std::uint8_t>& valid, int w, int h, int r,
                 std::vector<float>& sums, std::vector<std::uint16_t>& counts) {
  std::vector<float> row_sum(values.size());
  std::vector<std::uint16_t> row_count(values.size());
  for (int y = 0; y < h; ++y) {
    const std::size_t o = std::size_t(y) * w;
    double s = 0;
    int c = 0;
    for (int x = -r; x < w; ++x) {  // window [x - r, x + r] slides right
      if (const int in = x + r; in < w && valid[o + in]) s += values[o + in], ++c;
      if (const int out = x - r - 1; out >= 0 && valid[o + out]) s -= values[o + out], --c;
      if (x >= 0) row_sum[o + x] = float(s), row_count[o + x] = std::uint16_t(c);
    }
  }
  sums.assign(values.size(), 0.0f);
  counts.assign(values.size(), 0);
  for (int x = 0; x < w; ++x) {
    double s = 0;
    int c = 0;
    for (int y = -r; y < h; ++y) {
      if (const int in = y + r; in < h) s += row_sum[std::size_t(in) * w + x], c += row_count[std::size_t(in) * w + x];
      if (const int out = y - r - 1; out >= 0)
        s -= row_sum[std::size_t(out) * w + x], c -= row_count[std::size_t(out) * w + x];
      if (y >= 0) sums[std::size_t(y) * w + x] = float(s), counts[std::size_t(y) * w + x] = std::uint16_t(c);
    }
  }
}

}  // namespace

double Film::estimate_relmse() const {
  if (passes_.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::lock_guard lock(mutex_);
  const std::vector<float>& combined = sums_[0];
  const int c = passes_[0].channels;
  const std::size_t pixels = counts_.size();
  std::vector<std::uint8_t> sampled(pixels);
  std::size_t n_split = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    sampled[i] = counts_[i] > 0;
    n_split += counts_[i] >= 2;
  }
  if (n_split == 0) return std::numeric_limits<double>::quiet_NaN();

  // relMSE divides each pixel's squared error by its true value squared, which the
  // render does not know. The pixel's own mean is a poor stand-in at few samples: a
  // rare bright sample inflates it and hides its own error (2-20x too low). The mean
  // of its 8 neighbours leaves that sample out, but where bright samples are rare
  // everywhere (many small lamps) it misses their share of the true value and the
  // estimate comes out several times too high. So the stand-in is the largest of:
  // - min(own mean, neighbours' mean) (`robust`; its channel average is the guide);
  // - min(a, b), where both halves agree the pixel is bright (a feature, not an outlier);
  // - 0.75x the mean of the 7x7 window over the pixels whose guide is within a factor
  //   2 of this one's: their rare bright samples included, so it tends to the true
  //   value of a smooth region, while a caustic's bright pixels (another guide) do not
  //   raise the dark floor beside them.
  // Tuned against converged renders of the bench scenes (Cornell box, glass-ball
  // caustic, 104 lamps) from 4 to 256 samples, with separate-seed halves.
  std::vector<float> mean(pixels * 3), robust(pixels * 3), guide(pixels, 0.0f), channel(pixels), near_sum;
  std::vector<std::uint16_t> near_count;
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < pixels; ++i)
      channel[i] = mean[3 * i + k] = sampled[i] ? float(combined[i * c + k] / counts_[i]) : 0.0f;
    window_sums(channel, sampled, width_, height_, 1, near_sum, near_count);
    for (std::size_t i = 0; i < pixels; ++i) {
      const int others = near_count[i] - 1;
      const float neighbours = others > 0 ? (near_sum[i] - channel[i]) / float(others) : channel[i];
      robust[3 * i + k] = std::min(channel[i], neighbours);
      guide[i] += robust[3 * i + k] / 3.0f;
    }
  }
  std::vector<float> log_guide(pixels);
  for (std::size_t i = 0; i < pixels; ++i) log_guide[i] = std::log(std::max(guide[i], 1e-4f));

  // The estimate is a mean over pixels: a regular subset of at most ~65k of them
  // estimates it as well and keeps the 7x7 windows cheap on large images.
  const int stride = std::max(1, int(std::ceil(std::sqrt(double(n_split) / 65536.0))));
  constexpr int kRadius = 3;
  const float log_factor = std::log(2.0f);
  // The halves of a pixel's power-of-two prefix of M samples are nets of their own
  // but not independent: together they form a finer net than either, so their
  // difference overstates the error of their mean where the sequence converges
  // faster than independent samples (E[(A - B)^2 / 4] = (2^b - 1) Var(mean) for a
  // variance falling as M^-b). Over prefixes the overstatement stays small (far smaller
  // than between the interleaved classes adaptive sampling compares), and a correction
  // by the rate measured on the quarters, which a few bright pixels decide, made some
  // scenes worse, so there is none. The samples past the prefix count as independent
  // ones: Var(n samples) = Var(prefix) M / n.
  double sum = 0;
  std::size_t n = 0;
  for (int y = 0; y < height_; y += stride)
    for (int x = 0; x < width_; x += stride) {
      const std::size_t i = std::size_t(y) * width_ + x;
      if (counts_[i] < 2 || std::isnan(prefix_half_[3 * i]) || std::isnan(prefix_full_[3 * i])) continue;
      const std::uint32_t m = std::bit_floor(counts_[i]);
      std::array<double, 3> similar{0, 0, 0};
      int similar_count = 0;
      for (int yy = std::max(0, y - kRadius); yy <= std::min(height_ - 1, y + kRadius); ++yy)
        for (int xx = std::max(0, x - kRadius); xx <= std::min(width_ - 1, x + kRadius); ++xx) {
          const std::size_t j = std::size_t(yy) * width_ + xx;
          if (!sampled[j] || std::abs(log_guide[j] - log_guide[i]) >= log_factor) continue;
          for (int k = 0; k < 3; ++k) similar[k] += mean[3 * j + k];
          ++similar_count;
        }
      const double past_prefix = double(m) / counts_[i];
      for (int k = 0; k < 3; ++k) {
        const double a = prefix_half_[3 * i + k] / (m / 2),
                     b = (prefix_full_[3 * i + k] - prefix_half_[3 * i + k]) / (m / 2);
        const double variance = 0.25 * (a - b) * (a - b) * past_prefix;
        const double v = std::max(
            {double(robust[3 * i + k]), std::min(a, b), 0.75 * similar[k] / std::max(similar_count, 1)});
        sum += variance / (v * v + 0.01);
      }
      ++n;
    }
  return n > 0 ? sum / double(3 * n) : std::numeric_limits<double>::quiet_NaN();
}

std::size_t Film::update_active_pixels(float threshold, std::vector<std::uint8_t>& active) const {
  std::lock_guard lock(mutex_);
  if (class_one_.empty()) throw Error("film: adaptive sampling needs the class sums (with_classes)");
  const std::size_t n = counts_.size();
  std::vector<std::uint8_t> converged(n, 0);
  const std::vector<float>& combined = sums_[0];
  const int c = passes_[0].channels;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t in_class = class_one_count(counts_[i]);
    if (in_class == 0 || counts_[i] == in_class) continue;
    double diff = 0, sum = 0;
    for (int k = 0; k < 3; ++k) {
      const double full = combined[i * c + k] / counts_[i], half = class_one_[3 * i + k] / in_class;
      diff += std::abs(full - half);
      sum += full;
    }
    converged[i] = diff / (1e-4 + std::sqrt(std::max(0.0, sum))) < threshold;
  }
  // A pixel stops only when its whole 3x3 neighbourhood has converged (as Cycles'
  // filter pass does), so isolated lucky estimates do not freeze noise in place.
  std::size_t still_active = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const std::size_t i = std::size_t(y) * width_ + x;
      if (!active[i]) continue;
      bool done = true;
      for (int dy = -1; dy <= 1 && done; ++dy)
        for (int dx = -1; dx <= 1 && done; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
          done = converged[std::size_t(ny) * width_ + nx] != 0;
        }
      if (done)
        active[i] = 0;
      else
        ++still_active;
    }
  return still_active;
}

std::size_t Film::memory_bytes() const {
  std::size_t bytes = counts_.capacity() * sizeof(std::uint32_t);
  for (const auto* v : {&prefix_half_, &prefix_full_, &class_one_})
    bytes += v->capacity() * sizeof(float);
  for (const auto& s : sums_) bytes += s.capacity() * sizeof(float);
  return bytes;
}

}  // namespace strata
