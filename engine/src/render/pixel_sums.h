// What a tile's pixel sums over one round of samples, besides Combined, and how each
// film pass reads its value from those sums. Inline: the render loop calls these for
// every sample and every pixel.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "render/pass_layout.h"
#include "strata/integrator/path_tracer.h"
#include "strata/lpe/lpe_automaton.h"

namespace strata {

/// A pixel's sums over one round's samples of what the kernel returns besides
/// Combined. The passes are read from them once per pixel (pass_value), not once per
/// sample: a switch per pass and sample showed in the render time with Cycles' light
/// passes on.
struct PixelSums {
  using Sum = std::array<double, 3>;
  std::array<Sum, kCyclesLightCount> light;
  Sum diffuse_color, glossy_color, transmission_color, normal, uv;
  std::array<Sum, LpeAutomaton::kMaxRules> classes;
  FirstHit first_sample;  ///< sample 0's, for the passes that hold one sample's value
  bool has_first_sample = false;
  // Shadow catcher scenes (film/shadow_catcher.h).
  Sum matte, catcher, backdrop;
  double matte_alpha = 0, caught = 0;

  static void add(Sum& sum, const Vec3& v) {
    sum[0] += v.x;
    sum[1] += v.y;
    sum[2] += v.z;
  }
  /// Zeroes what a pixel's round sums into (only the classes in use).
  void clear(std::size_t class_count) {
    light = {};
    diffuse_color = glossy_color = transmission_color = normal = uv = Sum{};
    std::fill_n(classes.begin(), class_count, Sum{});
    has_first_sample = false;
    matte = catcher = backdrop = Sum{};
    matte_alpha = caught = 0;
  }
  void add_catcher(const CatcherResult& c) {
    add(matte, c.matte);
    matte_alpha += c.matte_alpha;
    add(catcher, c.catcher);
    caught += c.caught ? 1.0 : 0.0;
    add(backdrop, c.backdrop);
  }
  /// Adds one sample: its light by Cycles' classes (the ones it added to: the others
  /// are zero), the parts of its first hit that `needs` names, and its path classes.
  void add_sample(const PathResult& r, std::span<const Rgb> classes_of_sample, const FirstHitNeeds& needs,
                  bool sample_zero) {
    for (std::uint32_t m = r.light_added; m; m &= m - 1) {
      const int k = std::countr_zero(m);
      add(light[std::size_t(k)], r.light[std::size_t(k)]);
    }
    const FirstHit& f = r.first;
    if (needs.colors) {
      add(diffuse_color, f.diffuse_color);
      add(glossy_color, f.glossy_color);
      add(transmission_color, f.transmission_color);
    }
    if (needs.normal) add(normal, f.normal);
    if (needs.uv) add(uv, Vec3{f.u, f.v, f.uv_valid});
    if (sample_zero && needs.any()) first_sample = f, has_first_sample = true;
    for (std::size_t c = 0; c < classes_of_sample.size(); ++c) add(classes[c], classes_of_sample[c]);
  }
};

/// The largest |value| one sample may add to a pass: 2^32 samples of it still sum
/// within float's range, so no pass ever holds an infinity (or a NaN made from one).
inline constexpr float kMaxSampleValue = 1e25f;

inline bool in_film_range(const Vec3& v) {  // false for NaN
  return std::abs(v.x) <= kMaxSampleValue && std::abs(v.y) <= kMaxSampleValue && std::abs(v.z) <= kMaxSampleValue;
}

/// Whether every value a sample adds to the film is finite and in range. A sample
/// that is not is dropped from every pass, so that the passes still sum to Combined.
inline bool sample_in_film_range(const PathResult& r, std::span<const Rgb> classes) {
  if (!in_film_range(r.radiance)) return false;
  for (std::uint32_t m = r.light_added; m; m &= m - 1)
    if (!in_film_range(r.light[std::size_t(std::countr_zero(m))])) return false;
  for (const Rgb& c : classes)
    if (!in_film_range(c)) return false;
  const CatcherResult& c = r.catcher;
  if (!in_film_range(c.matte) || !in_film_range(c.catcher) || !in_film_range(c.backdrop)) return false;
  const FirstHit& f = r.first;
  return in_film_range(f.diffuse_color) && in_film_range(f.glossy_color) && in_film_range(f.transmission_color) &&
         in_film_range(f.normal) && std::isfinite(f.depth) && std::isfinite(f.u) && std::isfinite(f.v);
}

/// Writes a pass's sum over a pixel's round (after Combined) into `dst`.
inline void pass_value(const PassSource& src, const PixelSums& p, double* dst) {
  const auto put = [dst](const PixelSums::Sum& v) { std::copy(v.begin(), v.end(), dst); };
  switch (src.type) {
    case PassType::PathClass: put(p.classes[std::size_t(src.index)]); break;
    case PassType::DiffuseColor: put(p.diffuse_color); break;
    case PassType::GlossyColor: put(p.glossy_color); break;
    case PassType::TransmissionColor: put(p.transmission_color); break;
    case PassType::Normal: case PassType::DenoisingNormal: put(p.normal); break;
    case PassType::DenoisingAlbedo:
      for (int c = 0; c < 3; ++c) dst[c] = p.diffuse_color[c] + p.glossy_color[c] + p.transmission_color[c];
      break;
    case PassType::UV: put(p.uv); break;
    case PassType::Depth: dst[0] = p.has_first_sample ? p.first_sample.depth : 0.0; break;
    case PassType::ObjectIndex: dst[0] = p.has_first_sample ? p.first_sample.object_index : 0.0; break;
    case PassType::MaterialIndex: dst[0] = p.has_first_sample ? p.first_sample.material_index : 0.0; break;
    case PassType::ShadowCatcher: put(PixelSums::Sum{}); break;  // composed when read
    case PassType::CatcherMatte: put(p.matte), dst[3] = p.matte_alpha; break;
    case PassType::CatcherLight: put(p.catcher); break;
    case PassType::CatcherSamples: dst[0] = p.caught; break;
    case PassType::CatcherBackdrop: put(p.backdrop); break;
    default: put(p.light[std::size_t(src.index)]); break;  // Cycles-compatible light passes
  }
}

}  // namespace strata
