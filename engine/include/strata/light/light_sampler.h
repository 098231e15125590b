// Everything next-event estimation can aim at, lamps and emissive triangles, and how
// one is chosen from a shading point: by a light tree (light_tree.h) over lamps and
// triangles, with suns chosen beside it (as Cycles 3.5 does: a sun has no position to
// put in a box); or, in POWER mode and for scenes with only a handful of emitters, in
// proportion to power alone. pmf() gives the probability of choosing an emitter from
// a shading point for the BSDF-hit side of multiple importance sampling, so both
// sides use the same probability.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "strata/light/lamp_bvh.h"
#include "strata/light/light.h"
#include "strata/light/light_sampling.h"
#include "strata/light/light_tree.h"
#include "strata/math/sampling.h"

namespace strata {

/// A world-space (camera-relative) triangle of an emissive material; two-sided.
struct EmissiveTriangle {
  Vec3 p0, e1, e2;  ///< p = p0 + b1 e1 + b2 e2
  /// Its radiance; for programmed emission an estimate, which only weighs its selection
  /// (the kernel runs the program at each light sample).
  Rgb radiance;
  float area;
  RayVisibility visibility = kVisibleToAllRays;  ///< its object's
  bool is_shadow_catcher = false;                ///< its object's
  /// Its material's emission varies over the surface (a shading program computes it).
  bool programmed = false;
  std::uint32_t instance = 0, primitive = 0;  ///< where it is in the scene, for the program
};

/// What Cycles lets a user switch off per emitter: the kinds of lobes its light samples
/// serve, its shadows, the BSDF rays that may hit it (MIS), the bounces it lights.
struct EmitterRules {
  RayVisibility visibility = kVisibleToAllRays;
  bool cast_shadow = true;
  bool use_mis = true;
  int max_bounces = 1024;
  bool is_shadow_catcher = false;  ///< lights shadow catcher paths (Cycles' SHADER_EXCLUDE_SHADOW_CATCHER unset)
};

/// A light sample with the probability of having chosen its light folded into pdf.
struct EmitterSample {
  LightSample sample;
  std::uint32_t emitter;  ///< index in [0, light_count + triangle_count)
  float u = 0, v = 0;     ///< on an emissive triangle: the point's barycentrics b1, b2
};

class LightSampler {
 public:
  /// With fewer emitters than this (suns not counted), a tree buys nothing over power.
  static constexpr std::size_t kTreeMinEmitters = 5;

  LightSampler() = default;
  LightSampler(std::vector<Light> lights, std::vector<EmissiveTriangle> triangles, float scene_radius,
               LightSampling mode = LightSampling::Tree);

  bool empty() const { return !(total_power_ > 0); }
  bool uses_tree() const { return !tree_.empty(); }
  const std::vector<Light>& lights() const { return lights_; }
  const std::vector<EmissiveTriangle>& triangles() const { return triangles_; }
  std::uint32_t emitter_count() const { return std::uint32_t(lights_.size() + triangles_.size()); }
  /// The emissive triangle of an emitter index past the lamps.
  const EmissiveTriangle& triangle_of(std::uint32_t emitter) const { return triangles_[emitter - lights_.size()]; }
  /// A lamp's own settings; an emissive triangle follows its object's visibility.
  EmitterRules rules(std::uint32_t emitter) const {
    if (emitter >= lights_.size()) {
      const EmissiveTriangle& t = triangle_of(emitter);
      return {t.visibility, true, true, 1024, t.is_shadow_catcher};
    }
    const Light& l = lights_[emitter];
    return {l.visibility, l.cast_shadow, l.use_mis, l.max_bounces, l.is_shadow_catcher};
  }
  /// Lamps a ray can hit (area, point/spot with a radius), and a BVH over them that
  /// every ray traverses.
  const std::vector<std::uint32_t>& intersectable() const { return intersectable_; }
  const LampBvh& lamp_bvh() const { return lamp_bvh_; }
  /// Suns with an angle: seen by rays that escape to the world.
  const std::vector<std::uint32_t>& distant() const { return distant_; }

  /// Picks an emitter for the shading point p with normal n (zero: none) with
  /// u_select and samples a point on it seen from p.
  std::optional<EmitterSample> sample(const Vec3& p, const Vec3& n, float u_select, float u1, float u2) const;
  /// The emitter sample() picks with u_select, and the probability of picking it.
  std::optional<EmitterChoice> choose(const Vec3& p, const Vec3& n, float u_select) const;
  /// The probability that sample(p, n, ...) picks `emitter`.
  float pmf(const Vec3& p, const Vec3& n, std::uint32_t emitter) const;
  std::size_t memory_bytes() const;

 private:
  /// Tree mode: importance of the tree and of each sun, from (p, n); returns their sum.
  float top_importances(const Vec3& p, const Vec3& n, float* suns) const;

  std::vector<Light> lights_;
  std::vector<EmissiveTriangle> triangles_;
  std::vector<std::uint32_t> intersectable_, distant_;
  LampBvh lamp_bvh_;
  double total_power_ = 0;
  DiscreteDistribution distribution_;  ///< power mode: over all emitters
  LightTree tree_;                     ///< tree mode: lamps other than suns, and triangles
  std::vector<std::uint32_t> suns_;    ///< tree mode: chosen beside the tree
};

/// Selection weight of an emissive triangle: its flux (two-sided Lambertian emitter).
inline double emissive_triangle_power(const Rgb& radiance, float area) {
  return 2.0 * kPiD * double(luminance(radiance)) * double(area);
}

}  // namespace strata
