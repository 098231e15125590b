// What to render and how: image size and region, sample count, light-path limits,
// pixel filter, threads. Named and defaulted as Cycles names them. Below scene/ and
// integrator/, which read it; includes only film/, light/ and math/ enums and records.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "strata/film/film_desc.h"
#include "strata/film/filter_type.h"
#include "strata/light/light_sampling.h"
#include "strata/math/sampler_type.h"
#include "strata/settings/passes.h"

namespace strata {

/// How diffuse and glossy lobes shade a normal-mapped point: as Cycles 3.4 does (the
/// lobes around the mapped normal, bent to keep reflections above the surface, and
/// the bump shadowing term on diffuse lobes), or as a two-facet microsurface that
/// conserves energy (bsdf/microfacet_normal_map.h; materials with transmission lobes
/// keep Cycles' shading).
enum class NormalMapMode { Cycles, Microfacet };

/// How smooth meshes keep their reflections above the surface (scene/surface_point.cpp).
enum class ShadingNormals {
  /// The interpolated normal as is: grazing reflections can point below the facet (tests).
  Interpolated,
  /// Cycles 3.4's ensure_valid_reflection: bent, for every lobe, only where the mirror
  /// direction would go below the facet, and only as far as needed; rims keep their
  /// grazing Fresnel, as on the finely tessellated surface.
  ValidReflection,
  /// Reshetov et al.'s consistent normal for glossy and mirror lobes
  /// (scene/consistent_normal.h): fewer rough-glossy samples lost below the facets of
  /// very coarse meshes, but rims darker than Cycles' (the normal leans towards the view).
  Consistent,
};

/// Blender's own limit on render threads.
inline constexpr int kMaxThreads = 1024;

struct RenderSettings {
  std::uint32_t samples = 64;
  std::uint32_t seed = 0;
  int max_bounces = 12;
  int diffuse_bounces = 4;
  int glossy_bounces = 4;
  int transmission_bounces = 12;
  /// Cycles' Transparent bounces: surfaces a path or a shadow ray passes straight
  /// through (not counted as bounces above).
  int transparent_max_bounces = 8;
  FilterType filter = FilterType::BlackmanHarris;
  float filter_width = 1.5f;  ///< pixels
  int threads = 0;            ///< 0: all cores; at most kMaxThreads
  double time_limit = 0;      ///< seconds, 0: none
  bool film_transparent = false;  ///< the world seen directly is transparent (alpha 0)
  /// Cycles' Film > Transparent Glass: with film_transparent, the world seen through
  /// glass whose roughness is at most film_transparent_roughness is transparent too.
  bool film_transparent_glass = false;
  float film_transparent_roughness = 0.1f;
  SamplerType sampler = SamplerType::Sobol;
  ShadingNormals shading_normals = ShadingNormals::ValidReflection;
  LightSampling light_sampling = LightSampling::Tree;
  NormalMapMode normal_map_mode = NormalMapMode::Cycles;
  /// Cycles' Filter Glossy (its default in Blender is 1): after a bounce of BSDF pdf p
  /// (the least so far), microfacet closures get an alpha of at least
  /// 0.5 sqrt(1 - p / blur_glossy) where p < blur_glossy. 0: off, unbiased.
  float blur_glossy = 0.0f;
  /// Ray queries with Strata's watertight triangle test (accel/embree_scene.h): no ray
  /// slips between triangles, not even through a shared vertex; off: Embree's own
  /// triangles, faster but they lose some of the rays aimed exactly at a vertex.
  bool watertight_intersection = false;
  /// A mesh that only one object uses is traced in world space in the top-level BVH
  /// (one-level traversal, as Cycles does); meshes several objects share stay Embree
  /// instances. Off: every object is an instance (for tests and the bench; the image
  /// differs only by the rounding of ray/triangle tests in another space).
  bool flatten_meshes = true;
  /// Adaptive sampling, as Cycles names it: a pixel stops once the error estimated
  /// from its two half images falls below the threshold (and its neighbours' too).
  bool use_adaptive_sampling = false;
  float adaptive_threshold = 0.01f;
  std::uint32_t adaptive_min_samples = 0;  ///< 0: automatic, from the threshold
  /// Run the path tracer compiled for every scene feature instead of the one specialised
  /// for this scene (integrator/kernel_variant.h); the same image, for benches and tests.
  bool general_kernel = false;
  /// Passes to accumulate besides Combined (settings/passes.h); none costs nothing.
  std::vector<PassRequest> passes;
};

}  // namespace strata
