// One camera (or catcher) path of PathTracer, in the phases Cycles' integrator and
// pbrt-v4's PathIntegrator::Li are read in: the world and distant lights on a miss,
// lamps crossed, the shadow catcher split, holdouts, emission, transparency, the bounce
// limits and roulette, preparing the shading point, next-event estimation, and BSDF
// sampling. A class template over the kernel variant (integrator/kernel_variant.h),
// compiled into path_tracer.cpp only: its phases are inlined into one loop per variant,
// so the split costs no call and a variant without a feature tests nothing for it.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>

#include "integrator/lamp_visibility.h"
#include "integrator/pass_split.h"
#include "integrator/path_contributions.h"
#include "integrator/path_state.h"
#include "integrator/shading_point.h"
#include "strata/integrator/kernel_variant.h"
#include "strata/integrator/path_tracer.h"
#include "strata/math/frame.h"
#include "strata/math/ray_offset.h"
#include "strata/math/sampling.h"
#include "strata/scene/program_emitter.h"
#include "strata/scene/shading.h"
#include "strata/scene/shadow_terminator.h"
#include "strata/scene/surface_point.h"

namespace strata {

template <unsigned kVariant>
class PathKernel {
 public:
  /// Writes into `result`; see PathTracer::trace_impl for the other arguments.
  PathKernel(const PathTracer& tracer, SampleStream& rng, std::uint64_t& rays, std::span<Rgb> classes,
             const PathTracer::PathStart& start, std::optional<CatcherSplit>* split, PathResult& result)
      : tracer_(tracer),
        scene_(tracer.scene_),
        settings_(tracer.settings_),
        features_(tracer.scene_.features()),
        lights_(tracer.scene_.lights()),
        rng_(rng),
        rays_(rays),
        split_(split),
        result_(result),
        catcher_path_(start.catcher_path),
        glass_threshold_(settings_.film_transparent && settings_.film_transparent_glass
                             ? settings_.film_transparent_roughness * settings_.film_transparent_roughness
                             : -1.0f),
        light_{Rgb(0.0f), tracer.classifier_, classes, &result, start.catcher_path} {
    path_.lpe_state = kClassify ? tracer.classifier_->start() : LpeAutomaton::kDeadState;
    path_.beta = start.beta;
    path_.transparent_bounces = start.transparent_bounces;
  }

  /// The path from `ray` to its end.
  void trace(Ray ray) {
    for (;;) {
      Hit hit;
      ++rays_;
      const bool found = scene_.accel().intersect(ray, hit, ray_mask(path_.object_kind, catcher_path_));
      if (features_.has_intersectable_lights) add_lamps_crossed(ray, found ? hit.t : ray.tmax);
      if (!found) {
        add_world(ray);
        break;
      }
      SurfacePoint sp = make_surface_point<kDetail>(scene_, ray, hit);
      if (features_.has_shadow_catcher && meets_shadow_catcher(sp)) split_at_shadow_catcher(ray);
      const Next next = shade_surface(ray, hit, sp);
      if (next == Next::End) break;
    }
    finish();
  }

 private:
  static constexpr bool kClassify = kVariant & kKernelClassify, kSplit = kVariant & kKernelSplitLight;
  static constexpr bool kFirstHit = kVariant & kKernelFirstHit, kDetail = kVariant & kKernelSurfaceDetail;
  static constexpr bool kDielectrics = kVariant & kKernelDielectrics;
  static constexpr RayVisibility kLobeFamilies = kRayDiffuse | kRayGlossy | kRayTransmission;
  /// Paths carrying less (max throughput) face Russian roulette after every bounce.
  static constexpr float kRouletteThroughput = 0.25f;

  /// What a phase leaves the path to do: go on shading this vertex, follow the ray it
  /// set (a surface passed straight through, or the scattered ray), or end.
  enum class Next { Shade, FollowRay, End };

  // --- The ray's far end ----------------------------------------------------------

  /// Emission of lamps the ray crosses before `t_end` (lamps are transparent to rays).
  void add_lamps_crossed(const Ray& ray, float t_end) {
    const MisState& m = path_.mis;
    add(path_.beta * tracer_.lamps_crossed(ray, t_end, m.skip_mis, m.bsdf_pdf, m.prev_p, m.prev_n, path_.lamp_kinds,
                                           m.travelled, catcher_path_),
        path_.lpe_state, kSymbolLamp);
  }

  /// A ray that leaves the scene: the world (transparent on a transparent film) and the
  /// suns it points at.
  void add_world(const Ray& ray) {
    if (features_.has_shadow_catcher && path_.bounces.total == 0)
      result_.catcher.backdrop += path_.beta * scene_.background();
    if (path_.transparent_background && settings_.film_transparent) {
      path_.transparent_sum += (path_.beta.x + path_.beta.y + path_.beta.z) / 3.0f;
      // Cycles still writes the world into Env behind a transparent film.
      if constexpr (kSplit) add_environment(scene_.background());
    } else {
      add(path_.beta * scene_.background(), path_.lpe_state, kSymbolBackground);
    }
    if (features_.has_distant_lights) add_distant_lights(ray);
  }

  /// Suns, MIS-weighted against next-event estimation as lamps crossed are.
  void add_distant_lights(const Ray& ray) {
    const MisState& m = path_.mis;
    for (std::uint32_t index : lights_.distant()) {
      const Light& sun_lamp = lights_.lights()[index];
      if (!hit_by(sun_lamp, path_.lamp_kinds) || !lights_path(sun_lamp, catcher_path_)) continue;
      const auto sun = sun_lamp.eval_distant(ray.direction);
      if (!sun) continue;
      const float w =
          m.skip_mis ? 1.0f : power_heuristic(m.bsdf_pdf, lights_.pmf(m.prev_p, m.prev_n, index) * sun->pdf);
      add(path_.beta * sun->radiance * w, path_.lpe_state, kSymbolLamp);
    }
  }

  // --- Shadow catchers and holdouts -----------------------------------------------

  /// Cycles' shadow catcher split: where a camera path (through transparent surfaces)
  /// meets a catcher that is no holdout, the matte ends there.
  bool meets_shadow_catcher(const SurfacePoint& sp) const {
    return !light_.caught && path_.transparent_background && sp.instance->is_shadow_catcher && !sp.instance->is_holdout;
  }

  /// The matte sees the catcher as transparent; the path goes on for Combined, and
  /// PathTracer::trace starts the catcher path from this ray.
  void split_at_shadow_catcher(const Ray& ray) {
    const Rgb& beta = path_.beta;
    light_.caught = true;
    CatcherResult& c = result_.catcher;
    c.caught = true;
    c.matte = light_.combined;
    c.matte_alpha = std::clamp(1.0f - path_.transparent_sum - (beta.x + beta.y + beta.z) / 3.0f, 0.0f, 1.0f);
    c.backdrop += beta * scene_.background();
    // Cycles' Env pass holds the world behind the catcher on an opaque film only.
    if (kSplit && !settings_.film_transparent) add_environment(beta * scene_.background());
    if (split_) *split_ = CatcherSplit{ray, beta, path_.transparent_bounces, rng_};
  }

  /// Cycles' integrate_surface_holdout: on the camera's paths only (through transparent
  /// surfaces too), the held-out part ends here, black and transparent in alpha. A
  /// holdout object keeps only its transparency, passed straight through.
  Next hold_out(Ray& ray, const Hit& hit, const SurfacePoint& sp, const SurfaceMasks& masks) {
    Rgb& beta = path_.beta;
    const bool object_holdout = sp.instance->is_holdout;
    const Rgb held = object_holdout ? max(Rgb(1.0f) - masks.transparency, Rgb(0.0f)) : min(masks.holdout, Rgb(1.0f));
    path_.transparent_sum += (beta.x * held.x + beta.y * held.y + beta.z * held.z) / 3.0f;
    beta *= Rgb(1.0f) - held;
    if (is_black(beta)) return Next::End;
    if (!object_holdout) return Next::Shade;
    return pass_straight_through(ray, hit, sp) ? Next::FollowRay : Next::End;
  }

  // --- The surface hit ------------------------------------------------------------

  /// Everything at a surface the ray hit, up to the ray that leaves it.
  Next shade_surface(Ray& ray, const Hit& hit, SurfacePoint& sp) {
    const RenderMaterial& mat = *sp.material;
    // The vertex's random numbers: a surface passed straight through has its own.
    const auto vertex = std::uint32_t(path_.bounces.total + path_.transparent_bounces);
    const Vec3 wo = -ray.direction;
    VertexStorage storage;  // default-initialised: nothing is zeroed (shading_point.h)
    const ProgramShading* shaded = kDetail && mat.program ? &run_program(ray, hit, sp, storage.program) : nullptr;
    const Bsdf* material_bsdf = material_bsdf_here(sp, shaded, storage.textured);
    // What passes through and what is held out, here (a textured Mix Fac or Alpha).
    const SurfaceMasks masks = shaded ? shaded->masks
                               : kDetail && mat.textured_weights
                                   ? surface_masks_at(scene_.textures(), mat, sp.u, sp.v, sp.uv_footprint)
                                   : SurfaceMasks{mat.transparency, mat.holdout};
    const Rgb& emission = shaded ? shaded->emission : mat.emission;
    const bool first_hit = is_first_hit(masks.transparency);
    if (kFirstHit && first_hit) write_first_hit(sp);
    if (features_.has_holdout && path_.transparent_background) {
      if (const Next next = hold_out(ray, hit, sp, masks); next != Next::Shade) return next;
    }
    if (!is_black(emission)) add_surface_emission(hit, sp, wo, emission);
    if (features_.has_transparency && !is_black(masks.transparency)) {
      if (const Next next = pass_through_transparency(ray, hit, sp, masks.transparency, vertex); next != Next::Shade)
        return next;
    }
    if (beyond_bounce_limits() || material_bsdf->size() == 0) return Next::End;
    if (!survives_roulette(vertex)) return Next::End;

    const ShadingPoint shading = prepare_shading(sp, *material_bsdf, wo, vertex, storage);
    if (kFirstHit && first_hit) {  // the Color passes, with glass split by Fresnel as Cycles splits it
      FirstHit& f = result_.first;
      shading.bsdf->split_colors(dot(shading.n_diffuse, wo), f.diffuse_color, f.glossy_color, f.transmission_color);
    }
    return scatter(ray, hit, sp, shading, vertex) ? Next::FollowRay : Next::End;
  }

  /// A material's shading program at this hit; its normal becomes the shading normal.
  const ProgramShading& run_program(const Ray& ray, const Hit& hit, SurfacePoint& sp,
                                    Deferred<ProgramShading>& storage) const {
    ShaderGlobals g = shader_globals_at(scene_, ray, hit, sp);
    add_path_state(g);
    ProgramShading& shaded = storage.emplace();
    run_material_program(*sp.material->program, g, shaded);
    if (shaded.has_normal) apply_program_normal(ray, shaded.normal, sp);
    return shaded;
  }

  /// Cycles' Light Path flags and depths of the ray that reached the hit.
  void add_path_state(ShaderGlobals& g) const {
    const BounceCounts& b = path_.bounces;
    g.ray_depth = float(b.total);
    g.diffuse_depth = float(b.diffuse);
    g.glossy_depth = float(b.glossy);
    g.transmission_depth = float(b.transmission);
    g.transparent_depth = float(path_.transparent_bounces);
    if (path_.from_camera) {
      g.path_flags = kPathCamera;
      return;
    }
    const bool singular = path_.mis.skip_mis;
    switch (path_.object_kind) {
      case kRayDiffuse: g.path_flags = kPathDiffuse | kPathReflect; break;
      case kRayGlossy: g.path_flags = (singular ? kPathSingular : kPathGlossy) | kPathReflect; break;
      case kRayTransmission: g.path_flags = (singular ? kPathSingular : kPathGlossy) | kPathTransmit; break;
      default: g.path_flags = 0; break;
    }
  }

  /// The material's BSDF at this point: programmed, textured and blurred materials
  /// build theirs into `textured`; the others share the prebuilt one.
  const Bsdf* material_bsdf_here(const SurfacePoint& sp, const ProgramShading* shaded,
                                 Deferred<Bsdf>& textured) const {
    const RenderMaterial& mat = *sp.material;
    // Cycles' Filter Glossy: after a blurry bounce (a BSDF pdf below blur_glossy), the
    // glossy closures are rougher, for the light sample and the BSDF sample alike.
    const float min_ray_pdf = path_.mis.min_ray_pdf;
    const float blur_alpha = settings_.blur_glossy > 0 && min_ray_pdf < settings_.blur_glossy &&
                                     (mat.bsdf.has_reflection_lobes() || mat.bsdf.has_transmission_lobes())
                                 ? 0.5f * std::sqrt(1.0f - min_ray_pdf / settings_.blur_glossy)
                                 : 0.0f;
    if (shaded) return &textured.emplace(build_bsdf(shaded->closures.data(), shaded->count, blur_alpha));
    if (kDetail && mat.textured())
      return &textured.emplace(material_bsdf_at(scene_.textures(), mat, sp.u, sp.v, sp.uv_footprint, blur_alpha));
    if (blur_alpha > 0) return &textured.emplace(build_bsdf(mat.closures, blur_alpha));
    return &mat.bsdf;
  }

  /// Cycles' pass_alpha_threshold (0.5): data passes come from the first surface the
  /// camera sees that is at least half opaque.
  bool is_first_hit(const Rgb& transparency) const {
    return path_.from_camera && !path_.first_hit_written &&
           (transparency.x + transparency.y + transparency.z) / 3.0f <= 0.5f;
  }

  void write_first_hit(const SurfacePoint& sp) {
    path_.first_hit_written = true;
    FirstHit& f = result_.first;
    f.depth = scene_.camera().view_depth(sp.p);
    f.normal = sp.ns;
    f.u = sp.u;
    f.v = sp.v;
    f.uv_valid = 1;
    f.object_index = sp.instance->pass_index;
    f.material_index = sp.material->pass_index;
  }

  /// Emission of the surface hit, weighted against next-event estimation.
  void add_surface_emission(const Hit& hit, const SurfacePoint& sp, const Vec3& wo, const Rgb& emission) {
    const MisState& m = path_.mis;
    float w = 1.0f;
    if (!m.skip_mis) {
      const float cos_l = std::abs(dot(sp.ng, wo));
      // The triangle's area as NEE samples it (a triangle too small or too large to
      // be sampled is no emitter: pdf 0).
      const std::uint32_t emitter = scene_.emitter_of(hit.instance, hit.primitive);
      const float distance = m.travelled + hit.t;
      const float light_pdf = emitter != LightTree::kNone && cos_l > 0
                                  ? lights_.pmf(m.prev_p, m.prev_n, emitter) * distance * distance /
                                        (lights_.triangle_of(emitter).area * cos_l)
                                  : 0.0f;
      w = power_heuristic(m.bsdf_pdf, light_pdf);
    }
    add(path_.beta * emission * w, path_.lpe_state, kSymbolObjectEmission);
  }

  /// Transparency: the path goes straight on with probability the mean transparency,
  /// weighted so that it carries the transparency, and scatters otherwise; also past
  /// the bounce limits (Cycles' terminate-after-transparent), up to its own limit.
  Next pass_through_transparency(Ray& ray, const Hit& hit, const SurfacePoint& sp, const Rgb& transparency,
                                 std::uint32_t vertex) {
    const float pass = std::min(1.0f, (transparency.x + transparency.y + transparency.z) / 3.0f);
    if (rng_.at(vertex, PathSlot::LobeChoice).y < pass) {
      if (!pass_straight_through(ray, hit, sp)) return Next::End;
      path_.beta *= transparency / pass;
      return Next::FollowRay;
    }
    path_.beta = path_.beta / (1.0f - pass);
    return Next::Shade;
  }

  /// Sets `ray` to go on past the surface, from its far side: no bounce and no path
  /// event. False once the path has passed its limit of such surfaces.
  bool pass_straight_through(Ray& ray, const Hit& hit, const SurfacePoint& sp) {
    if (path_.transparent_bounces >= settings_.transparent_max_bounces) return false;
    ++path_.transparent_bounces;
    path_.mis.travelled += hit.t;
    const Vec3 side = dot(ray.direction, sp.ng) > 0 ? sp.ng : -sp.ng;
    ray = Ray{offset_ray_origin(sp.p, sp.p_error, side), ray.direction, 0.0f, ray.tmax - hit.t};
    return true;
  }

  /// Bounce limits, as Cycles counts them: a vertex reached after more scatters than
  /// allowed only contributes its emission.
  bool beyond_bounce_limits() const {
    const BounceCounts& b = path_.bounces;
    return b.total > settings_.max_bounces || b.diffuse > settings_.diffuse_bounces ||
           b.glossy > settings_.glossy_bounces || b.transmission > settings_.transmission_bounces;
  }

  /// Russian roulette as a weight window: a path whose throughput fell below
  /// kRouletteThroughput survives with throughput / kRouletteThroughput and then
  /// carries kRouletteThroughput; brighter paths always go on (Cycles' rule, survival
  /// with sqrt(throughput), ends bright paths too, for more error at equal time). It
  /// runs after the light this vertex's ray found was added, as Cycles does: placed
  /// before tracing the ray, it also ended the light that a dim lobe's own sample
  /// reaches, whose MIS weight is near 1, and made that light noisy.
  bool survives_roulette(std::uint32_t vertex) {
    Rgb& beta = path_.beta;
    if (const float carried = max_component(beta); path_.bounces.total > 0 && carried < kRouletteThroughput) {
      const float survive = carried / kRouletteThroughput;
      if (!(rng_.at_1d(vertex, PathSlot::Roulette) < survive)) return false;
      beta = beta / survive;
    }
    return true;
  }

  // --- The shading point ----------------------------------------------------------

  /// The BSDF, normals, frames and view this vertex shades with; what it builds lives
  /// in `storage`.
  ShadingPoint prepare_shading(const SurfacePoint& sp, const Bsdf& material_bsdf, const Vec3& wo, std::uint32_t vertex,
                               VertexStorage& storage) {
    // The BSDF, with eta inverted when the ray leaves a dielectric from inside.
    const Bsdf* bsdf = &material_bsdf;
    if (kDielectrics && !sp.front_face && sp.material->has_dielectric) {
      storage.exiting.emplace(material_bsdf).set_exiting(true);
      bsdf = &*storage.exiting;
    }
    // Microfacet normal mapping: the lobes shade on a microsurface around the unmapped
    // normal (bsdf/microfacet_normal_map.h); nearly unperturbed points shade around it.
    // (Not with a random-walk lobe: its samples' weights are no density the facets could
    // reweigh.)
    const bool microfacet_map = kDetail && settings_.normal_map_mode == NormalMapMode::Microfacet && sp.normal_mapped &&
                                !bsdf->has_transmission_lobes() && !bsdf->has_stochastic_lobes();
    const Vec3 n_macro = microfacet_map && dot(sp.n_unmapped, wo) > 0 ? sp.n_unmapped : sp.ng;
    const MicrofacetNormalMap* facets = microfacet_map ? normal_map_facets(*bsdf, n_macro, sp, wo, storage) : nullptr;
    // Cycles' bump shadowing of diffuse lobes on a mapped normal, measured against the
    // interpolated normal as Cycles measures it (the facet's normal would darken the
    // terminator beyond Cycles').
    const bool bump_shadowing = kDetail && sp.normal_mapped && !microfacet_map;
    WalkRandom* const walk = bsdf->has_stochastic_lobes() ? &walk_stream(vertex, storage) : nullptr;
    // Diffuse and dielectric lobes shade around the shading normal, glossy and mirror
    // reflections around n_view (the consistent normal, when it is on: always facing the
    // viewer); each falls back to ng when the viewer is behind it.
    const Vec3 n_diffuse = microfacet_map ? n_macro : dot(sp.ns, wo) > 0 ? sp.ns : sp.ng;
    const Vec3 n_glossy = microfacet_map || !bsdf->has_reflection_lobes() ? n_diffuse
                          : dot(sp.n_view, wo) > 0                        ? sp.n_view
                                                                          : sp.ng;
    // The closures' sample weights seen from wo, for every use at this vertex; Cycles'
    // defensive sampling at the camera vertex.
    return ShadingPoint{bsdf,
                        facets,
                        bump_shadowing,
                        walk,
                        n_diffuse,
                        n_glossy,
                        BsdfView(*bsdf, shading_frames(sp, n_diffuse, n_glossy), wo, path_.from_camera),
                        sp.normal_mapped ? 0.0f : sp.instance->terminator_cutoff,
                        sp.normal_mapped ? 1.0f : sp.instance->terminator_frequency};
  }

  /// The microsurface of a normal-mapped point, unless the map barely tilts it there.
  const MicrofacetNormalMap* normal_map_facets(const Bsdf& bsdf, const Vec3& n_macro, const SurfacePoint& sp,
                                               const Vec3& wo, VertexStorage& storage) const {
    if (!MicrofacetNormalMap::engages(bsdf, n_macro, sp.n_mapped)) return nullptr;
    const Bsdf* inner = &bsdf;
    if (path_.from_camera && bsdf.size() > 1) inner = &storage.defensive.emplace(bsdf).set_defensive_sampling(true);
    return &storage.facets.emplace(*inner, n_macro, sp.n_mapped, wo);
  }

  /// This vertex's numbers for random walks, next-event eval first, as Cycles draws them.
  WalkRandom& walk_stream(std::uint32_t vertex, VertexStorage& storage) {
    if (!path_.walk_base) {
      const Point2 u = rng_.at(0, PathSlot::Roulette);
      path_.walk_base = walk_seed(std::bit_cast<std::uint32_t>(u.x), std::bit_cast<std::uint32_t>(u.y), 0x57a1u);
    }
    return storage.walk.emplace(WalkRandom::at_vertex(*path_.walk_base, vertex));
  }

  /// Anisotropic reflection lobes align alpha_x with the material's tangent (Cycles').
  static ShadingFrames shading_frames(const SurfacePoint& sp, const Vec3& n_diffuse, const Vec3& n_glossy) {
    const Frame diffuse_frame = Frame::from_normal(n_diffuse);
    return ShadingFrames{diffuse_frame, kDetail && length_squared(sp.tangent) > 0
                                            ? Frame::from_normal_and_tangent(n_glossy, sp.tangent)
                                        : n_glossy == n_diffuse ? diffuse_frame
                                                                : Frame::from_normal(n_glossy)};
  }

  // --- Light sampling and scattering ----------------------------------------------

  /// Next-event estimation and BSDF sampling at a prepared vertex; false when the path
  /// ends there. The BSDF sample is drawn before the light sample is used: its work
  /// fills the light sample's latency. A random walk's numbers come after NEE's eval,
  /// in Cycles' order.
  bool scatter(Ray& ray, const Hit& hit, const SurfacePoint& sp, const ShadingPoint& shading, std::uint32_t vertex) {
    std::optional<EmitterSample> es;
    if (features_.has_lights && (shading.facets || shading.bsdf->has_non_delta()))
      es = sample_emitter(sp, shading, vertex);
    std::optional<BsdfSample> bs = shading.walk ? std::optional<BsdfSample>() : sample_bsdf(shading, vertex);
    if (es) add_light_sample(*es, hit, sp, shading);
    if (shading.walk) bs = sample_bsdf(shading, vertex);
    return bs && follow_bsdf_sample(ray, *bs, sp, shading);
  }

  /// One emitter sample, chosen by the light sampler from the shading point.
  std::optional<EmitterSample> sample_emitter(const SurfacePoint& sp, const ShadingPoint& shading,
                                              std::uint32_t vertex) {
    // One emitter needs no choice: its scramble is skipped (the Cornell box's lamp).
    const float u_select = lights_.emitter_count() > 1 ? rng_.at_1d(vertex, PathSlot::LightSelect) : 0.5f;
    const Point2 u = rng_.at(vertex, PathSlot::LightPosition);
    return lights_.sample(sp.p, shading.n_diffuse, u_select, u.x, u.y);
  }

  std::optional<BsdfSample> sample_bsdf(const ShadingPoint& shading, std::uint32_t vertex) {
    const MicrofacetNormalMap* facets = shading.facets;
    const Bsdf& bsdf = *shading.bsdf;
    // The facet pair (multiple scattering or facet, escape) is drawn only on the
    // microsurface, so other points keep their random numbers.
    const Point2 u_facet = facets ? rng_.at(vertex, PathSlot::Facet) : Point2{};
    // The lobe is picked by a third dimension of the direction's Sobol points, so the
    // directions each lobe draws stay stratified (a separate pair would make them a
    // random subset of a stratified set). Cycles rescales the direction's own first
    // number instead, which stretches it by a per-sample factor where the lobe weights
    // vary inside a pixel (normal maps). One lobe and no facets: no choice, so the
    // third number is not computed.
    const Point3 u_bsdf = facets || bsdf.size() > 1 ? rng_.at_3d(vertex, PathSlot::BsdfDirection) : [&] {
      const Point2 u = rng_.at(vertex, PathSlot::BsdfDirection);
      return Point3{u.x, u.y, 0.5f};
    }();
    // Only dielectrics (choosing reflection or refraction) and the walks read it.
    const float u_choice =
        bsdf.has_transmission_lobes() || bsdf.has_stochastic_lobes() ? rng_.at_1d(vertex, PathSlot::LobeChoice) : 0.5f;
    return facets ? facets->sample(u_facet, u_bsdf.z, u_bsdf.x, u_bsdf.y, u_choice)
                  : shading.view.sample(u_bsdf.z, u_bsdf.x, u_bsdf.y, u_choice, shading.walk);
  }

  /// Next-event estimation: the light sample's contribution, MIS against BSDF
  /// sampling, by Cycles' per-emitter rules (the lobes its light serves, the bounces it
  /// lights, whether it casts shadows).
  void add_light_sample(const EmitterSample& es, const Hit& hit, const SurfacePoint& sp, const ShadingPoint& shading) {
    const EmitterRules rules = lights_.rules(es.emitter);
    const RayVisibility families = rules.visibility & kLobeFamilies;
    const LightSample& s = es.sample;
    if (!(s.pdf > 0) || is_black(s.radiance) || !families || path_.bounces.total > rules.max_bounces ||
        (catcher_path_ && !rules.is_shadow_catcher))
      return;
    const float cos_d = dot(shading.n_diffuse, s.wi), cos_s = dot(shading.n_glossy, s.wi);
    const float cos_g = dot(sp.ng, s.wi);
    // Near the terminator of a smooth mesh with a Geometry Offset, the shadow ray
    // starts on the smooth surface (scene/shadow_terminator.h), blended by the cosines
    // on wi's side of the shading normal, as Cycles blends them. That surface lies on
    // the vertex normals' side of the facet: a ray to the other side keeps the facet's
    // point (lifted, the ray into a closed glass mesh could pass outside it and let the
    // light through)...
    const bool transmit_side = cos_d < 0;
    const float terminator =
        shading.terminator_cutoff > 0 && transmit_side != sp.front_face
            ? terminator_offset_amount(std::abs(cos_d), transmit_side ? -cos_g : cos_g, shading.terminator_cutoff)
            : 0.0f;
    // ...and decides about light the facet hides but the shading normal sees.
    const bool shading_above = cos_g > 0 || (terminator > 0 && cos_d > 0);
    // Elsewhere the lobes' normals must agree with the geometry on the side of wi.
    const bool agree = cos_d != 0 && cos_s != 0 && (cos_d > 0) == shading_above && (cos_s > 0) == shading_above;
    if (!agree) return;
    const BsdfEval e = light_sample_eval(s.wi, families, sp, shading, cos_d);
    if (is_black(e.total())) return;
    Rgb radiance = s.radiance;
    if constexpr (kDetail) {
      if (es.emitter >= lights_.lights().size() && lights_.triangle_of(es.emitter).programmed) {
        radiance = programmed_radiance(es, sp);
        if (is_black(radiance)) return;
      }
    }
    const Ray shadow = shadow_ray(s, hit, sp, terminator, shading_above);
    Rgb through(1.0f);
    if (rules.cast_shadow) {
      ++rays_;
      through = tracer_.shadow_transmittance(shadow, settings_.transparent_max_bounces - path_.transparent_bounces,
                                             catcher_path_);
    }
    if (is_black(through)) return;
    const float w = s.is_delta || !rules.use_mis ? 1.0f : power_heuristic(s.pdf, e.pdf);
    add_direct_light(e, path_.beta * through * radiance * (w / s.pdf), es.emitter, !shading_above);
  }

  /// A programmed emitter's radiance at the light sample's point: its program run
  /// there, seen from the shading point, as Cycles shades a mesh light's sample.
  Rgb programmed_radiance(const EmitterSample& es, const SurfacePoint& sp) const {
    const EmissiveTriangle& tri = lights_.triangle_of(es.emitter);
    const Ray ray{sp.p, es.sample.wi, 0.0f, std::numeric_limits<float>::infinity()};
    const Hit at{es.sample.distance, es.u, es.v, tri.instance, tri.primitive};
    ShaderGlobals depths;
    add_path_state(depths);
    return program_emission_at(scene_, ray, at, depths);
  }

  /// The BSDF's value for a light sample, with only the lobe families its emitter
  /// lights, bump shadowing and the terminator's shading factor applied.
  BsdfEval light_sample_eval(const Vec3& wi, RayVisibility families, const SurfacePoint& sp,
                             const ShadingPoint& shading, float cos_d) const {
    BsdfEval e = shading.facets              ? shading.facets->eval(wi)
                 : families == kLobeFamilies ? shading.view.eval(wi, shading.walk)
                                             : shading.view.eval_families(wi, families, shading.walk);
    if (shading.facets && families != kLobeFamilies) {  // the microsurface's value is not split by lobe
      if (!(families & kRayDiffuse)) e.diffuse = Rgb(0.0f);
      if (!(families & kRayGlossy)) e.glossy = Rgb(0.0f);
      if (!(families & kRayTransmission)) e.transmission = Rgb(0.0f);
    }
    if (shading.bump_shadowing) e.diffuse *= bump_shadowing_term(sp.n_unmapped, shading.n_diffuse, wi);
    if (shading.terminator_frequency > 1) e.diffuse *= terminator_shading_factor(cos_d, shading.terminator_frequency);
    return e;
  }

  /// The shadow ray towards a light sample, from the facet's point or, by `terminator`,
  /// towards the smooth surface; it stops just short of the light's point, so the
  /// emitter itself never occludes.
  Ray shadow_ray(const LightSample& s, const Hit& hit, const SurfacePoint& sp, float terminator,
                 bool shading_above) const {
    Vec3 p_shadow = sp.p;
    if (terminator > 0) {
      const Vec3 smooth = sp.instance->to_world.point(
          smooth_surface_point(scene_.mesh(sp.instance->mesh), hit.primitive, hit.u, hit.v));
      p_shadow = sp.p + (smooth - sp.p) * terminator;
    }
    const Vec3 shadow_origin = offset_ray_origin(p_shadow, sp.p_error, shading_above ? sp.ng : -sp.ng);
    Ray shadow{shadow_origin, s.wi, 0.0f, std::numeric_limits<float>::infinity()};
    if (std::isfinite(s.distance)) shadow.tmax = length(s.point - shadow_origin) * 0.9999f;
    return shadow;
  }

  /// Adds an unoccluded light sample, `scale` times the BSDF's value, by lobe family:
  /// each family is its own scattering event for the path classes and the light passes.
  void add_direct_light(const BsdfEval& e, const Rgb& scale, std::uint32_t emitter_index, bool transmit) {
    const PathSymbol emitter = emitter_index < lights_.lights().size() ? kSymbolLamp : kSymbolObjectEmission;
    const int scatters = path_.bounces.total + 1;
    const auto advanced = [&](Scatter sc) {
      if constexpr (kClassify) return tracer_.classifier_->advance(path_.lpe_state, scatter_symbol(transmit, sc));
      return LpeAutomaton::kDeadState;
    };
    const auto family = [&](Scatter sc) {
      return path_.from_camera ? PassSplit::only(lobe_family(sc, transmit)) : path_.first_split;
    };
    if (!is_black(e.diffuse))
      light_.add(e.diffuse * scale, advanced(Scatter::Diffuse), emitter, scatters, family(Scatter::Diffuse));
    if (!is_black(e.glossy))
      light_.add(e.glossy * scale, advanced(Scatter::Glossy), emitter, scatters, family(Scatter::Glossy));
    if (!is_black(e.transmission))
      light_.add(e.transmission * scale, advanced(Scatter::Glossy), emitter, scatters, family(Scatter::Glossy));
  }

  /// Takes the BSDF sample as the path's next ray; false when it ends the path.
  bool follow_bsdf_sample(Ray& ray, const BsdfSample& bs, const SurfacePoint& sp, const ShadingPoint& shading) {
    if (is_black(bs.weight)) return false;
    const Vec3 wi = normalize(bs.wi);
    if ((dot(sp.ng, wi) > 0) == bs.transmission) return false;  // the geometry disagrees with the shading frame
    // The first vertex's pass split needs the lobes' values in wi.
    const bool split_here = kSplit && path_.from_camera && !bs.delta && (shading.facets || shading.bsdf->size() > 1);
    if (!weigh_bsdf_sample(bs, wi, split_here, sp, shading)) return false;
    count_bounce(bs, sp, shading, split_here);
    ray = Ray{offset_ray_origin(sp.p, sp.p_error, bs.transmission ? -sp.ng : sp.ng), wi, 0.0f,
              std::numeric_limits<float>::infinity()};
    return true;
  }

  /// Multiplies the throughput by the sample's weight, less what bump shadowing and
  /// the terminator's shading factor take from its diffuse lobes (Cycles scales their
  /// value apart from their pdf), and sets the first vertex's pass split.
  bool weigh_bsdf_sample(const BsdfSample& bs, const Vec3& wi, bool split_here, const SurfacePoint& sp,
                         const ShadingPoint& shading) {
    const bool scaled = (shading.bump_shadowing || shading.terminator_frequency > 1) && !bs.delta;
    if (!split_here && !scaled) {
      path_.beta *= bs.weight;
      return true;
    }
    const BsdfEval e = bs.value ? *bs.value : shading.facets ? shading.facets->eval(wi) : shading.view.eval(wi);
    const float diffuse_factor =
        scaled ? (shading.bump_shadowing ? bump_shadowing_term(sp.n_unmapped, shading.n_diffuse, wi) : 1.0f) *
                     terminator_shading_factor(dot(shading.n_diffuse, wi), shading.terminator_frequency)
               : 1.0f;
    if (split_here) path_.first_split = PassSplit::of(e.diffuse * diffuse_factor, e.glossy, e.transmission);
    if (!scaled) {
      path_.beta *= bs.weight;
      return true;
    }
    // The sample's own value (a random walk's is not its eval: another estimate of
    // another expectation) less what the factor takes from the diffuse lobes'.
    if (!(bs.pdf > 0)) return false;
    const Rgb w = bs.weight - e.diffuse * ((1.0f - diffuse_factor) / bs.pdf);
    if (is_black(w)) return false;
    path_.beta *= max(w, Rgb(0.0f));
    return true;
  }

  /// The scatter's effect on the path's state: MIS, bounce counters, what its next
  /// ray may see, its path-class events and its pass split.
  void count_bounce(const BsdfSample& bs, const SurfacePoint& sp, const ShadingPoint& shading, bool split_here) {
    const bool transmit = bs.transmission;
    MisState& m = path_.mis;
    m.bsdf_pdf = bs.pdf;
    if (!bs.delta) m.min_ray_pdf = std::min(m.min_ray_pdf, bs.pdf);
    m.skip_mis = bs.delta;
    m.prev_p = sp.p;
    m.prev_n = shading.n_diffuse;
    BounceCounts& b = path_.bounces;
    ++b.total;
    if (bs.scatter == Scatter::Diffuse)
      ++b.diffuse;
    else if (transmit)
      ++b.transmission;
    else
      ++b.glossy;
    m.travelled = 0;
    path_.transparent_background = path_.transparent_background && transmit && bs.scatter != Scatter::Diffuse &&
                                   bs.roughness_squared <= glass_threshold_;
    path_.object_kind = object_ray_kind(bs.scatter, transmit);
    path_.lamp_kinds = lamp_ray_kinds(bs.scatter, transmit);
    if constexpr (kClassify)
      path_.lpe_state = tracer_.classifier_->advance(path_.lpe_state, scatter_symbol(transmit, bs.scatter));
    if (kSplit && path_.from_camera && !split_here)
      path_.first_split = PassSplit::only(lobe_family(bs.scatter, transmit));
    path_.from_camera = false;
  }

  // --- Bookkeeping ----------------------------------------------------------------

  /// Light the path's events so far lead to, from an emitter after them.
  void add(const Rgb& value, std::int32_t state, PathSymbol terminal) {
    light_.add(value, state, terminal, path_.bounces.total, path_.first_split);
  }

  void add_environment(const Rgb& value) {
    result_.light[kEnvironment] += value;
    result_.light_added |= 1u << kEnvironment;
  }

  void finish() {
    result_.radiance = light_.combined;
    // (Holdouts are transparent in alpha also without Film > Transparent, as in Cycles.)
    if (path_.transparent_sum > 0) result_.alpha = std::clamp(1.0f - path_.transparent_sum, 0.0f, 1.0f);
    if (features_.has_shadow_catcher && !result_.catcher.caught) {
      result_.catcher.matte = result_.radiance;
      result_.catcher.matte_alpha = result_.alpha;
    }
  }

  const PathTracer& tracer_;
  const RenderScene& scene_;
  const RenderSettings& settings_;
  const SceneFeatures& features_;
  const LightSampler& lights_;
  SampleStream& rng_;
  std::uint64_t& rays_;
  std::optional<CatcherSplit>* split_;  ///< where the path met a shadow catcher (not on a catcher path)
  PathResult& result_;
  const bool catcher_path_;
  const float glass_threshold_;  ///< Film > Transparent Glass: the largest roughness^2 seen through
  Contributions<kClassify, kSplit> light_;
  PathState path_;
};

}  // namespace strata
