// Everything next-event estimation can aim at, lamps and emissive triangles, chosen
// with probability proportional to an estimate of their power. The pdf of choosing
// an emitter is exposed for the BSDF-hit side of multiple importance sampling, so
// both sides use the same probability.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "strata/light/light.h"
#include "strata/math/sampling.h"

namespace strata {

/// A world-space (camera-relative) triangle of an emissive material; two-sided.
struct EmissiveTriangle {
  Vec3 p0, e1, e2;  ///< p = p0 + b1 e1 + b2 e2
  Rgb radiance;
  float area;
};

/// A light sample with the probability of having chosen its light folded into pdf.
struct EmitterSample {
  LightSample sample;
  std::uint32_t emitter;  ///< index in [0, light_count + triangle_count)
};

class LightSampler {
 public:
  LightSampler() = default;
  LightSampler(std::vector<Light> lights, std::vector<EmissiveTriangle> triangles, float scene_radius);

  bool empty() const { return distribution_.empty(); }
  const std::vector<Light>& lights() const { return lights_; }
  const std::vector<EmissiveTriangle>& triangles() const { return triangles_; }
  /// Lamps a ray can hit (area, point/spot with a radius): tested on every bounce.
  const std::vector<std::uint32_t>& intersectable() const { return intersectable_; }
  /// Suns with an angle: seen by rays that escape to the world.
  const std::vector<std::uint32_t>& distant() const { return distant_; }

  /// Picks an emitter with u_select and samples a point on it seen from p.
  std::optional<EmitterSample> sample(const Vec3& p, float u_select, float u1, float u2) const;
  float light_pmf(std::uint32_t light) const { return distribution_.pmf(light); }
  /// Probability of choosing an emissive triangle of this radiance and area: the
  /// same formula the distribution was built from.
  float triangle_pmf(const Rgb& radiance, float area) const;
  std::size_t memory_bytes() const;

 private:
  std::vector<Light> lights_;
  std::vector<EmissiveTriangle> triangles_;
  std::vector<std::uint32_t> intersectable_, distant_;
  DiscreteDistribution distribution_;
};

/// Selection weight of an emissive triangle: its flux (two-sided Lambertian emitter).
inline double emissive_triangle_power(const Rgb& radiance, float area) {
  return 2.0 * kPiD * double(luminance(radiance)) * double(area);
}

}  // namespace strata
