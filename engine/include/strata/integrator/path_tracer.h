// The per-sample kernel: a unidirectional path tracer with next-event estimation for
// every lamp and emissive triangle and BSDF sampling, combined by multiple importance
// sampling (power heuristic), bounce limits as Cycles counts them, and Russian
// roulette. Lamps are transparent to rays, as in Cycles: a ray that crosses one
// collects its light and goes on.
#pragma once

#include <cstdint>

#include "strata/math/rng.h"
#include "strata/render/settings.h"
#include "strata/scene/render_scene.h"

namespace strata {

struct PathResult {
  Rgb radiance;
  float alpha = 1;  ///< 0 where a transparent film shows the world
};

class PathTracer {
 public:
  PathTracer(const RenderScene& scene, const RenderSettings& settings);
  /// Traces one camera path. `rays` counts every ray cast.
  PathResult trace(Ray ray, Pcg32& rng, std::uint64_t& rays) const;

 private:
  /// Emission of lamps the ray crosses before `t_end`, MIS-weighted against the
  /// BSDF pdf that produced the ray (unweighted for camera rays).
  Rgb lamps_crossed(const Ray& ray, float t_end, bool from_camera, float bsdf_pdf) const;

  const RenderScene& scene_;
  RenderSettings settings_;
  static constexpr int kRouletteStart = 3;  ///< bounces before Russian roulette
};

}  // namespace strata
