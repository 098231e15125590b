// A texture's finest MIP level kept in memory, for the lookups that read it unfiltered
// (normal maps, which Cycles reads at the finest level): the bilinear lookup
// OpenImageIO 2.4's TextureSystem::texture makes at level 0 when the derivatives are
// zero (sample_bilinear after compute_miplevels picks level 0 with weight 1), done with
// the same float operations in the same order, without the texture system's tile
// cache, per-thread state and filter set-up. It returns the texture system's values bit
// for bit (FinestLevelImage.* tests, every extension, power-of-two and other sizes).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "strata/texture/texture_desc.h"

namespace strata {

class FinestLevelImage {
 public:
  /// `rgba`: width x height float RGBA texels, row 0 at the top (as the MIP file's level 0).
  FinestLevelImage(int width, int height, const float* rgba, TextureExtension extension)
      : width_(width), height_(height), extension_(extension),
        texels_(rgba, rgba + 4 * std::size_t(width) * std::size_t(height)) {}

  /// The bilinear lookup at OpenImageIO's (s, t) (s to the right, t down, [0, 1] over the
  /// image); false where OpenImageIO's integer texel arithmetic could go another way
  /// (non-finite or huge coordinates): use the texture system there.
  bool bilinear(float s, float t, float out[4]) const {
    // OIIO st_to_texel_simd: texel centres at (i + 0.5) / res; s * res + (x - 0.5f), x = 0.
    const float x = s * float(width_) + (0 - 0.5f), y = t * float(height_) + (0 - 0.5f);
    constexpr float kLimit = 1 << 30;
    if (!(std::abs(x) < kLimit && std::abs(y) < kLimit)) return false;
    // floorfrac: floor, its int, and the fraction x - floor(x).
    const float fx = std::floor(x), fy = std::floor(y);
    const int s0 = int(fx), t0 = int(fy);
    const float sfrac = x - fx, tfrac = y - fy;
    int si[2] = {s0, s0 + 1}, ti[2] = {t0, t0 + 1};
    bool s_valid[2], t_valid[2];
    for (int k = 0; k < 2; ++k) {
      s_valid[k] = wrap(si[k], width_);
      t_valid[k] = wrap(ti[k], height_);
    }
    static constexpr float kBlack[4] = {0, 0, 0, 0};
    const auto texel = [&](int i, int j) {
      return s_valid[i] && t_valid[j] ? &texels_[4 * (std::size_t(ti[j]) * std::size_t(width_) + std::size_t(si[i]))]
                                      : kBlack;
    };
    const float *v0 = texel(0, 0), *v1 = texel(1, 0), *v2 = texel(0, 1), *v3 = texel(1, 1);
    // OIIO's bilerp: (1 - t) (v0 (1 - s) + v1 s) + t (v2 (1 - s) + v3 s), then added to
    // the zeroed accumulator (accum += weight 1 * bilerp) and to the level sum (r_sum +=
    // level weight 1 * r): 0 + x, which turns -0 into +0 as OIIO's does.
    const float s1 = 1.0f - sfrac, t1 = 1.0f - tfrac;
    for (int c = 0; c < 4; ++c) out[c] = 0.0f + (t1 * (v0[c] * s1 + v1[c] * sfrac) + tfrac * (v2[c] * s1 + v3[c] * sfrac));
    return true;
  }

  std::size_t memory_bytes() const { return texels_.capacity() * sizeof(float); }

 private:
  /// OIIO's wrap functions (origin 0): periodic, clamp, or black (the texel is 0 outside).
  bool wrap(int& i, int n) const {
    switch (extension_) {
      case TextureExtension::Repeat:
        i %= n;
        if (i < 0) i += n;
        return true;
      case TextureExtension::Extend:
        i = i < 0 ? 0 : i >= n ? n - 1 : i;
        return true;
      case TextureExtension::Clip: break;
    }
    return i >= 0 && i < n;
  }

  int width_, height_;
  TextureExtension extension_;
  std::vector<float> texels_;
};

}  // namespace strata
