// Path tracing kernel (see integrator/path_tracer.h): the variant table, the split of
// a camera path into its catcher path, and the two queries every variant shares. The
// per-vertex phases are in integrator/path_kernel.h.
#include "strata/integrator/path_tracer.h"

#include <array>
#include <cmath>
#include <optional>
#include <utility>

#include "integrator/lamp_visibility.h"
#include "integrator/path_kernel.h"
#include "strata/scene/program_shading.h"
#include "strata/integrator/kernel_variant.h"
#include "strata/math/ray_offset.h"
#include "strata/math/sampling.h"
#include "strata/scene/shading.h"
#include "strata/scene/surface_point.h"

namespace strata {

PathTracer::PathTracer(const RenderScene& scene, const RenderSettings& settings, const LpeAutomaton* classifier,
                       unsigned variant)
    : scene_(scene), settings_(settings), classifier_(classifier), trace_function_(variant_function(variant)) {}

PathTracer::TraceFunction PathTracer::variant_function(unsigned variant) {
  static constexpr auto table = []<std::size_t... V>(std::index_sequence<V...>) {
    return std::array<TraceFunction, sizeof...(V)>{&PathTracer::trace_impl<unsigned(V)>...};
  }(std::make_index_sequence<kKernelVariants>{});
  return table.at(variant);
}

PathResult PathTracer::trace(Ray ray, SampleStream& rng, std::uint64_t& rays, std::span<Rgb> classes) const {
  std::optional<CatcherSplit> split;
  PathResult r = (this->*trace_function_)(ray, rng, rays, classes, PathStart{}, &split);
  if (split) {
    // The catcher path, from the split with the camera path's state and numbers.
    const PathStart start{split->beta, split->transparent_bounces, true};
    r.catcher.catcher = (this->*trace_function_)(split->ray, split->rng, rays, {}, start, nullptr).radiance;
  }
  return r;
}

Rgb PathTracer::lamps_crossed(const Ray& ray, float t_end, bool unweighted, float bsdf_pdf, const Vec3& from,
                              const Vec3& from_normal, RayVisibility kinds, float travelled,
                              bool catcher_path) const {
  Rgb sum(0.0f);
  const LightSampler& ls = scene_.lights();
  // The segment seen from `from`, so that a lamp's pdf is next-event estimation's.
  Ray back = ray;
  if (travelled > 0) {
    back.origin = ray.origin - ray.direction * travelled;
    back.tmin = ray.tmin + travelled;
    t_end += travelled;
  }
  ls.lamp_bvh().for_each_candidate(back, t_end, [&](std::uint32_t index) {
    const Light& lamp = ls.lights()[index];
    if (!hit_by(lamp, kinds) || !lights_path(lamp, catcher_path)) return;
    const auto hit = lamp.intersect(back, t_end);
    if (!hit) return;
    const float w = unweighted ? 1.0f : power_heuristic(bsdf_pdf, ls.pmf(from, from_normal, index) * hit->pdf);
    sum += hit->radiance * w;
  });
  return sum;
}

/// What a programmed surface lets through to a shadow ray (Light Path: Is Shadow Ray).
Rgb PathTracer::program_transparency(const Ray& ray, const Hit& hit, const SurfacePoint& sp) const {
  ShaderGlobals g = shader_globals_at(scene_, ray, hit, sp);
  g.path_flags = kPathShadow;
  ProgramShading shaded;
  run_material_program(*sp.material->program, g, shaded);
  return shaded.masks.transparency;
}

Rgb PathTracer::shadow_transmittance(Ray ray, int transparent_hits, bool catcher_path) const {
  const unsigned mask = ray_mask(kRayShadow, catcher_path);
  if (!scene_.features().has_transparency) return Rgb(scene_.accel().occluded(ray, mask) ? 0.0f : 1.0f);
  Rgb through(1.0f);
  for (int hits = 0;; ++hits) {
    Hit hit;
    if (!scene_.accel().intersect(ray, hit, mask)) return through;
    const RenderMaterial& m = scene_.material_of(scene_.instance(hit.instance), hit.primitive);
    if (is_black(m.transparency) || hits >= transparent_hits) return Rgb(0.0f);
    // On past the surface: from its far side, the rest of the way.
    const bool varies = m.textured_weights || m.program;
    const SurfacePoint sp = varies ? make_surface_point<true>(scene_, ray, hit)
                                   : make_surface_point<false>(scene_, ray, hit);
    const Rgb transparency =
        m.program          ? program_transparency(ray, hit, sp)
        : m.textured_weights ? surface_masks_at(scene_.textures(), m, sp.u, sp.v, UvFootprint{}).transparency
                             : m.transparency;
    if (is_black(transparency)) return Rgb(0.0f);
    through *= transparency;
    const Vec3 origin = offset_ray_origin(sp.p, sp.p_error, dot(ray.direction, sp.ng) > 0 ? sp.ng : -sp.ng);
    ray.tmax = std::isfinite(ray.tmax) ? std::max(0.0f, ray.tmax - length(origin - ray.origin)) : ray.tmax;
    ray.origin = origin;
    ray.tmin = 0;
  }
}

template <unsigned kVariant>
PathResult PathTracer::trace_impl(Ray ray, SampleStream& rng, std::uint64_t& rays, std::span<Rgb> classes,
                                  const PathStart& start, std::optional<CatcherSplit>* split) const {
  PathResult result;
  PathKernel<kVariant>(*this, rng, rays, classes, start, split, result).trace(ray);
  return result;
}

}  // namespace strata
