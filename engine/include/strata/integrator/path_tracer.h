// The per-sample kernel: a unidirectional path tracer with next-event estimation for
// every lamp and emissive triangle and BSDF sampling, combined by multiple importance
// sampling (power heuristic), bounce limits as Cycles counts them, and Russian
// roulette. Lamps are transparent to rays, as in Cycles: a ray that crosses one
// collects its light and goes on.
//
// Besides Combined, a path can be split (only when asked: each split is a template
// instantiation, so an unsplit render pays nothing) by light path expressions and
// into the Cycles-compatible light passes, and reports its first hit for data passes.
// Scene features get instantiations of their own too (integrator/kernel_variant.h).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "strata/lpe/lpe_automaton.h"
#include "strata/math/sample_stream.h"
#include "strata/settings/render_settings.h"
#include "strata/scene/render_scene.h"

namespace strata {

struct SurfacePoint;

/// The Cycles-compatible light passes, by first bounce (Direct / Indirect divided by
/// the first hit's colour of that lobe type, as Cycles writes them).
enum CyclesLight : int {
  kDiffuseDirect, kDiffuseIndirect, kGlossyDirect, kGlossyIndirect,
  kTransmissionDirect, kTransmissionIndirect, kEmit, kEnvironment, kCyclesLightCount
};

/// What the camera ray hit first (data passes).
struct FirstHit {
  float depth = 1e10f;  ///< along the view axis; 1e10 where the world is seen (Cycles' value)
  Vec3 normal{0, 0, 0};
  float u = 0, v = 0, uv_valid = 0;
  float object_index = 0, material_index = 0;
  Rgb diffuse_color{0.0f}, glossy_color{0.0f}, transmission_color{0.0f};
};

/// Where a camera path met a shadow catcher first (Cycles splits the path there): the
/// ray that hit it and the path's state, from which the catcher path goes on.
struct CatcherSplit {
  Ray ray;
  Rgb beta;
  int transparent_bounces = 0;
  SampleStream rng;
};

/// Shadow catcher scenes only (SceneFeatures::has_shadow_catcher): what the film
/// composites Combined and the Shadow Catcher pass from (film/shadow_catcher.h).
struct CatcherResult {
  Rgb matte{0.0f};        ///< the path's light before it met a catcher (all of it if it met none)
  float matte_alpha = 1;  ///< alpha with the catcher transparent
  bool caught = false;    ///< it met a catcher first
  Rgb catcher{0.0f};      ///< the catcher path's light: the catcher as if alone, lit by catcher lamps
  Rgb backdrop{0.0f};     ///< the world seen along the camera's ray, also behind a catcher
};

struct PathResult {
  Rgb radiance;
  float alpha = 1;  ///< 0 where a transparent film shows the world
  FirstHit first;
  std::array<Rgb, kCyclesLightCount> light{};  ///< filled only when split_light
  std::uint32_t light_added = 0;  ///< bit k: light[k] was added to (the others are zero)
  CatcherResult catcher;
};

template <unsigned kVariant>
class PathKernel;

class PathTracer {
 public:
  /// `variant` (integrator/kernel_variant.h) says what to compute: with
  /// kKernelClassify, `classifier` holds the path-class passes' automaton and rule i
  /// of it accumulates into classes[i] of trace(); kKernelSplitLight fills
  /// PathResult::light, kKernelFirstHit PathResult::first.
  PathTracer(const RenderScene& scene, const RenderSettings& settings, const LpeAutomaton* classifier,
             unsigned variant);
  /// Traces one camera path. `rays` counts every ray cast. Each contribution is also
  /// added to the `classes` entries whose expression accepts its path (the caller
  /// zeroes them). In a shadow catcher scene a path that meets a catcher first is
  /// split there, as Cycles splits it: it goes on through the whole scene (its light
  /// after the split in Combined only), and a catcher path goes on from the same point
  /// seeing only catcher objects and lamps (PathResult::catcher).
  PathResult trace(Ray ray, SampleStream& rng, std::uint64_t& rays, std::span<Rgb> classes) const;

 private:
  /// Where a path starts: at the camera, or a catcher path where its camera path split.
  struct PathStart {
    Rgb beta{1.0f};
    int transparent_bounces = 0;
    bool catcher_path = false;
  };
  using TraceFunction = PathResult (PathTracer::*)(Ray, SampleStream&, std::uint64_t&, std::span<Rgb>,
                                                   const PathStart&, std::optional<CatcherSplit>*) const;
  /// One path of kernel variant `kVariant` (integrator/kernel_variant.h), phase by phase
  /// in PathKernel. `split`: where the path met a shadow catcher, if it did (not on a
  /// catcher path).
  template <unsigned kVariant>
  PathResult trace_impl(Ray ray, SampleStream& rng, std::uint64_t& rays, std::span<Rgb> classes,
                        const PathStart& start, std::optional<CatcherSplit>* split) const;
  static TraceFunction variant_function(unsigned variant);
  /// Emission of lamps the ray crosses before `t_end`, MIS-weighted against the
  /// BSDF pdf that produced the ray (unweighted after the camera or a delta lobe) and
  /// the light-selection probability from the vertex `from` (normal `from_normal`).
  /// Only lamps visible to rays of `kinds` (core/ray_visibility.h) count, and after
  /// the camera only those with Multiple Importance on. `travelled`: how far the ray
  /// already went from `from` through transparent surfaces (the pdfs are from `from`).
  Rgb lamps_crossed(const Ray& ray, float t_end, bool unweighted, float bsdf_pdf, const Vec3& from,
                    const Vec3& from_normal, RayVisibility kinds, float travelled, bool catcher_path) const;
  /// What reaches the end of a shadow ray: 1, 0 when an opaque object that casts
  /// shadows is on it, or the product of the transparencies it passes (at most
  /// `transparent_hits` of them; Cycles' transparent shadows).
  Rgb shadow_transmittance(Ray ray, int transparent_hits, bool catcher_path) const;
  Rgb program_transparency(const Ray& ray, const Hit& hit, const SurfacePoint& sp) const;

  // The phases of one path (integrator/path_kernel.h, private to the engine) read the
  // scene, the settings and the queries above.
  template <unsigned kVariant>
  friend class PathKernel;

  const RenderScene& scene_;
  RenderSettings settings_;
  const LpeAutomaton* classifier_;
  TraceFunction trace_function_;
};

}  // namespace strata
