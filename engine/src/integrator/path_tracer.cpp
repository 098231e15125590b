// Path tracing kernel (see integrator/path_tracer.h).
#include "strata/integrator/path_tracer.h"

#include <bit>
#include <cmath>

#include "strata/math/frame.h"
#include "strata/math/ray_offset.h"
#include "strata/math/sampling.h"
#include "strata/scene/surface_point.h"

namespace strata {

namespace {

/// Where a path's light goes: Combined; when classifying, every path-class pass
/// whose expression accepts the path's events followed by the light's own event;
/// when splitting, the Cycles-compatible pass of the path's first bounce.
template <bool kClassify, bool kSplit>
struct Contributions {
  Rgb combined{0.0f};
  const LpeAutomaton* lpe;
  std::span<Rgb> classes;
  std::array<Rgb, kCyclesLightCount>* light;
  int first_lobe = kDiffuseDirect;  ///< kDiffuseDirect, kGlossyDirect or kTransmissionDirect
  Rgb first_color{1.0f};            ///< the first hit's colour of that lobe type

  /// `scatters`: scattering events on the path before the light's event.
  void add(const Rgb& value, std::int32_t state, PathSymbol terminal, int scatters) {
    combined += value;
    if constexpr (kClassify) {
      if (state != LpeAutomaton::kDeadState)
        for (RuleMask m = lpe->accepted(lpe->advance(state, terminal)); m; m &= m - 1)
          classes[std::size_t(std::countr_zero(m))] += value;
    }
    if constexpr (kSplit) {
      if (scatters == 0) {
        (*light)[terminal == kSymbolBackground ? kEnvironment : kEmit] += value;
        return;
      }
      const auto divide = [](float a, float b) { return b != 0 ? a / b : 0.0f; };
      const Rgb v{divide(value.x, first_color.x), divide(value.y, first_color.y), divide(value.z, first_color.z)};
      (*light)[first_lobe + (scatters == 1 ? 0 : 1)] += v;
    }
  }
};

}  // namespace

PathTracer::PathTracer(const RenderScene& scene, const RenderSettings& settings, const LpeAutomaton* classifier,
                       bool split_light)
    : scene_(scene), settings_(settings), classifier_(classifier), split_light_(split_light) {}

PathResult PathTracer::trace(Ray ray, Pcg32& rng, std::uint64_t& rays, std::span<Rgb> classes) const {
  const bool classify = classifier_ && !classes.empty();
  if (classify) {
    return split_light_ ? trace_impl<true, true>(ray, rng, rays, classes)
                        : trace_impl<true, false>(ray, rng, rays, classes);
  }
  return split_light_ ? trace_impl<false, true>(ray, rng, rays, classes)
                      : trace_impl<false, false>(ray, rng, rays, classes);
}

Rgb PathTracer::lamps_crossed(const Ray& ray, float t_end, bool from_camera, float bsdf_pdf) const {
  Rgb sum(0.0f);
  const LightSampler& ls = scene_.lights();
  for (std::uint32_t index : ls.intersectable()) {
    const auto hit = ls.lights()[index].intersect(ray, t_end);
    if (!hit) continue;
    const float w = from_camera ? 1.0f : power_heuristic(bsdf_pdf, ls.light_pmf(index) * hit->pdf);
    sum += hit->radiance * w;
  }
  return sum;
}

template <bool kClassify, bool kSplit>
PathResult PathTracer::trace_impl(Ray ray, Pcg32& rng, std::uint64_t& rays, std::span<Rgb> classes) const {
  const SceneFeatures& features = scene_.features();
  const LightSampler& lights = scene_.lights();
  PathResult result;
  Contributions<kClassify, kSplit> L{Rgb(0.0f), classifier_, classes, &result.light};
  std::int32_t state = kClassify ? classifier_->start() : LpeAutomaton::kDeadState;  // events so far
  Rgb beta(1.0f);
  bool from_camera = true;
  float bsdf_pdf = 0;  // solid-angle pdf of the BSDF sample that made `ray`
  int bounces = 0, diffuse_bounces = 0;

  for (;;) {
    Hit hit;
    ++rays;
    const bool found = scene_.accel().intersect(ray, hit);
    const float t_end = found ? hit.t : ray.tmax;
    if (features.has_intersectable_lights) L.add(beta * lamps_crossed(ray, t_end, from_camera, bsdf_pdf), state, kSymbolLamp, bounces);

    if (!found) {
      if (from_camera && settings_.film_transparent) {
        result.alpha = 0;
        // Cycles still writes the world into Env behind a transparent film.
        if constexpr (kSplit) result.light[kEnvironment] += scene_.background();
      } else {
        L.add(beta * scene_.background(), state, kSymbolBackground, bounces);
      }
      if (features.has_distant_lights) {
        for (std::uint32_t index : lights.distant()) {
          const auto sun = lights.lights()[index].eval_distant(ray.direction);
          if (!sun) continue;
          const float w = from_camera ? 1.0f : power_heuristic(bsdf_pdf, lights.light_pmf(index) * sun->pdf);
          L.add(beta * sun->radiance * w, state, kSymbolLamp, bounces);
        }
      }
      break;
    }

    const SurfacePoint sp = make_surface_point(scene_, ray, hit);
    const RenderMaterial& mat = *sp.material;
    const Vec3 wo = -ray.direction;
    if (from_camera) {
      FirstHit& f = result.first;
      f.depth = scene_.camera().view_depth(sp.p);
      f.normal = sp.ns;
      f.u = sp.u;
      f.v = sp.v;
      f.uv_valid = 1;
      f.object_index = sp.instance->pass_index;
      f.material_index = mat.pass_index;
      f.diffuse_color = mat.albedo;
      L.first_lobe = kDiffuseDirect;  // the one lobe there is
      L.first_color = mat.albedo;
    }

    // Emission of the surface hit, weighted against next-event estimation.
    if (!is_black(mat.emission)) {
      float w = 1.0f;
      if (!from_camera) {
        const float cos_l = std::abs(dot(sp.ng, wo));
        const float light_pdf =
            cos_l > 0 ? lights.triangle_pmf(mat.emission, sp.area) * hit.t * hit.t / (sp.area * cos_l) : 0.0f;
        w = power_heuristic(bsdf_pdf, light_pdf);
      }
      L.add(beta * mat.emission * w, state, kSymbolObjectEmission, bounces);
    }

    // Bounce limits, as Cycles counts them: a vertex reached after more scatters than
    // allowed only contributes its emission.
    if (bounces > settings_.max_bounces || diffuse_bounces > settings_.diffuse_bounces) break;
    if (is_black(mat.albedo)) break;

    const Vec3 origin = offset_ray_origin(sp.p, sp.ng);
    const Rgb f = mat.albedo * kInvPi;  // Lambertian
    // The vertex's event: the one lobe there is, diffuse reflection.
    if constexpr (kClassify) state = classifier_->advance(state, scatter_symbol(false, Scatter::Diffuse));

    // Next-event estimation: one emitter sample, MIS against BSDF sampling.
    if (features.has_lights) {
      const float u_select = rng.next_float(), u1 = rng.next_float(), u2 = rng.next_float();
      const auto es = lights.sample(sp.p, u_select, u1, u2);
      if (es && es->sample.pdf > 0) {
        const LightSample& s = es->sample;
        const float cos_s = dot(sp.ns, s.wi);
        if (cos_s > 0 && dot(sp.ng, s.wi) > 0 && !is_black(s.radiance)) {
          // Stop just short of the light's point, so the emitter itself never occludes.
          Ray shadow{origin, s.wi, 0.0f, std::numeric_limits<float>::infinity()};
          if (std::isfinite(s.distance)) shadow.tmax = length(s.point - origin) * 0.9999f;
          ++rays;
          if (!scene_.accel().occluded(shadow)) {
            const float w = s.is_delta ? 1.0f : power_heuristic(s.pdf, cosine_hemisphere_pdf(cos_s));
            const PathSymbol emitter =
                es->emitter < lights.lights().size() ? kSymbolLamp : kSymbolObjectEmission;
            L.add(beta * f * s.radiance * (cos_s * w / s.pdf), state, emitter, bounces + 1);
          }
        }
      }
    }

    // BSDF sampling: cosine-weighted around the shading normal.
    const float u1 = rng.next_float(), u2 = rng.next_float();
    const Vec3 wi = Frame::from_normal(sp.ns).to_world(sample_cosine_hemisphere(u1, u2));
    const float cos_s = dot(sp.ns, wi);
    if (!(cos_s > 0) || !(dot(sp.ng, wi) > 0)) break;  // would leave below the surface
    beta *= mat.albedo;  // f cos / pdf for a Lambertian lobe sampled by its cosine
    bsdf_pdf = cosine_hemisphere_pdf(cos_s);
    from_camera = false;
    ++bounces;
    ++diffuse_bounces;

    if (bounces >= kRouletteStart) {
      const float survive = std::min(1.0f, max_component(beta));
      if (!(rng.next_float() < survive)) break;
      beta = beta / survive;
    }
    ray = Ray{origin, wi, 0.0f, std::numeric_limits<float>::infinity()};
  }
  result.radiance = L.combined;
  return result;
}

}  // namespace strata
