// The per-sample kernel: a unidirectional path tracer with next-event estimation for
// every lamp and emissive triangle and BSDF sampling, combined by multiple importance
// sampling (power heuristic), bounce limits as Cycles counts them, and Russian
// roulette. Lamps are transparent to rays, as in Cycles: a ray that crosses one
// collects its light and goes on.
#pragma once

#include <cstdint>
#include <span>

#include "strata/lpe/lpe_automaton.h"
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
  /// `classifier` (may be null) holds the path-class passes' automaton: rule i of it
  /// accumulates into classes[i] of trace().
  PathTracer(const RenderScene& scene, const RenderSettings& settings, const LpeAutomaton* classifier);
  /// Traces one camera path. `rays` counts every ray cast. Each contribution is also
  /// added to the `classes` entries whose expression accepts its path (the caller
  /// zeroes them); with no classifier or an empty span, classification costs nothing.
  PathResult trace(Ray ray, Pcg32& rng, std::uint64_t& rays, std::span<Rgb> classes) const;

 private:
  template <bool kClassify>
  PathResult trace_impl(Ray ray, Pcg32& rng, std::uint64_t& rays, std::span<Rgb> classes) const;
  /// Emission of lamps the ray crosses before `t_end`, MIS-weighted against the
  /// BSDF pdf that produced the ray (unweighted for camera rays).
  Rgb lamps_crossed(const Ray& ray, float t_end, bool from_camera, float bsdf_pdf) const;

  const RenderScene& scene_;
  RenderSettings settings_;
  const LpeAutomaton* classifier_;
  static constexpr int kRouletteStart = 3;  ///< bounces before Russian roulette
};

}  // namespace strata
