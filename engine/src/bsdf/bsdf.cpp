// Lobe mixtures and their construction from Blender's BSDF nodes (see bsdf/bsdf.h).
#include "strata/bsdf/bsdf.h"

#include <algorithm>
#include <cmath>

#include "strata/scene/scene_desc.h"

namespace strata {

namespace {

bool is_delta_lobe(const AnyLobe& l) {
  return std::holds_alternative<SpecularReflectionLobe>(l) || std::holds_alternative<SpecularDielectricLobe>(l);
}

Scatter scatter_of(const AnyLobe& l) {
  return std::visit([](const auto& lobe) { return lobe.scatter(); }, l);
}

bool is_dielectric(const AnyLobe& l) {
  return std::holds_alternative<MicrofacetDielectricLobe>(l) || std::holds_alternative<SpecularDielectricLobe>(l) ||
         std::holds_alternative<MultiscatterGgxGlassLobe>(l);
}

bool is_stochastic(const AnyLobe& l) {
  return std::visit([](const auto& lobe) { return is_stochastic_lobe<std::decay_t<decltype(lobe)>>; }, l);
}

/// A lobe's eval, a random walk drawing from the path vertex's numbers when given.
template <typename L>
Rgb lobe_eval(const L& lobe, const Vec3& wo, const Vec3& wi, WalkRandom* walk) {
  if constexpr (is_stochastic_lobe<L>)
    if (walk) return lobe.eval(wo, wi, *walk);
  return lobe.eval(wo, wi);
}

Rgb rgb(const Color3& c) { return {c.r, c.g, c.b}; }

/// Evaluated around ShadingFrames::glossy (see bsdf.h).
bool in_reflection_frame(const AnyLobe& l) { return scatter_of(l) != Scatter::Diffuse && !is_dielectric(l); }

}  // namespace

float SampleScale::at(float cos_o) const {
  const float c = std::clamp(cos_o, 0.0f, 1.0f);
  switch (kind) {
    case Kind::None: return 1.0f;
    case Kind::ViewFresnel: {
      const Rgb f = fresnel.eval(c);
      return (f.x + f.y + f.z) / 3.0f;
    }
    case Kind::Sheen: {
      const float m = 1.0f - c, m2 = m * m;
      return m2 * m2 * m * c;
    }
  }
  return 1.0f;
}

float ViewWeight::at(float cos_o) const {
  switch (kind) {
    case Kind::None: return 1.0f;
    case Kind::Fresnel: return fresnel_dielectric(std::abs(cos_o), eta);
    case Kind::OneMinusFresnel: return std::max(1e-4f, 1.0f - fresnel_dielectric(std::abs(cos_o), eta));
  }
  return 1.0f;
}

void Bsdf::add(const AnyLobe& lobe, const Rgb& weight, const SampleScale& scale, const std::optional<Rgb>& pass_color,
               const ViewWeight& view) {
  if (count_ >= kMaxClosures || is_black(weight)) return;
  const float sw = std::abs(weight.x + weight.y + weight.z) / 3.0f;  // Cycles: |average(weight)|
  if (!(sw > 0)) return;
  closures_[count_++] = {lobe, weight, sw, scale, is_dielectric(lobe), pass_color.value_or(weight), view};
  if (!is_delta_lobe(lobe)) non_delta_weight_ += sw;
  has_reflection_lobes_ |= in_reflection_frame(lobe);
  has_transmission_lobes_ |= is_dielectric(lobe) || std::holds_alternative<TranslucentLobe>(lobe);
  single_lambert_ = count_ == 1 && std::holds_alternative<LambertLobe>(lobe) && scale.kind == SampleScale::Kind::None &&
                    view.kind == ViewWeight::Kind::None;
  has_stochastic_lobes_ |= is_stochastic(lobe);
}

float Bsdf::sample_weights(float cos_d, float cos_g, bool defensive, std::array<float, kMaxClosures>& w) const {
  float total = 0;
  for (int i = 0; i < count_; ++i) {
    const BsdfClosure& c = closures_[i];
    const float cos_o = in_reflection_frame(c.lobe) ? cos_g : cos_d;
    total += w[i] = c.sample_weight * c.scale.at(cos_o) * c.view.at(cos_o);
  }
  if (!(total > 0)) {
    // Every viewer-scaled weight vanished (a grazing or back-facing viewer): unscaled.
    total = 0;
    for (int i = 0; i < count_; ++i) {
      const BsdfClosure& c = closures_[i];
      total += w[i] = c.sample_weight * c.view.at(in_reflection_frame(c.lobe) ? cos_g : cos_d);
    }
  }
  if (defensive && count_ > 1) {
    const float floor = 0.125f * total;
    total = 0;
    for (int i = 0; i < count_; ++i) total += w[i] = std::max(w[i], floor);
  }
  return total;
}

Rgb Bsdf::diffuse_color() const {
  Rgb c(0.0f);
  for (int i = 0; i < count_; ++i)
    if (scatter_of(closures_[i].lobe) == Scatter::Diffuse) c += closures_[i].weight;
  return c;
}
Rgb Bsdf::glossy_color() const {
  Rgb c(0.0f);
  for (int i = 0; i < count_; ++i)
    if (scatter_of(closures_[i].lobe) != Scatter::Diffuse && !closures_[i].dielectric) c += closures_[i].weight;
  return c;
}
Rgb Bsdf::transmission_color() const {
  Rgb c(0.0f);
  for (int i = 0; i < count_; ++i)
    if (closures_[i].dielectric) c += closures_[i].weight;
  return c;
}

void Bsdf::split_colors(float cos_o, Rgb& diffuse, Rgb& glossy, Rgb& transmission) const {
  diffuse = glossy = transmission = Rgb(0.0f);
  for (int i = 0; i < count_; ++i) {
    const BsdfClosure& c = closures_[i];
    if (scatter_of(c.lobe) == Scatter::Diffuse) {
      diffuse += c.pass_color;
      continue;
    }
    if (c.view.kind != ViewWeight::Kind::None) {  // one side of Cycles' split glass
      (c.view.kind == ViewWeight::Kind::Fresnel ? glossy : transmission) += c.pass_color * c.view.at(cos_o);
      continue;
    }
    float eta = 0;
    bool reflect = true, refract = true;
    if (const auto* d = std::get_if<MicrofacetDielectricLobe>(&c.lobe)) eta = d->eta, reflect = d->reflect, refract = d->refract;
    if (const auto* d = std::get_if<SpecularDielectricLobe>(&c.lobe)) eta = d->eta, reflect = d->reflect, refract = d->refract;
    if (const auto* d = std::get_if<MultiscatterGgxGlassLobe>(&c.lobe)) eta = d->eta;
    if (eta == 0) {
      glossy += c.pass_color;
    } else if (!refract) {
      glossy += c.pass_color;
    } else if (!reflect) {
      transmission += c.pass_color;
    } else {
      const float F = fresnel_dielectric(cos_o, eta);
      glossy += c.pass_color * F;
      transmission += c.pass_color * (1.0f - F);
    }
  }
}

void Bsdf::set_exiting(bool exiting) {
  if (!exiting) return;
  for (int i = 0; i < count_; ++i) {
    if (auto* d = std::get_if<MicrofacetDielectricLobe>(&closures_[i].lobe)) d->eta = 1.0f / d->eta;
    if (auto* d = std::get_if<SpecularDielectricLobe>(&closures_[i].lobe)) d->eta = 1.0f / d->eta;
    if (auto* d = std::get_if<MultiscatterGgxGlassLobe>(&closures_[i].lobe)) {
      d->eta = 1.0f / d->eta;
      closures_[i].scale.fresnel.ior = d->eta;  // Cycles' sample weight sees the relative index
    }
    BsdfClosure& c = closures_[i];
    if (c.view.kind == ViewWeight::Kind::None) continue;
    c.view.eta = 1.0f / c.view.eta;
    // The Principled glass's reflection closure: its Fresnel has the relative index too.
    if (auto* r = std::get_if<MicrofacetReflectionLobe>(&c.lobe); r && r->fresnel.mode != Fresnel::Mode::One)
      r->fresnel.ior = c.scale.fresnel.ior = c.view.eta;
    if (auto* r = std::get_if<SpecularReflectionLobe>(&c.lobe); r && r->fresnel.mode != Fresnel::Mode::One)
      r->fresnel.ior = c.scale.fresnel.ior = c.view.eta;
  }
}

BsdfEval Bsdf::eval(const ShadingFrames& frames, const Vec3& wo_world, const Vec3& wi_world, WalkRandom* walk) const {
  if (single_lambert_) {
    BsdfEval e;
    const float cos_o = dot(frames.diffuse.n, wo_world), cos_i = dot(frames.diffuse.n, wi_world);
    if (cos_o > 0 && cos_i > 0) {
      e.pdf = cos_i * kInvPi;
      e.diffuse = closures_[0].weight * e.pdf;
    }
    return e;
  }
  return BsdfView(*this, frames, wo_world).eval(wi_world, walk);
}

float Bsdf::pdf(const ShadingFrames& frames, const Vec3& wo_world, const Vec3& wi_world) const {
  if (single_lambert_) return eval(frames, wo_world, wi_world).pdf;
  return BsdfView(*this, frames, wo_world).pdf(wi_world);
}

std::optional<BsdfSample> Bsdf::sample(const ShadingFrames& frames, const Vec3& wo_world, float u_lobe, float u1,
                                       float u2, float uc, WalkRandom* walk) const {
  return BsdfView(*this, frames, wo_world).sample(u_lobe, u1, u2, uc, walk);
}

BsdfView::BsdfView(const Bsdf& bsdf, const ShadingFrames& frames, const Vec3& wo, bool defensive)
    : bsdf_(bsdf), frames_(frames), wo_(wo), wo_d_(frames.diffuse.to_local(wo)), wo_g_(frames.glossy.to_local(wo)) {
  if (!bsdf.single_lambert_ && bsdf.count_ > 0)
    total_ = bsdf.sample_weights(wo_d_.z, wo_g_.z, defensive || bsdf.defensive_, w_);
}

BsdfEval BsdfView::eval(const Vec3& wi, WalkRandom* walk) const {
  if (bsdf_.single_lambert_) return bsdf_.eval(frames_, wo_, wi);
  return eval_except(wi, -1, walk);
}

BsdfEval BsdfView::eval_families(const Vec3& wi, RayVisibility families, WalkRandom* walk) const {
  if (bsdf_.single_lambert_) return families & kRayDiffuse ? bsdf_.eval(frames_, wo_, wi) : BsdfEval{};
  return eval_except(wi, -1, walk, families);
}

BsdfEval BsdfView::eval_except(const Vec3& wi_world, int skip, WalkRandom* walk, RayVisibility families) const {
  BsdfEval e;
  if (bsdf_.non_delta_weight_ <= 0) return e;
  const Vec3 wi_d = frames_.diffuse.to_local(wi_world), wi_g = frames_.glossy.to_local(wi_world);
  float pdf = 0;
  for (int i = 0; i < bsdf_.count_; ++i) {
    const BsdfClosure& c = bsdf_.closures_[i];
    if (is_delta_lobe(c.lobe) || i == skip) continue;
    const bool diffuse = scatter_of(c.lobe) == Scatter::Diffuse;
    const bool reflection_frame = in_reflection_frame(c.lobe);
    const Vec3& wo = reflection_frame ? wo_g_ : wo_d_;
    const Vec3& wi = reflection_frame ? wi_g : wi_d;
    if (!(families & (diffuse ? kRayDiffuse : wi.z < 0 ? kRayTransmission : kRayGlossy))) continue;
    const Rgb f = std::visit([&](const auto& l) { return lobe_eval(l, wo, wi, walk); }, c.lobe) * c.weight *
                  c.view.at(wo.z);
    if (w_[i] > 0) pdf += w_[i] * std::visit([&](const auto& l) { return l.pdf(wo, wi); }, c.lobe);
    if (diffuse)
      e.diffuse += f;
    else if (wi.z < 0)
      e.transmission += f;
    else
      e.glossy += f;
  }
  e.pdf = pdf / total_;
  return e;
}

float BsdfView::pdf(const Vec3& wi_world) const {
  if (bsdf_.single_lambert_) return bsdf_.eval(frames_, wo_, wi_world).pdf;
  const Vec3 wi_d = frames_.diffuse.to_local(wi_world), wi_g = frames_.glossy.to_local(wi_world);
  float pdf = 0;
  for (int i = 0; i < bsdf_.count_; ++i) {
    const BsdfClosure& c = bsdf_.closures_[i];
    if (is_delta_lobe(c.lobe) || !(w_[i] > 0)) continue;
    const bool g = in_reflection_frame(c.lobe);
    pdf += w_[i] * std::visit([&](const auto& l) { return l.pdf(g ? wo_g_ : wo_d_, g ? wi_g : wi_d); }, c.lobe);
  }
  return total_ > 0 ? pdf / total_ : 0.0f;
}

std::optional<BsdfSample> BsdfView::sample(float u_lobe, float u1, float u2, float uc, WalkRandom* walk) const {
  const int count = bsdf_.count_;
  if (count == 0) return std::nullopt;
  if (bsdf_.single_lambert_) {  // cosine-weighted: the weight is the colour itself
    if (!(wo_d_.z > 0)) return std::nullopt;
    const Vec3 local = sample_cosine_hemisphere(u1, u2);
    if (!(local.z > 0)) return std::nullopt;
    return BsdfSample{frames_.diffuse.to_world(local), bsdf_.closures_[0].weight, local.z * kInvPi, Scatter::Diffuse,
                      false, false};
  }
  // Pick a closure in proportion to its sample weight.
  float target = u_lobe * total_;
  int pick = count - 1;
  for (int i = 0; i < count; ++i) {
    if (target < w_[i]) {
      pick = i;
      break;
    }
    target -= w_[i];
  }
  const BsdfClosure& c = bsdf_.closures_[pick];
  const bool reflection_frame = in_reflection_frame(c.lobe);
  const Frame& frame = reflection_frame ? frames_.glossy : frames_.diffuse;
  const Vec3& wo_local = reflection_frame ? wo_g_ : wo_d_;
  const auto s = std::visit(
      [&](const auto& l) {
        if constexpr (is_stochastic_lobe<std::decay_t<decltype(l)>>)
          if (walk) return l.sample(wo_local, *walk);
        return l.sample(wo_local, u1, u2, uc);
      },
      c.lobe);
  if (!s) return std::nullopt;
  const Vec3 wi = frame.to_world(s->wi);
  const bool transmission = s->wi.z < 0;
  const float pick_probability = w_[pick] / total_;
  float roughness_squared = 1.0f;
  if (transmission) {
    if (const auto* d = std::get_if<MicrofacetDielectricLobe>(&c.lobe))
      roughness_squared = d->dist.alpha_x * d->dist.alpha_y;
    if (std::get_if<SpecularDielectricLobe>(&c.lobe)) roughness_squared = 0;
    if (const auto* d = std::get_if<MultiscatterGgxGlassLobe>(&c.lobe)) roughness_squared = d->alpha * d->alpha;
  }
  if (s->delta) {
    BsdfSample out{wi, s->weight * c.weight * (c.view.at(wo_local.z) / pick_probability), pick_probability,
                   s->scatter, true, transmission};
    out.roughness_squared = transmission ? roughness_squared : 0.0f;
    return out;
  }
  // A non-delta direction: the whole mixture's f and pdf (one-sample MIS over lobes).
  if (!is_stochastic(c.lobe)) {
    const BsdfEval e = eval_except(wi, -1, walk);
    if (!(e.pdf > 0)) return std::nullopt;
    BsdfSample out{wi, e.total() / e.pdf, e.pdf, s->scatter, false, transmission};
    out.roughness_squared = roughness_squared;
    if (!bsdf_.has_stochastic_lobes_) out.value = e;  // a walk's eval would have drawn from `walk`
    return out;
  }
  // A random walk's value is its sample's (its eval is another estimate, of another
  // expectation in Cycles' walk); the other lobes add theirs, as Cycles does.
  const BsdfEval others = eval_except(wi, pick, walk);
  const float pdf = others.pdf + pick_probability * s->pdf;
  if (!(pdf > 0)) return std::nullopt;
  const Rgb f = others.total() + s->weight * (s->pdf * c.view.at(wo_local.z)) * c.weight;
  return BsdfSample{wi, f / pdf, pdf, s->scatter, false, transmission};
}

// --- From Blender's nodes ----------------------------------------------------------

namespace {

/// How a closure's anisotropy stretches alpha (Cycles 3.4, svm_closure.h).
enum class Anisotropy {
  Principled,  ///< aspect = sqrt(1 - 0.9 a): alpha_x = alpha / aspect, alpha_y = alpha x aspect
  Node,        ///< Anisotropic BSDF, a in [-0.99, 0.99]: alpha_x = alpha (1 - a), alpha_y = alpha / (1 - a)
};

MicrofacetDistribution distribution(Distribution d, float roughness, float anisotropic = 0,
                                    Anisotropy kind = Anisotropy::Principled) {
  MicrofacetDistribution m;
  m.model = d == Distribution::Beckmann ? MicrofacetModel::Beckmann : MicrofacetModel::GGX;
  const float r = std::clamp(roughness, 0.0f, 1.0f);
  const float alpha = d == Distribution::Sharp ? 0.0f : r * r;
  m.alpha_x = m.alpha_y = alpha;
  if (anisotropic != 0 && alpha > 0) {
    if (kind == Anisotropy::Principled) {
      const float aspect = std::sqrt(std::max(0.0f, 1.0f - 0.9f * anisotropic));
      m.alpha_x = aspect > 0 ? alpha / aspect : 1.0f;
      m.alpha_y = alpha * aspect;
    } else {
      const float a = std::clamp(anisotropic, -0.99f, 0.99f);
      m.alpha_x = a < 0 ? alpha / (1.0f + a) : alpha * (1.0f - a);
      m.alpha_y = a < 0 ? alpha * (1.0f + a) : alpha / (1.0f - a);
    }
    // Cycles' setup saturates both.
    m.alpha_x = std::min(m.alpha_x, 1.0f);
    m.alpha_y = std::min(m.alpha_y, 1.0f);
  }
  return m;
}

/// Cycles' Filter Glossy: a microfacet closure's alpha raised to at least `min_alpha`
/// (its blur functions); a smooth one then becomes GGX of that alpha, as Cycles makes
/// sharp closures GGX whenever Filter Glossy is on so that they can be blurred.
MicrofacetDistribution blurred(MicrofacetDistribution d, float min_alpha) {
  if (min_alpha > 0) {
    d.alpha_x = std::max(d.alpha_x, min_alpha);
    d.alpha_y = std::max(d.alpha_y, min_alpha);
  }
  return d;
}

/// Cycles scales a Fresnel-weighted microfacet closure's sample weight by its Fresnel
/// colour seen from the viewer.
SampleScale view_scale(const Fresnel& f) {
  if (f.mode == Fresnel::Mode::One) return {};
  return {SampleScale::Kind::ViewFresnel, f};
}

/// `rotation`: Anisotropic Rotation (turns of the tangent about the normal).
void add_reflection(Bsdf& b, const MicrofacetDistribution& d, const Fresnel& f, const Rgb& weight, float rotation = 0,
                    const ViewWeight& view = {}) {
  if (d.effectively_smooth()) {
    b.add(SpecularReflectionLobe{f}, weight, view_scale(f), std::nullopt, view);
    return;
  }
  MicrofacetReflectionLobe lobe{d, f};
  if (d.alpha_x != d.alpha_y && rotation != 0) lobe.set_rotation(2.0f * kPi * rotation);
  b.add(lobe, weight, view_scale(f), std::nullopt, view);
}

/// Cycles' Multiscatter GGX closures clamp alpha to [1e-4, 1] and are a mirror or a
/// smooth interface below alpha_x alpha_y = 1e-7.
float walk_alpha(float alpha) { return std::clamp(alpha, 1e-4f, 1.0f); }
bool walk_is_smooth(float alpha_x, float alpha_y) { return walk_alpha(alpha_x) * walk_alpha(alpha_y) < 1e-7f; }

/// Multiscatter GGX reflection: `f` Principled (its f0 the walk's cspec0) or One
/// (every bounce after the first coloured by `colour`).
void add_multiscatter_reflection(Bsdf& b, const MicrofacetDistribution& d, const Fresnel& f, const Rgb& colour,
                                 const Rgb& weight, float rotation = 0) {
  if (walk_is_smooth(d.alpha_x, d.alpha_y)) {
    b.add(SpecularReflectionLobe{Fresnel{}}, weight);
    return;
  }
  MultiscatterGgxLobe lobe;
  lobe.alpha_x = walk_alpha(d.alpha_x);
  lobe.alpha_y = walk_alpha(d.alpha_y);
  lobe.colours.fresnel = f.mode == Fresnel::Mode::Principled;
  lobe.colours.color = min(max(colour, Rgb(0.0f)), Rgb(1.0f));
  lobe.colours.cspec0 = min(max(f.f0, Rgb(0.0f)), Rgb(1.0f));
  lobe.eta = lobe.colours.fresnel ? f.ior : 1.0f;
  if (lobe.alpha_x != lobe.alpha_y && rotation != 0) lobe.set_rotation(2.0f * kPi * rotation);
  Fresnel scale = f;
  scale.f0 = lobe.colours.cspec0;
  b.add(lobe, weight, view_scale(scale));
}

/// A refraction closure as Cycles 3.4's (Refraction BSDF, and the refraction half of
/// split glass): no Fresnel of its own, `view` holds the split's.
void add_refraction(Bsdf& b, const MicrofacetDistribution& d, float ior, const Rgb& weight, const ViewWeight& view = {}) {
  const float eta = std::max(ior, 1e-5f);
  if (d.effectively_smooth())
    b.add(SpecularDielectricLobe{eta, false, true, false}, weight, {}, std::nullopt, view);
  else
    b.add(MicrofacetDielectricLobe{d, eta, false, true, false}, weight, {}, std::nullopt, view);
}

/// Glass as Cycles 3.4 builds it from the Glass BSDF (Sharp, Beckmann, GGX) and the
/// Principled BSDF (GGX, and Multiscatter GGX up to roughness 0.05): a reflection
/// closure of weight Fresnel(N.I) x `reflection_weight` and a refraction closure of
/// weight max(1e-4, 1 - Fresnel(N.I)) x `refraction_weight`, each with its own
/// roughness (`reflection`, `refraction`) and no Fresnel of its own over the facets
/// but `f` (Principled: its Fresnel colour towards cspec0).
void add_split_glass(Bsdf& b, const MicrofacetDistribution& reflection, const MicrofacetDistribution& refraction,
                     float ior, const Fresnel& f, const Rgb& reflection_weight, const Rgb& refraction_weight) {
  const float eta = std::max(ior, 1e-5f);
  add_reflection(b, reflection, f, reflection_weight, 0, {ViewWeight::Kind::Fresnel, eta});
  add_refraction(b, refraction, eta, refraction_weight, {ViewWeight::Kind::OneMinusFresnel, eta});
}

/// Multiscatter GGX glass: the Glass node's (`colour` on every bounce after the first)
/// or, `principled`, the Principled BSDF's (reflections by its Fresnel towards cspec0,
/// refractions by `colour`, and the sample weight by that Fresnel at the viewer).
void add_multiscatter_glass(Bsdf& b, float alpha, float ior, bool principled, const Rgb& colour, const Rgb& cspec0,
                            const Rgb& weight) {
  const float eta = std::max(ior, 1e-5f);
  if (walk_is_smooth(alpha, alpha)) {
    b.add(SpecularDielectricLobe{eta, true, true}, weight);
    return;
  }
  MultiscatterGgxGlassLobe lobe;
  lobe.alpha = walk_alpha(alpha);
  lobe.eta = eta;
  lobe.colours.fresnel = principled;
  lobe.colours.color = min(max(colour, Rgb(0.0f)), Rgb(1.0f));
  lobe.colours.cspec0 = min(max(cspec0, Rgb(0.0f)), Rgb(1.0f));
  SampleScale scale;
  if (principled) {
    Fresnel f;
    f.mode = Fresnel::Mode::Principled;
    f.f0 = lobe.colours.cspec0;
    f.ior = eta;
    scale = view_scale(f);
  }
  b.add(lobe, weight, scale);
}

/// Cycles 3.4's Principled BSDF (v1): diffuse with retro-reflection, sheen, specular
/// with tint and metallic colour, glass transmission, clearcoat.
void add_principled(Bsdf& b, const ClosureDesc& c, float blur_alpha) {
  const Rgb w = rgb(c.weight);
  const Rgb base = max(rgb(c.color), Rgb(0.0f));
  const float metallic = std::clamp(c.metallic, 0.0f, 1.0f);
  const float transmission = std::clamp(c.transmission, 0.0f, 1.0f);
  const float diffuse_weight = (1.0f - metallic) * (1.0f - transmission);
  const float final_transmission = transmission * (1.0f - metallic);
  const float specular_weight = 1.0f - final_transmission;
  const float lum = luminance(base);
  const Rgb tint = lum > 0 ? base / lum : Rgb(1.0f);

  if (diffuse_weight > 1e-5f) {
    // Subsurface scattering is approximated by its colour on a diffuse lobe.
    const float ss = std::clamp(c.subsurface, 0.0f, 1.0f);
    const Rgb diffuse_colour = base * (1.0f - ss) + rgb(c.subsurface_color) * ss;
    b.add(PrincipledDiffuseLobe{std::clamp(c.roughness, 0.0f, 1.0f)}, w * diffuse_colour * diffuse_weight);
    if (c.sheen > 1e-5f) {
      const Rgb sheen_colour = Rgb(1.0f) * (1.0f - c.sheen_tint) + tint * c.sheen_tint;
      b.add(SheenLobe{}, w * sheen_colour * (c.sheen * diffuse_weight), {SampleScale::Kind::Sheen, {}});
    }
  }
  if (specular_weight > 1e-5f && (c.specular > 1e-5f || metallic > 1e-5f)) {
    const Rgb spec_tint = Rgb(1.0f) * (1.0f - c.specular_tint) + tint * c.specular_tint;
    Fresnel f;
    f.mode = Fresnel::Mode::Principled;
    f.f0 = spec_tint * (c.specular * 0.08f) * (1.0f - metallic) + base * metallic;
    f.ior = 2.0f / (1.0f - std::sqrt(0.08f * std::max(c.specular, 0.0f))) - 1.0f;
    // Cycles 3.4 uses single-scattering GGX up to roughness 0.075 even for Multiscatter GGX.
    const MicrofacetDistribution d = blurred(distribution(Distribution::GGX, c.roughness, c.anisotropic), blur_alpha);
    if (c.distribution == Distribution::MultiscatterGGX && c.roughness > 0.075f)
      add_multiscatter_reflection(b, d, f, base, w * specular_weight, c.anisotropic_rotation);
    else
      add_reflection(b,
                     blurred(distribution(c.distribution == Distribution::MultiscatterGGX ? Distribution::GGX
                                                                                           : c.distribution,
                                          c.roughness, c.anisotropic),
                             blur_alpha),
                     f, w * specular_weight, c.anisotropic_rotation);
  }
  const float roughness = std::clamp(c.roughness, 0.0f, 1.0f);
  if (final_transmission > 1e-5f && c.distribution == Distribution::MultiscatterGGX && roughness > 0.05f) {
    // Cycles' Multiscatter GGX glass: Roughness only (Transmission Roughness unused),
    // the base colour on refractions.
    const Rgb cspec0 = base * c.specular_tint + Rgb(1.0f - c.specular_tint);
    add_multiscatter_glass(b, std::max(roughness * roughness, blur_alpha), c.ior, true, base, cspec0,
                           w * final_transmission);
  } else if (final_transmission > 1e-5f) {
    // Cycles' single-scattering glass: reflection of Roughness, white unless tinted
    // (cspec0), refraction of the base colour and, for GGX, Roughness combined with
    // Transmission Roughness (Multiscatter GGX up to 0.05: Roughness).
    const float refraction_roughness =
        c.distribution == Distribution::GGX
            ? 1.0f - (1.0f - roughness) * (1.0f - std::clamp(c.transmission_roughness, 0.0f, 1.0f))
            : roughness;
    Fresnel f;
    f.mode = Fresnel::Mode::Principled;
    f.f0 = min(max(base * c.specular_tint + Rgb(1.0f - c.specular_tint), Rgb(0.0f)), Rgb(1.0f));
    f.ior = std::max(c.ior, 1e-5f);
    add_split_glass(b, blurred(distribution(Distribution::GGX, roughness), blur_alpha),
                    blurred(distribution(Distribution::GGX, refraction_roughness), blur_alpha),
                    c.ior, f, w * final_transmission, w * base * final_transmission);
  }
  if (c.clearcoat > 1e-5f) {
    Fresnel f;
    f.mode = Fresnel::Mode::Principled;
    f.f0 = Rgb(0.04f);
    f.ior = 1.5f;
    const float r = std::clamp(c.clearcoat_roughness, 0.0f, 1.0f);
    const float alpha = std::max(r * r, blur_alpha);
    if (alpha < MicrofacetDistribution::kSmoothAlpha)
      b.add(SpecularReflectionLobe{f}, w * (0.25f * c.clearcoat), view_scale(f), w);
    else
      b.add(ClearcoatLobe{alpha, f}, w * (0.25f * c.clearcoat), view_scale(f), w);
  }
}

}  // namespace

Bsdf build_bsdf(const ClosureDesc* closures, std::size_t count, float blur_alpha) {
  Bsdf b;
  for (std::size_t i = 0; i < count; ++i) {
    const ClosureDesc& c = closures[i];
    const Rgb weight = rgb(c.weight) * max(rgb(c.color), Rgb(0.0f));
    switch (c.type) {
      case ClosureType::Diffuse:
        if (c.roughness > 0)
          b.add(OrenNayarLobe(c.roughness), weight);
        else
          b.add(LambertLobe{}, weight);
        break;
      case ClosureType::Glossy:
      case ClosureType::Anisotropic: {
        // Blender 3.4's Glossy BSDF is isotropic; its Anisotropic BSDF maps anisotropy its own way.
        const Rgb colour = rgb(c.color);
        const float anisotropy = c.type == ClosureType::Anisotropic ? c.anisotropic : 0.0f;
        const MicrofacetDistribution d =
            blurred(distribution(c.distribution, c.roughness, anisotropy, Anisotropy::Node), blur_alpha);
        if (c.distribution == Distribution::MultiscatterGGX)
          add_multiscatter_reflection(b, d, Fresnel{}, colour, weight, c.anisotropic_rotation);
        else
          add_reflection(b, d, Fresnel{}, weight, c.anisotropic_rotation);
        break;
      }
      case ClosureType::Glass:
        if (c.distribution == Distribution::MultiscatterGGX) {
          const float r = std::clamp(c.roughness, 0.0f, 1.0f);
          add_multiscatter_glass(b, std::max(r * r, blur_alpha), c.ior, false, rgb(c.color), Rgb(0.0f), weight);
        } else {
          const MicrofacetDistribution d = blurred(distribution(c.distribution, c.roughness), blur_alpha);
          add_split_glass(b, d, d, c.ior, Fresnel{}, weight, weight);
        }
        break;
      case ClosureType::Refraction:
        add_refraction(b, blurred(distribution(c.distribution, c.roughness), blur_alpha), c.ior, weight);
        break;
      case ClosureType::Translucent:
        b.add(TranslucentLobe{}, weight);
        break;
      case ClosureType::Principled:
        add_principled(b, c, blur_alpha);
        break;
      case ClosureType::Transparent:  // no lobe: the integrator passes through (RenderMaterial::transparency)
      case ClosureType::Holdout:      // no lobe: the camera's cut-out (RenderMaterial::holdout)
        break;
    }
  }
  return b;
}

}  // namespace strata
