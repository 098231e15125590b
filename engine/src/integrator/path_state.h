// What a path carries from one vertex to the next (Cycles' IntegratorState, pbrt-v4's
// PathIntegrator::Li locals): its throughput, what multiple importance sampling needs
// to weigh the light the next ray finds, the bounce counters the limits read, what its
// rays may see, and its part in a transparent film's alpha and in the light passes.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

#include "integrator/pass_split.h"
#include "strata/math/vec.h"
#include "strata/core/ray_visibility.h"

namespace strata {

/// How to weigh emission the next ray finds against next-event estimation, which could
/// have sampled the same light from the vertex that made the ray.
struct MisState {
  bool skip_mis = true;  ///< the ray came from the camera or a delta lobe: no light sample could make it
  float bsdf_pdf = 0;    ///< solid-angle pdf of the BSDF sample that made the ray
  /// The least non-delta BSDF pdf so far: Cycles' Filter Glossy blurs after a blurry bounce.
  float min_ray_pdf = std::numeric_limits<float>::infinity();
  Vec3 prev_p, prev_n;  ///< the vertex that made the ray and its light-selection normal, as NEE saw them
  /// The way since that vertex through surfaces passed straight through: the light's
  /// pdf is NEE's from the vertex, not from the last surface crossed.
  float travelled = 0;
};

/// Scattering events so far, as Cycles counts them for its bounce limits.
struct BounceCounts {
  int total = 0, diffuse = 0, glossy = 0, transmission = 0;
};

struct PathState {
  Rgb beta{1.0f};              ///< throughput
  std::int32_t lpe_state = 0;  ///< the path-class automaton's state after the path's events
  bool from_camera = true;     ///< no scatter yet: the vertex ahead is the camera ray's
  MisState mis;
  BounceCounts bounces;
  /// Surfaces passed straight through (Transparent BSDF, alpha, holdout objects): no
  /// bounce and no path event, with a limit of their own.
  int transparent_bounces = 0;
  /// What the ray is, for the objects and the lamps it may see (core/ray_visibility.h).
  RayVisibility object_kind = kRayCamera, lamp_kinds = kRayCamera;
  bool first_hit_written = false;  ///< data passes: the first hit at least half opaque, as Cycles
  /// Cycles' transparent sum: what the camera's paths carry to a transparent film's
  /// world and into holdouts; alpha is 1 minus it.
  float transparent_sum = 0;
  /// Cycles' PATH_RAY_TRANSPARENT_BACKGROUND: the camera's paths, through transparent
  /// surfaces and, with Film > Transparent Glass, through smooth enough glass.
  bool transparent_background = true;
  /// Decided at the first scatter; light before it goes to Emit and Env instead.
  PassSplit first_split = PassSplit::only(kDiffuseDirect);
  /// The base of the random-walk lobes' per-vertex streams (WalkRandom::at_vertex),
  /// uniform over the paths: a hash of the first vertex's roulette pair, which
  /// Russian roulette never draws (it starts after the first bounce). Drawn at the
  /// path's first random-walk vertex.
  std::optional<std::uint32_t> walk_base;
};

}  // namespace strata
