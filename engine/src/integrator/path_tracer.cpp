// Path tracing kernel (see integrator/path_tracer.h).
#include "strata/integrator/path_tracer.h"

#include <array>
#include <bit>
#include <cmath>
#include <optional>
#include <utility>

#include "strata/bsdf/microfacet_normal_map.h"
#include "strata/core/deferred.h"
#include "strata/bsdf/microfacet_walk.h"
#include "strata/integrator/kernel_variant.h"
#include "strata/math/frame.h"
#include "strata/scene/shading.h"
#include "strata/scene/shadow_terminator.h"
#include "strata/math/ray_offset.h"
#include "strata/math/sampling.h"
#include "strata/scene/surface_point.h"

namespace strata {

namespace {

/// How a path's light after its first bounce is shared among Cycles' Diffuse, Glossy
/// and Transmission passes, per channel: each closure type's part of the BSDF's value
/// in the sampled direction (Cycles' bsdf_eval_pass_diffuse_weight); all to the
/// sampled lobe's family after a delta lobe, or for light sampled at the first vertex
/// (split there by the BsdfEval's own components).
struct PassSplit {
  Rgb diffuse{0.0f}, glossy{0.0f}, transmission{0.0f};
  /// Bit f (kDiffuseDirect, kGlossyDirect, kTransmissionDirect): that share is not
  /// zero, so only those passes are added to.
  std::uint32_t families = 0;

  static PassSplit only(int family) {
    const auto share = [family](int f) { return Rgb(family == f ? 1.0f : 0.0f); };
    return {share(kDiffuseDirect), share(kGlossyDirect), share(kTransmissionDirect), 1u << family};
  }
  static PassSplit of(const Rgb& diffuse, const Rgb& glossy, const Rgb& transmission) {
    const Rgb total = diffuse + glossy + transmission;
    PassSplit p;
    for (int c = 0; c < 3; ++c)
      if (total[c] > 0) {
        p.diffuse[c] = diffuse[c] / total[c];
        p.glossy[c] = glossy[c] / total[c];
        p.transmission[c] = transmission[c] / total[c];
      }
    p.families = (is_black(p.diffuse) ? 0u : 1u << kDiffuseDirect) | (is_black(p.glossy) ? 0u : 1u << kGlossyDirect) |
                 (is_black(p.transmission) ? 0u : 1u << kTransmissionDirect);
    return p;
  }
};

/// Where a path's light goes: Combined; when classifying, every path-class pass
/// whose expression accepts the path's events followed by the light's own event;
/// when splitting, the Cycles-compatible pass of the path's first bounce.
template <bool kClassify, bool kSplit>
struct Contributions {
  Rgb combined{0.0f};
  const LpeAutomaton* lpe;
  std::span<Rgb> classes;
  PathResult* result;  ///< its light and light_added, when splitting
  /// After a shadow catcher split, and on catcher paths: light goes to Combined only
  /// (Cycles writes no light passes for it).
  bool caught = false;

  /// `scatters`: scattering events before the light's event; `split`: how the first
  /// vertex shares it among the Cycles pass families.
  void add(const Rgb& value, std::int32_t state, PathSymbol terminal, int scatters, const PassSplit& split) {
    combined += value;
    if (caught) return;
    if constexpr (kClassify) {
      if (state != LpeAutomaton::kDeadState)
        for (RuleMask m = lpe->accepted(lpe->advance(state, terminal)); m; m &= m - 1)
          classes[std::size_t(std::countr_zero(m))] += value;
    }
    if constexpr (kSplit) {
      if (scatters == 0) {
        const int k = terminal == kSymbolBackground ? kEnvironment : kEmit;
        result->light[k] += value;
        result->light_added |= 1u << k;
        return;
      }
      // The film divides the pixel's sum by the pixel's sum of the lobe's Color, as
      // Cycles does, so (Direct + Indirect) x Color gives the light back exactly.
      const int indirect = scatters == 1 ? 0 : 1;  // each Indirect follows its Direct
      if (split.families & (1u << kDiffuseDirect)) result->light[kDiffuseDirect + indirect] += value * split.diffuse;
      if (split.families & (1u << kGlossyDirect)) result->light[kGlossyDirect + indirect] += value * split.glossy;
      if (split.families & (1u << kTransmissionDirect))
        result->light[kTransmissionDirect + indirect] += value * split.transmission;
      result->light_added |= split.families << indirect;
    }
  }
};

/// The Cycles pass family of a scattering event.
int lobe_family(Scatter s, bool transmission) {
  if (s == Scatter::Diffuse) return kDiffuseDirect;
  return transmission ? kTransmissionDirect : kGlossyDirect;
}

/// Whether a BSDF ray of `kinds` (a camera ray: kRayCamera) may hit a lamp: Cycles'
/// lights_intersect and shade_light.
bool hit_by(const Light& l, RayVisibility kinds) {
  return sees(l.visibility, kinds) && (kinds == kRayCamera || l.use_mis);
}

/// Whether a lamp lights a path: catcher paths see only the lamps marked Shadow Catcher.
bool lights_path(const Light& l, bool catcher_path) { return !catcher_path || l.is_shadow_catcher; }

constexpr RayVisibility kLobeFamilies = kRayDiffuse | kRayGlossy | kRayTransmission;

}  // namespace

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
    const SurfacePoint sp = m.textured_weights ? make_surface_point<true>(scene_, ray, hit)
                                               : make_surface_point<false>(scene_, ray, hit);
    const Rgb transparency =
        m.textured_weights ? surface_masks_at(scene_.textures(), m, sp.u, sp.v, UvFootprint{}).transparency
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
  constexpr bool kClassify = kVariant & kKernelClassify, kSplit = kVariant & kKernelSplitLight;
  constexpr bool kFirstHit = kVariant & kKernelFirstHit, kDetail = kVariant & kKernelSurfaceDetail;
  constexpr bool kDielectrics = kVariant & kKernelDielectrics;
  const SceneFeatures& features = scene_.features();
  const LightSampler& lights = scene_.lights();
  PathResult result;
  const bool catcher_path = start.catcher_path;
  Contributions<kClassify, kSplit> L{Rgb(0.0f), classifier_, classes, &result, catcher_path};
  std::int32_t state = kClassify ? classifier_->start() : LpeAutomaton::kDeadState;  // events so far
  Rgb beta = start.beta;
  bool from_camera = true;
  bool skip_mis = true;  // the ray came from the camera or a delta lobe: no light sample could make it
  float bsdf_pdf = 0;    // solid-angle pdf of the BSDF sample that made `ray`
  float min_ray_pdf = std::numeric_limits<float>::infinity();  // the least of the non-delta ones so far
  Vec3 prev_p, prev_n;   // the vertex that made `ray` and its light-selection normal, as NEE saw them
  int bounces = 0, diffuse_bounces = 0, glossy_bounces = 0, transmission_bounces = 0;
  // What the ray is, for the objects and the lamps it may see (scene/ray_visibility.h).
  RayVisibility object_kind = kRayCamera, lamp_kinds = kRayCamera;
  // Surfaces passed straight through (Transparent BSDF, alpha): they are no bounce and
  // no path event; `travelled` is the way since the last scatter, for MIS.
  int transparent_bounces = start.transparent_bounces;
  float travelled = 0;
  bool first_hit_written = false;  // data passes: the first hit at least half opaque, as Cycles
  // Cycles' transparent sum: what the camera's paths carry to a transparent film's
  // world and into holdouts; alpha is 1 minus it.
  float transparent_sum = 0;
  // Cycles' PATH_RAY_TRANSPARENT_BACKGROUND: the camera's paths, through transparent
  // surfaces and, with Film > Transparent Glass, through smooth enough glass.
  bool transparent_background = true;
  const float glass_threshold = settings_.film_transparent && settings_.film_transparent_glass
                                    ? settings_.film_transparent_roughness * settings_.film_transparent_roughness
                                    : -1.0f;
  PassSplit first_split = PassSplit::only(kDiffuseDirect);
  // The base of the random-walk lobes' per-vertex streams (WalkRandom::at_vertex),
  // uniform over the paths: a hash of the first vertex's roulette pair, which
  // Russian roulette never draws (it starts after the first bounce). Drawn at the
  // path's first random-walk vertex.
  std::optional<std::uint32_t> walk_base;

  for (;;) {
    Hit hit;
    ++rays;
    const bool found = scene_.accel().intersect(ray, hit, ray_mask(object_kind, catcher_path));
    const float t_end = found ? hit.t : ray.tmax;
    if (features.has_intersectable_lights)
      L.add(beta * lamps_crossed(ray, t_end, skip_mis, bsdf_pdf, prev_p, prev_n, lamp_kinds, travelled, catcher_path),
            state, kSymbolLamp, bounces, first_split);

    if (!found) {
      if (features.has_shadow_catcher && bounces == 0) result.catcher.backdrop += beta * scene_.background();
      if (transparent_background && settings_.film_transparent) {
        transparent_sum += (beta.x + beta.y + beta.z) / 3.0f;
        // Cycles still writes the world into Env behind a transparent film.
        if constexpr (kSplit) {
          result.light[kEnvironment] += scene_.background();
          result.light_added |= 1u << kEnvironment;
        }
      } else {
        L.add(beta * scene_.background(), state, kSymbolBackground, bounces, first_split);
      }
      if (features.has_distant_lights) {
        for (std::uint32_t index : lights.distant()) {
          if (!hit_by(lights.lights()[index], lamp_kinds) || !lights_path(lights.lights()[index], catcher_path))
            continue;
          const auto sun = lights.lights()[index].eval_distant(ray.direction);
          if (!sun) continue;
          const float w =
              skip_mis ? 1.0f : power_heuristic(bsdf_pdf, lights.pmf(prev_p, prev_n, index) * sun->pdf);
          L.add(beta * sun->radiance * w, state, kSymbolLamp, bounces, first_split);
        }
      }
      break;
    }

    const SurfacePoint sp = make_surface_point<kDetail>(scene_, ray, hit);
    // Cycles' shadow catcher split: where a camera path (through transparent surfaces)
    // meets a catcher that is no holdout, the matte ends, seeing the catcher as
    // transparent; the path goes on for Combined, and trace() starts the catcher path.
    if (features.has_shadow_catcher && !L.caught && transparent_background && sp.instance->is_shadow_catcher &&
        !sp.instance->is_holdout) {
      L.caught = true;
      CatcherResult& c = result.catcher;
      c.caught = true;
      c.matte = L.combined;
      c.matte_alpha = std::clamp(1.0f - transparent_sum - (beta.x + beta.y + beta.z) / 3.0f, 0.0f, 1.0f);
      c.backdrop += beta * scene_.background();
      if (kSplit && !settings_.film_transparent) {  // Cycles' Env: the world behind the catcher, on an opaque film
        result.light[kEnvironment] += beta * scene_.background();
        result.light_added |= 1u << kEnvironment;
      }
      if (split) *split = CatcherSplit{ray, beta, transparent_bounces, rng};
    }
    const RenderMaterial& mat = *sp.material;
    // The vertex's random numbers: a surface passed straight through has its own.
    const auto vertex = std::uint32_t(bounces + transparent_bounces);
    const Vec3 wo = -ray.direction;
    // Cycles' Filter Glossy: after a blurry bounce (a BSDF pdf below blur_glossy), the
    // glossy closures are rougher, for the light sample and the BSDF sample alike.
    const float blur_alpha = settings_.blur_glossy > 0 && min_ray_pdf < settings_.blur_glossy &&
                                     (mat.bsdf.has_reflection_lobes() || mat.bsdf.has_transmission_lobes())
                                 ? 0.5f * std::sqrt(1.0f - min_ray_pdf / settings_.blur_glossy)
                                 : 0.0f;
    // Textured and blurred materials build their BSDF here; the others use the prebuilt one.
    // (Deferred: a Bsdf is ~1 KB, and zeroing unused ones on every bounce showed in profiles)
    Deferred<Bsdf> textured;
    const Bsdf* material_bsdf = &mat.bsdf;
    if (kDetail && mat.textured())
      material_bsdf =
          &textured.emplace(material_bsdf_at(scene_.textures(), mat, sp.u, sp.v, sp.uv_footprint, blur_alpha));
    else if (blur_alpha > 0)
      material_bsdf = &textured.emplace(build_bsdf(mat.closures, blur_alpha));
    // What passes through and what is held out, here (a textured Mix Fac or Alpha).
    const SurfaceMasks masks = kDetail && mat.textured_weights
                                   ? surface_masks_at(scene_.textures(), mat, sp.u, sp.v, sp.uv_footprint)
                                   : SurfaceMasks{mat.transparency, mat.holdout};
    const Rgb& transparency = masks.transparency;
    // Cycles' pass_alpha_threshold (0.5): data passes come from the first surface the
    // camera sees that is at least half opaque.
    const bool first_hit = from_camera && !first_hit_written &&
                           (transparency.x + transparency.y + transparency.z) / 3.0f <= 0.5f;
    if (kFirstHit && first_hit) {
      first_hit_written = true;
      FirstHit& f = result.first;
      f.depth = scene_.camera().view_depth(sp.p);
      f.normal = sp.ns;
      f.u = sp.u;
      f.v = sp.v;
      f.uv_valid = 1;
      f.object_index = sp.instance->pass_index;
      f.material_index = mat.pass_index;
    }

    // Holdout (Cycles' integrate_surface_holdout): on the camera's paths only (through
    // transparent surfaces too), the held-out part ends there, black and transparent in
    // alpha. A holdout object keeps only its transparency, passed straight through.
    if (features.has_holdout && transparent_background) {
      const bool object_holdout = sp.instance->is_holdout;
      const Rgb held = object_holdout ? max(Rgb(1.0f) - transparency, Rgb(0.0f)) : min(masks.holdout, Rgb(1.0f));
      transparent_sum += (beta.x * held.x + beta.y * held.y + beta.z * held.z) / 3.0f;
      beta *= Rgb(1.0f) - held;
      if (is_black(beta)) break;
      if (object_holdout) {
        if (transparent_bounces >= settings_.transparent_max_bounces) break;
        ++transparent_bounces;
        travelled += hit.t;
        const Vec3 side = dot(ray.direction, sp.ng) > 0 ? sp.ng : -sp.ng;
        ray = Ray{offset_ray_origin(sp.p, sp.p_error, side), ray.direction, 0.0f, ray.tmax - hit.t};
        continue;
      }
    }

    // Emission of the surface hit, weighted against next-event estimation.
    if (!is_black(mat.emission)) {
      float w = 1.0f;
      if (!skip_mis) {
        const float cos_l = std::abs(dot(sp.ng, wo));
        // The triangle's area as NEE samples it (a triangle too small or too large to
        // be sampled is no emitter: pdf 0).
        const std::uint32_t emitter = scene_.emitter_of(hit.instance, hit.primitive);
        const float light_pdf = emitter != LightTree::kNone && cos_l > 0
                                    ? lights.pmf(prev_p, prev_n, emitter) * (travelled + hit.t) * (travelled + hit.t) /
                                          (lights.triangle_of(emitter).area * cos_l)
                                    : 0.0f;
        w = power_heuristic(bsdf_pdf, light_pdf);
      }
      L.add(beta * mat.emission * w, state, kSymbolObjectEmission, bounces, first_split);
    }

    // Transparency: the path goes straight on with probability the mean transparency,
    // weighted so that it carries the transparency, and scatters otherwise; also past
    // the bounce limits (Cycles' terminate-after-transparent), up to its own limit.
    if (features.has_transparency && !is_black(transparency)) {
      const float pass = std::min(1.0f, (transparency.x + transparency.y + transparency.z) / 3.0f);
      if (rng.at(vertex, PathSlot::LobeChoice).y < pass) {
        if (transparent_bounces >= settings_.transparent_max_bounces) break;
        ++transparent_bounces;
        beta *= transparency / pass;
        travelled += hit.t;
        const Vec3 side = dot(ray.direction, sp.ng) > 0 ? sp.ng : -sp.ng;
        ray = Ray{offset_ray_origin(sp.p, sp.p_error, side), ray.direction, 0.0f, ray.tmax - hit.t};
        continue;
      }
      beta = beta / (1.0f - pass);
    }

    // Bounce limits, as Cycles counts them: a vertex reached after more scatters than
    // allowed only contributes its emission.
    if (bounces > settings_.max_bounces || diffuse_bounces > settings_.diffuse_bounces ||
        glossy_bounces > settings_.glossy_bounces || transmission_bounces > settings_.transmission_bounces)
      break;
    if (material_bsdf->size() == 0) break;

    // Russian roulette as a weight window: a path whose throughput fell below
    // kRouletteThroughput survives with throughput / kRouletteThroughput and then
    // carries kRouletteThroughput; brighter paths always go on. Cycles' rule (survive
    // with sqrt(throughput) from the second bounce) ends bright paths too: against it
    // this gives 0.87-0.96 of the error x time on the bench scenes. It runs here, after
    // the light this vertex's ray found (emission, lamps, the world) was added, as
    // Cycles does: before tracing the ray, it also ended the light a dim lobe's own
    // sample reaches, whose MIS weight is near 1 (a clearcoat's highlight of the
    // lamp had 5x Cycles' variance in its Glossy Direct pass).
    if (const float carried = max_component(beta); bounces > 0 && carried < kRouletteThroughput) {
      const float survive = carried / kRouletteThroughput;
      if (!(rng.at_1d(vertex, PathSlot::Roulette) < survive)) break;
      beta = beta / survive;
    }

    // The BSDF, with eta inverted when the ray leaves a dielectric from inside.
    Deferred<Bsdf> exiting;
    const Bsdf* bsdf = material_bsdf;
    if (kDielectrics && !sp.front_face && mat.has_dielectric) {
      exiting.emplace(*material_bsdf).set_exiting(true);
      bsdf = &*exiting;
    }
    // Microfacet normal mapping: the lobes shade on a microsurface around the unmapped
    // normal (bsdf/microfacet_normal_map.h); nearly unperturbed points shade around it.
    // (Not with a random-walk lobe: its samples' weights are no density the facets could
    // reweigh.)
    const bool microfacet_map = kDetail && settings_.normal_map_mode == NormalMapMode::Microfacet && sp.normal_mapped &&
                                !bsdf->has_transmission_lobes() && !bsdf->has_stochastic_lobes();
    const Vec3 n_macro = microfacet_map && dot(sp.n_unmapped, wo) > 0 ? sp.n_unmapped : sp.ng;
    Deferred<MicrofacetNormalMap> facets;
    Deferred<Bsdf> defensive;  // the facets see their BSDF from many viewers: a copy keeps the flag
    if (microfacet_map && MicrofacetNormalMap::engages(*bsdf, n_macro, sp.n_mapped)) {
      const Bsdf* inner = bsdf;
      if (from_camera && bsdf->size() > 1) inner = &defensive.emplace(*bsdf).set_defensive_sampling(true);
      facets.emplace(*inner, n_macro, sp.n_mapped, wo);
    }
    // Cycles' bump shadowing of diffuse lobes on a mapped normal, measured against the
    // interpolated normal as Cycles measures it (against the facet's, a 12-segment
    // sphere came out up to 7 % darker than Cycles' towards the terminator).
    const bool bump_shadowing = kDetail && sp.normal_mapped && !microfacet_map;
    // This vertex's numbers for random walks, next-event eval first, as Cycles draws them.
    std::optional<WalkRandom> walk_stream;
    if (bsdf->has_stochastic_lobes()) {
      if (!walk_base) {
        const Point2 u = rng.at(0, PathSlot::Roulette);
        walk_base = walk_seed(std::bit_cast<std::uint32_t>(u.x), std::bit_cast<std::uint32_t>(u.y), 0x57a1u);
      }
      walk_stream = WalkRandom::at_vertex(*walk_base, vertex);
    }
    WalkRandom* const walk = walk_stream ? &*walk_stream : nullptr;
    // Diffuse and dielectric lobes shade around the shading normal, glossy and mirror
    // reflections around n_view (the consistent normal, when it is on: always facing the
    // viewer); each falls back to ng when the viewer is behind it.
    const Vec3 n_diffuse = microfacet_map ? n_macro : dot(sp.ns, wo) > 0 ? sp.ns : sp.ng;
    const Vec3 n_glossy = microfacet_map || !bsdf->has_reflection_lobes() ? n_diffuse
                          : dot(sp.n_view, wo) > 0                          ? sp.n_view
                                                                            : sp.ng;
    const Frame diffuse_frame = Frame::from_normal(n_diffuse);
    // Anisotropic reflection lobes align alpha_x with the material's tangent (Cycles').
    const ShadingFrames frames{diffuse_frame, kDetail && length_squared(sp.tangent) > 0 ? Frame::from_normal_and_tangent(n_glossy, sp.tangent)
                                              : n_glossy == n_diffuse ? diffuse_frame
                                                                      : Frame::from_normal(n_glossy)};
    // The closures' sample weights seen from wo, for every use at this vertex; Cycles'
    // defensive sampling at the camera vertex.
    const BsdfView view(*bsdf, frames, wo, from_camera);
    // Shadow terminator remedies of the object (smooth meshes only; not on mapped normals).
    const float terminator_cutoff = sp.normal_mapped ? 0.0f : sp.instance->terminator_cutoff;
    const float terminator_frequency = sp.normal_mapped ? 1.0f : sp.instance->terminator_frequency;
    if (kFirstHit && first_hit) {  // the Color passes, with glass split by Fresnel as Cycles splits it
      FirstHit& f = result.first;
      bsdf->split_colors(dot(n_diffuse, wo), f.diffuse_color, f.glossy_color, f.transmission_color);
    }

    // BSDF sampling.
    const auto sample_bsdf = [&] {
      // The facet pair (multiple scattering or facet, escape) is drawn only on the
      // microsurface, so other points keep their random numbers.
      const Point2 u_facet = facets ? rng.at(vertex, PathSlot::Facet) : Point2{};
      // The lobe is picked by a third dimension of the direction's Sobol points, so the
      // directions each lobe draws stay stratified (a separate pair made them a random
      // subset of a stratified set: 1.3-3.2x the Diffuse Direct variance of Cycles' on
      // Principled spheres). Cycles rescales the direction's own first number instead,
      // which stretches it by a per-sample factor where the lobe weights vary inside a
      // pixel (normal maps: 1.3x the error at 64 spp).
      // (One lobe and no facets: no choice, so the third number is not computed.)
      const Point3 u_bsdf = facets || bsdf->size() > 1 ? rng.at_3d(vertex, PathSlot::BsdfDirection) : [&] {
        const Point2 u = rng.at(vertex, PathSlot::BsdfDirection);
        return Point3{u.x, u.y, 0.5f};
      }();
      // Only dielectrics (choosing reflection or refraction) and the walks read it.
      const float u_choice = bsdf->has_transmission_lobes() || bsdf->has_stochastic_lobes()
                                 ? rng.at_1d(vertex, PathSlot::LobeChoice)
                                 : 0.5f;
      return facets ? facets->sample(u_facet, u_bsdf.z, u_bsdf.x, u_bsdf.y, u_choice)
                    : view.sample(u_bsdf.z, u_bsdf.x, u_bsdf.y, u_choice, walk);
    };
    // Next-event estimation: one emitter sample, MIS against BSDF sampling.
    std::optional<EmitterSample> es;
    if (features.has_lights && (facets || bsdf->has_non_delta())) {
      // One emitter needs no choice: its scramble is skipped (the Cornell box's lamp).
      const float u_select = lights.emitter_count() > 1 ? rng.at_1d(vertex, PathSlot::LightSelect) : 0.5f;
      const Point2 u = rng.at(vertex, PathSlot::LightPosition);
      es = lights.sample(sp.p, n_diffuse, u_select, u.x, u.y);
    }
    // The BSDF sample is drawn before the light sample is used: its work fills the
    // light sample's latency. A random walk's numbers come after NEE's eval, in Cycles' order.
    auto bs = walk ? decltype(sample_bsdf())() : sample_bsdf();
    // Cycles' per-emitter settings: the lobes its light serves, the bounces it lights.
    const EmitterRules rules = es ? lights.rules(es->emitter) : EmitterRules{};
    const RayVisibility families = rules.visibility & kLobeFamilies;
    if (es && es->sample.pdf > 0 && !is_black(es->sample.radiance) && families && bounces <= rules.max_bounces &&
        (!catcher_path || rules.is_shadow_catcher)) {
      const LightSample& s = es->sample;
      const float cos_d = dot(n_diffuse, s.wi), cos_s = dot(n_glossy, s.wi);
      const float cos_g = dot(sp.ng, s.wi);
      const bool above = cos_g > 0;
      // Near the terminator of a smooth mesh with a Geometry Offset, the shadow ray
      // starts on the smooth surface (scene/shadow_terminator.h), blended by the
      // cosines on wi's side of the shading normal, as Cycles blends them. That surface
      // lies on the vertex normals' side of the facet: a ray to the other side keeps
      // the facet's point (lifted, the ray into a closed glass mesh could pass outside
      // it and let the light through: a 9 % brighter rough-glass highlight)...
      const bool transmit_side = cos_d < 0;
      const float terminator = terminator_cutoff > 0 && transmit_side != sp.front_face
                                   ? terminator_offset_amount(std::abs(cos_d), transmit_side ? -cos_g : cos_g,
                                                              terminator_cutoff)
                                   : 0.0f;
      // ...and decides about light the facet hides but the shading normal sees.
      const bool shading_above = above || (terminator > 0 && cos_d > 0);
      // Elsewhere the lobes' normals must agree with the geometry on the side of wi.
      const bool agree = cos_d != 0 && cos_s != 0 && (cos_d > 0) == shading_above && (cos_s > 0) == shading_above;
      if (agree) {
        BsdfEval e = facets                        ? facets->eval(s.wi)
                     : families == kLobeFamilies ? view.eval(s.wi, walk)
                                                 : view.eval_families(s.wi, families, walk);
        if (facets && families != kLobeFamilies) {  // the microsurface's value is not split by lobe
          if (!(families & kRayDiffuse)) e.diffuse = Rgb(0.0f);
          if (!(families & kRayGlossy)) e.glossy = Rgb(0.0f);
          if (!(families & kRayTransmission)) e.transmission = Rgb(0.0f);
        }
        if (bump_shadowing) e.diffuse *= bump_shadowing_term(sp.n_unmapped, n_diffuse, s.wi);
        if (terminator_frequency > 1) e.diffuse *= terminator_shading_factor(cos_d, terminator_frequency);
        if (!is_black(e.total())) {
          Vec3 p_shadow = sp.p;
          if (terminator > 0) {
            const Vec3 smooth = sp.instance->to_world.point(
                smooth_surface_point(scene_.mesh(sp.instance->mesh), hit.primitive, hit.u, hit.v));
            p_shadow = sp.p + (smooth - sp.p) * terminator;
          }
          const Vec3 shadow_origin = offset_ray_origin(p_shadow, sp.p_error, shading_above ? sp.ng : -sp.ng);
          // Stop just short of the light's point, so the emitter itself never occludes.
          Ray shadow{shadow_origin, s.wi, 0.0f, std::numeric_limits<float>::infinity()};
          if (std::isfinite(s.distance)) shadow.tmax = length(s.point - shadow_origin) * 0.9999f;
          Rgb through(1.0f);
          if (rules.cast_shadow) {
            ++rays;
            through = shadow_transmittance(shadow, settings_.transparent_max_bounces - transparent_bounces, catcher_path);
          }
          if (!is_black(through)) {
            const float w = s.is_delta || !rules.use_mis ? 1.0f : power_heuristic(s.pdf, e.pdf);
            const Rgb scale = beta * through * s.radiance * (w / s.pdf);
            const PathSymbol emitter = es->emitter < lights.lights().size() ? kSymbolLamp : kSymbolObjectEmission;
            const bool transmit = !shading_above;
            const auto advanced = [&](Scatter sc) {
              if constexpr (kClassify) return classifier_->advance(state, scatter_symbol(transmit, sc));
              return LpeAutomaton::kDeadState;
            };
            const auto family = [&](Scatter sc) {
              return from_camera ? PassSplit::only(lobe_family(sc, transmit)) : first_split;
            };
            if (!is_black(e.diffuse))
              L.add(e.diffuse * scale, advanced(Scatter::Diffuse), emitter, bounces + 1, family(Scatter::Diffuse));
            if (!is_black(e.glossy))
              L.add(e.glossy * scale, advanced(Scatter::Glossy), emitter, bounces + 1, family(Scatter::Glossy));
            if (!is_black(e.transmission))
              L.add(e.transmission * scale, advanced(Scatter::Glossy), emitter, bounces + 1,
                    family(Scatter::Glossy));
          }
        }
      }
    }

    if (walk) bs = sample_bsdf();
    if (!bs || is_black(bs->weight)) break;
    const Vec3 wi = normalize(bs->wi);
    const bool transmit = bs->transmission;
    if ((dot(sp.ng, wi) > 0) == transmit) break;  // the geometry disagrees with the shading frame
    // The first vertex's pass split needs the lobes' values in wi, as does a diffuse
    // value scaled apart from its pdf (Cycles' bump shadowing and shading offset).
    const bool split_here = kSplit && from_camera && !bs->delta && (facets || bsdf->size() > 1);
    const bool scaled = (bump_shadowing || terminator_frequency > 1) && !bs->delta;
    if (split_here || scaled) {
      const BsdfEval e = bs->value ? *bs->value : facets ? facets->eval(wi) : view.eval(wi);
      const float diffuse_factor = scaled ? (bump_shadowing ? bump_shadowing_term(sp.n_unmapped, n_diffuse, wi) : 1.0f) *
                                                terminator_shading_factor(dot(n_diffuse, wi), terminator_frequency)
                                          : 1.0f;
      if (split_here) first_split = PassSplit::of(e.diffuse * diffuse_factor, e.glossy, e.transmission);
      if (scaled) {
        // The sample's own value (a random walk's is not its eval: another estimate of
        // another expectation) less what the factor takes from the diffuse lobes'.
        if (!(bs->pdf > 0)) break;
        const Rgb w = bs->weight - e.diffuse * ((1.0f - diffuse_factor) / bs->pdf);
        if (is_black(w)) break;
        beta *= max(w, Rgb(0.0f));
      } else {
        beta *= bs->weight;
      }
    } else {
      beta *= bs->weight;
    }
    bsdf_pdf = bs->pdf;
    if (!bs->delta) min_ray_pdf = std::min(min_ray_pdf, bs->pdf);
    skip_mis = bs->delta;
    prev_p = sp.p;
    prev_n = n_diffuse;
    ++bounces;
    if (bs->scatter == Scatter::Diffuse)
      ++diffuse_bounces;
    else if (transmit)
      ++transmission_bounces;
    else
      ++glossy_bounces;
    travelled = 0;
    transparent_background = transparent_background && transmit && bs->scatter != Scatter::Diffuse &&
                             bs->roughness_squared <= glass_threshold;
    object_kind = object_ray_kind(bs->scatter, transmit);
    lamp_kinds = lamp_ray_kinds(bs->scatter, transmit);
    if constexpr (kClassify) state = classifier_->advance(state, scatter_symbol(transmit, bs->scatter));
    if (kSplit && from_camera && !split_here) first_split = PassSplit::only(lobe_family(bs->scatter, transmit));
    from_camera = false;

    ray = Ray{offset_ray_origin(sp.p, sp.p_error, transmit ? -sp.ng : sp.ng), wi, 0.0f, std::numeric_limits<float>::infinity()};
  }
  result.radiance = L.combined;
  // (Holdouts are transparent in alpha also without Film > Transparent, as in Cycles.)
  if (transparent_sum > 0) result.alpha = std::clamp(1.0f - transparent_sum, 0.0f, 1.0f);
  if (features.has_shadow_catcher && !result.catcher.caught) {
    result.catcher.matte = result.radiance;
    result.catcher.matte_alpha = result.alpha;
  }
  return result;
}

}  // namespace strata
