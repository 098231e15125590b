// BSDF lobes (see bsdf/lobes.h and the conventions in bsdf/lobe.h).
#include "strata/bsdf/lobes.h"

#include <algorithm>
#include <bit>
#include <cmath>


namespace strata {

namespace {

float schlick_weight(float cos) {
  const float m = std::clamp(1.0f - cos, 0.0f, 1.0f);
  const float m2 = m * m;
  return m2 * m2 * m;
}

/// Cosine-weighted reflection (+z side) shared by the diffuse lobes.
std::optional<Vec3> cosine_reflection(const Vec3& wo, float u1, float u2) {
  if (wo.z <= 0) return std::nullopt;
  const Vec3 wi = sample_cosine_hemisphere(u1, u2);
  if (wi.z <= 0) return std::nullopt;
  return wi;
}

/// The microfacet reflection lobes' sampled direction: wo mirrored about a sampled
/// facet normal h, where h faces wo and the mirror direction stays above the surface.
std::optional<Vec3> reflect_on_facet(const Vec3& wo, const Vec3& h) {
  if (dot(wo, h) <= 0) return std::nullopt;
  const Vec3 wi = reflect(wo, h);
  if (wi.z <= 0) return std::nullopt;
  return wi;
}

float cosine_reflection_pdf(const Vec3& wo, const Vec3& wi) {
  return (wo.z > 0 && wi.z > 0) ? wi.z * kInvPi : 0.0f;
}

template <typename L>
std::optional<LobeSample> sample_by_cosine(const L& lobe, const Vec3& wo, float u1, float u2) {
  const auto wi = cosine_reflection(wo, u1, u2);
  if (!wi) return std::nullopt;
  const float pdf = cosine_reflection_pdf(wo, *wi);
  if (!(pdf > 0)) return std::nullopt;
  return LobeSample{*wi, lobe.eval(wo, *wi) / pdf, pdf, Scatter::Diffuse, false};
}

}  // namespace

// --- Lambert -------------------------------------------------------------------

Rgb LambertLobe::eval(const Vec3& wo, const Vec3& wi) const {
  return Rgb((wo.z > 0 && wi.z > 0) ? wi.z * kInvPi : 0.0f);
}
float LambertLobe::pdf(const Vec3& wo, const Vec3& wi) const { return cosine_reflection_pdf(wo, wi); }
std::optional<LobeSample> LambertLobe::sample(const Vec3& wo, float u1, float u2, float) const {
  return sample_by_cosine(*this, wo, u1, u2);
}

// --- Oren–Nayar ------------------------------------------------------------------

OrenNayarLobe::OrenNayarLobe(float sigma) {
  sigma = std::clamp(sigma, 0.0f, 1.0f);
  a = 1.0f / (kPi + (0.5f * kPi - 2.0f / 3.0f) * sigma);
  b = sigma * a;
}
Rgb OrenNayarLobe::eval(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0 || wi.z <= 0) return Rgb(0.0f);
  float t = dot(wo, wi) - wo.z * wi.z;
  if (t > 0) t /= std::max(wo.z, wi.z) + 1e-30f;
  return Rgb(wi.z * (a + b * t));
}
float OrenNayarLobe::pdf(const Vec3& wo, const Vec3& wi) const { return cosine_reflection_pdf(wo, wi); }
std::optional<LobeSample> OrenNayarLobe::sample(const Vec3& wo, float u1, float u2, float) const {
  return sample_by_cosine(*this, wo, u1, u2);
}

// --- Principled diffuse ----------------------------------------------------------

Rgb PrincipledDiffuseLobe::eval(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0 || wi.z <= 0) return Rgb(0.0f);
  const float fl = schlick_weight(wi.z), fv = schlick_weight(wo.z);
  const float f_diffuse = (1.0f - 0.5f * fl) * (1.0f - 0.5f * fv);
  const Vec3 h = normalize(wo + wi);
  const float ldoth = dot(wi, h);
  const float rr = 2.0f * roughness * ldoth * ldoth;
  const float f_retro = rr * (fl + fv + fl * fv * (rr - 1.0f));
  return Rgb(kInvPi * wi.z * (f_diffuse + f_retro));
}
float PrincipledDiffuseLobe::pdf(const Vec3& wo, const Vec3& wi) const { return cosine_reflection_pdf(wo, wi); }
std::optional<LobeSample> PrincipledDiffuseLobe::sample(const Vec3& wo, float u1, float u2, float) const {
  return sample_by_cosine(*this, wo, u1, u2);
}

// --- Sheen -----------------------------------------------------------------------

Rgb SheenLobe::eval(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0 || wi.z <= 0) return Rgb(0.0f);
  const Vec3 h = normalize(wo + wi);
  return Rgb(schlick_weight(dot(wi, h)) * wi.z);
}
float SheenLobe::pdf(const Vec3& wo, const Vec3& wi) const { return cosine_reflection_pdf(wo, wi); }
std::optional<LobeSample> SheenLobe::sample(const Vec3& wo, float u1, float u2, float) const {
  return sample_by_cosine(*this, wo, u1, u2);
}

// --- Translucent -----------------------------------------------------------------

Rgb TranslucentLobe::eval(const Vec3& wo, const Vec3& wi) const {
  return Rgb((wo.z > 0 && wi.z < 0) ? -wi.z * kInvPi : 0.0f);
}
float TranslucentLobe::pdf(const Vec3& wo, const Vec3& wi) const {
  return (wo.z > 0 && wi.z < 0) ? -wi.z * kInvPi : 0.0f;
}
std::optional<LobeSample> TranslucentLobe::sample(const Vec3& wo, float u1, float u2, float) const {
  if (wo.z <= 0) return std::nullopt;
  Vec3 wi = sample_cosine_hemisphere(u1, u2);
  wi.z = -wi.z;
  const float p = pdf(wo, wi);
  if (!(p > 0)) return std::nullopt;
  return LobeSample{wi, Rgb(1.0f), p, Scatter::Diffuse, false};
}

// --- Fresnel -----------------------------------------------------------------------

Rgb Fresnel::eval(float cos_h) const {
  switch (mode) {
    case Mode::One:
      return Rgb(1.0f);
    case Mode::Dielectric:
      return Rgb(fresnel_dielectric(cos_h, ior));
    case Mode::Principled: {
      // Cycles' interpolate_fresnel_color: the dielectric curve, renormalised to run
      // from f0 at normal incidence to 1 at grazing.
      const float F0 = fresnel_dielectric(1.0f, ior);
      const float fh = (fresnel_dielectric(cos_h, ior) - F0) / (1.0f - F0);
      return f0 * (1.0f - fh) + Rgb(fh);
    }
  }
  return Rgb(1.0f);
}

// --- Microfacet reflection -------------------------------------------------------

namespace {

float single_scatter_pdf(const MicrofacetDistribution& d, const Vec3& wo, const Vec3& wi) {
  Vec3 h = wo + wi;
  if (length_squared(h) == 0) return 0.0f;
  h = normalize(h);
  const float wo_h = dot(wo, h);
  return wo_h > 0 ? d.normal_pdf(wo, h) / (4.0f * wo_h) : 0.0f;
}

}  // namespace

void MicrofacetReflectionLobe::set_rotation(float radians) {
  rotation = {std::cos(radians), std::sin(radians)};
}

Rgb MicrofacetReflectionLobe::eval(const Vec3& wo, const Vec3& wi) const {
  return eval_rotated(rotation.to_rotated(wo), rotation.to_rotated(wi));
}
float MicrofacetReflectionLobe::pdf(const Vec3& wo, const Vec3& wi) const {
  return pdf_rotated(rotation.to_rotated(wo), rotation.to_rotated(wi));
}

Rgb MicrofacetReflectionLobe::eval_rotated(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0 || wi.z <= 0) return Rgb(0.0f);
  Rgb f(0.0f);
  Vec3 h = wo + wi;
  if (length_squared(h) > 0) {
    h = normalize(h);
    f = fresnel.eval(dot(wo, h)) * (dist.D(h) * dist.G(wo, wi) / (4.0f * wo.z));
  }
  return f;
}
float MicrofacetReflectionLobe::pdf_rotated(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0 || wi.z <= 0) return 0.0f;
  return single_scatter_pdf(dist, wo, wi);
}
std::optional<LobeSample> MicrofacetReflectionLobe::sample(const Vec3& wo_frame, float u1, float u2, float) const {
  const Vec3 wo = rotation.to_rotated(wo_frame);
  if (wo.z <= 0) return std::nullopt;
  const std::optional<Vec3> wi = reflect_on_facet(wo, dist.sample_normal(wo, u1, u2));
  if (!wi) return std::nullopt;
  const float p = pdf_rotated(wo, *wi);
  if (!(p > 0)) return std::nullopt;
  return LobeSample{rotation.from_rotated(*wi), eval_rotated(wo, *wi) / p, p, Scatter::Glossy, false};
}

// --- Clearcoat ----------------------------------------------------------------------

namespace {

constexpr float kClearcoatMaskingAlpha = 0.25f;

float ggx_g1(float cos_theta, float alpha) {
  const float c2 = cos_theta * cos_theta;
  return 2.0f / (1.0f + std::sqrt(1.0f + alpha * alpha * std::max(0.0f, 1.0f - c2) / c2));
}

}  // namespace

float ClearcoatLobe::D(const Vec3& h) const {
  if (h.z <= 0) return 0.0f;
  if (alpha >= 1.0f) return kInvPi;
  const float a2 = alpha * alpha;
  return (a2 - 1.0f) / (kPi * std::log(a2) * (1.0f + (a2 - 1.0f) * h.z * h.z));
}

Rgb ClearcoatLobe::eval(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0 || wi.z <= 0) return Rgb(0.0f);
  Vec3 h = wo + wi;
  if (length_squared(h) == 0) return Rgb(0.0f);
  h = normalize(h);
  const float G = ggx_g1(wo.z, kClearcoatMaskingAlpha) * ggx_g1(wi.z, kClearcoatMaskingAlpha);
  return fresnel.eval(dot(wo, h)) * (D(h) * G / (4.0f * wo.z));
}

float ClearcoatLobe::pdf(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0 || wi.z <= 0) return 0.0f;
  Vec3 h = wo + wi;
  if (length_squared(h) == 0) return 0.0f;
  h = normalize(h);
  if (dot(wo, h) <= 0) return 0.0f;
  // The visible-normal pdf of GTR1 with the masking term's G1, as Cycles 3.4 states it.
  return ggx_g1(wo.z, kClearcoatMaskingAlpha) * D(h) / (4.0f * wo.z);
}

std::optional<LobeSample> ClearcoatLobe::sample(const Vec3& wo, float u1, float u2, float) const {
  if (wo.z <= 0) return std::nullopt;
  // GGX's visible normals of the same alpha, weighted by GTR1's pdf above: what
  // Cycles 3.4 does, so a converged render equals Cycles' (which, where light
  // sampling and BSDF sampling meet, is brighter than the GTR1 lobe's integral).
  MicrofacetDistribution ggx;
  ggx.alpha_x = ggx.alpha_y = alpha;
  const std::optional<Vec3> wi = reflect_on_facet(wo, ggx.sample_normal(wo, u1, u2));
  if (!wi) return std::nullopt;
  const float p = pdf(wo, *wi);
  if (!(p > 0)) return std::nullopt;
  return LobeSample{*wi, eval(wo, *wi) / p, p, Scatter::Glossy, false};
}

// --- Microfacet dielectric (after pbrt-v4's DielectricBxDF, wo always on +z) ------

namespace {

/// The generalised half vector of (wo, wi) and whether the pair is a valid
/// reflection or refraction through it; etap is 1 for reflection.
bool dielectric_half_vector(const Vec3& wo, const Vec3& wi, float eta, Vec3& h, float& etap) {
  const bool reflection = wi.z > 0;
  etap = reflection ? 1.0f : eta;
  h = wi * etap + wo;
  if (wi.z == 0 || length_squared(h) == 0) return false;
  h = normalize(h);
  if (h.z < 0) h = -h;
  // Microfacets seen from behind by either direction contribute nothing.
  return !(dot(h, wi) * wi.z < 0 || dot(h, wo) * wo.z < 0);
}

/// Cycles 3.4's refraction closure (bsdf_microfacet_*_eval_transmit) evaluates every
/// pair on opposite sides through their generalised half vector, also where a facet
/// faces away from one of them or the facet reflects totally, which sample() never
/// produces: its value and pdf there, to match Cycles' next-event estimates.
bool cycles_refraction_half_vector(const Vec3& wo, const Vec3& wi, float eta, Vec3& h, float& denom) {
  if (wo.z <= 0 || wi.z >= 0) return false;
  const Vec3 ht = wi * eta + wo;
  if (length_squared(ht) == 0) return false;
  h = normalize(ht);
  if (h.z < 0) h = -h;
  denom = dot(wi, h) + dot(wo, h) / eta;
  return denom != 0;
}

}  // namespace

void MicrofacetDielectricLobe::split_probabilities(float cos_h, float& pr, float& pt) const {
  const float R = fresnel_dielectric(cos_h, eta);
  pr = reflect ? (fresnel ? R : 1.0f) : 0.0f;
  pt = refract && R < 1.0f ? (fresnel ? 1.0f - R : 1.0f) : 0.0f;
}

Rgb MicrofacetDielectricLobe::eval(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0) return Rgb(0.0f);
  if (!fresnel && !reflect) {
    Vec3 h;
    float denom;
    if (!cycles_refraction_half_vector(wo, wi, eta, h, denom)) return Rgb(0.0f);
    const float ft = dist.D(h) * dist.G(wo, wi) * std::abs(dot(wi, h) * dot(wo, h) / (wo.z * denom * denom));
    return Rgb(ft);  // as Cycles: no radiance 1 / eta^2 (it cancels on closed objects)
  }
  Vec3 h;
  float etap;
  if (!dielectric_half_vector(wo, wi, eta, h, etap)) return Rgb(0.0f);
  const float F = fresnel_dielectric(dot(wo, h), eta);
  if (wi.z > 0) {
    if (!reflect) return Rgb(0.0f);
    return Rgb(dist.D(h) * dist.G(wo, wi) * (fresnel ? F : 1.0f) / (4.0f * wo.z));
  }
  if (!refract || F >= 1.0f) return Rgb(0.0f);
  const float denom = dot(wi, h) + dot(wo, h) / etap;
  const float ft = dist.D(h) * (fresnel ? 1.0f - F : 1.0f) * dist.G(wo, wi) *
                   std::abs(dot(wi, h) * dot(wo, h) / (wo.z * denom * denom));
  // Cycles carries no radiance 1 / eta^2 across an interface (it cancels on closed
  // objects; an open glass plane is as bright as in Cycles only without it).
  return Rgb(ft);
}

float MicrofacetDielectricLobe::pdf(const Vec3& wo, const Vec3& wi) const {
  if (wo.z <= 0) return 0.0f;
  if (!fresnel && !reflect) {
    Vec3 h;
    float denom;
    if (!cycles_refraction_half_vector(wo, wi, eta, h, denom)) return 0.0f;
    if (dist.model == MicrofacetModel::Beckmann) return dist.D(h) * h.z * std::abs(dot(wi, h)) / (denom * denom);
    return dist.G1(wo) * std::abs(dot(wo, h)) * dist.D(h) / wo.z * std::abs(dot(wi, h)) / (denom * denom);
  }
  Vec3 h;
  float etap;
  if (!dielectric_half_vector(wo, wi, eta, h, etap)) return 0.0f;
  float pr, pt;
  split_probabilities(dot(wo, h), pr, pt);
  if (!(pr + pt > 0)) return 0.0f;
  if (wi.z > 0) return reflect ? dist.normal_pdf(wo, h) / (4.0f * std::abs(dot(wo, h))) * pr / (pr + pt) : 0.0f;
  if (!refract) return 0.0f;
  const float denom = dot(wi, h) + dot(wo, h) / etap;
  return dist.normal_pdf(wo, h) * std::abs(dot(wi, h)) / (denom * denom) * pt / (pr + pt);
}

std::optional<LobeSample> MicrofacetDielectricLobe::sample(const Vec3& wo, float u1, float u2, float uc) const {
  if (wo.z <= 0) return std::nullopt;
  const Vec3 h = dist.sample_normal(wo, u1, u2);
  float pr, pt;
  split_probabilities(dot(wo, h), pr, pt);
  if (!(pr + pt > 0)) return std::nullopt;
  Vec3 wi;
  if (uc < pr / (pr + pt)) {
    wi = strata::reflect(wo, h);
    if (wi.z <= 0) return std::nullopt;
  } else {
    if (!strata::refract(wo, h, eta, wi) || wi.z >= 0) return std::nullopt;
  }
  const float p = pdf(wo, wi);
  if (!(p > 0)) return std::nullopt;
  return LobeSample{wi, eval(wo, wi) / p, p, Scatter::Glossy, false};
}

// --- Multiscatter GGX (random walk) -----------------------------------------------

namespace {

/// How each random-walk lobe meets its walk: the frame the walk runs in, the pairs
/// of directions it scatters between, and the walk's functions.
template <typename Lobe>
struct WalkOf;

template <>
struct WalkOf<MultiscatterGgxLobe> {
  using L = MultiscatterGgxLobe;
  /// Reflection only. Where the stand-in pdf is 0 no walk runs, so it draws none of
  /// the path's numbers there.
  static bool misses(const Vec3& wo, const Vec3& wi) { return wo.z <= 0 || wi.z <= 0; }
  static constexpr bool kWalksOnlyWithPdf = true;
  static Vec3 to_walk(const L& l, const Vec3& v) { return l.rotation.to_rotated(v); }
  static Vec3 from_walk(const L& l, const Vec3& v) { return l.rotation.from_rotated(v); }
  static float pdf(const L& l, const Vec3& wo, const Vec3& wi) {
    return walk_conductor_pdf(wo, wi, l.alpha_x, l.alpha_y);
  }
  static Rgb eval(const L& l, const Vec3& wo, const Vec3& wi, WalkRandom& walk) {
    return walk_conductor_eval(wo, wi, l.alpha_x, l.alpha_y, l.eta, l.colours, walk);
  }
  static bool sample(const L& l, const Vec3& wo, WalkRandom& walk, WalkSample& s) {
    return walk_conductor_sample(wo, l.alpha_x, l.alpha_y, l.eta, l.colours, walk, s);
  }
};

template <>
struct WalkOf<MultiscatterGgxGlassLobe> {
  using L = MultiscatterGgxGlassLobe;
  /// Either side of the interface, in the lobe's own frame.
  static bool misses(const Vec3& wo, const Vec3& wi) { return wo.z <= 0 || wi.z == 0; }
  static constexpr bool kWalksOnlyWithPdf = false;
  static Vec3 to_walk(const L&, const Vec3& v) { return v; }
  static Vec3 from_walk(const L&, const Vec3& v) { return v; }
  static float pdf(const L& l, const Vec3& wo, const Vec3& wi) { return walk_dielectric_pdf(wo, wi, l.alpha, l.eta); }
  static Rgb eval(const L& l, const Vec3& wo, const Vec3& wi, WalkRandom& walk) {
    return walk_dielectric_eval(wo, wi, l.alpha, l.eta, l.colours, walk);
  }
  static bool sample(const L& l, const Vec3& wo, WalkRandom& walk, WalkSample& s) {
    return walk_dielectric_sample(wo, l.alpha, l.eta, l.colours, walk, s);
  }
};

std::uint32_t sample_seed(float u1, float u2, float uc) {
  return walk_seed(std::bit_cast<std::uint32_t>(u1), std::bit_cast<std::uint32_t>(u2), std::bit_cast<std::uint32_t>(uc));
}

}  // namespace

template <typename Lobe>
Rgb RandomWalkLobe<Lobe>::eval(const Vec3& wo, const Vec3& wi) const {
  WalkRandom walk = WalkRandom::seeded(walk_seed(wo, wi));
  return eval(wo, wi, walk);
}

template <typename Lobe>
Rgb RandomWalkLobe<Lobe>::eval(const Vec3& wo, const Vec3& wi, WalkRandom& walk) const {
  using W = WalkOf<Lobe>;
  const Lobe& lobe = static_cast<const Lobe&>(*this);
  if (W::misses(wo, wi)) return Rgb(0.0f);
  if (W::kWalksOnlyWithPdf && !(pdf(wo, wi) > 0)) return Rgb(0.0f);
  return W::eval(lobe, W::to_walk(lobe, wo), W::to_walk(lobe, wi), walk);
}

template <typename Lobe>
float RandomWalkLobe<Lobe>::pdf(const Vec3& wo, const Vec3& wi) const {
  using W = WalkOf<Lobe>;
  const Lobe& lobe = static_cast<const Lobe&>(*this);
  if (W::misses(wo, wi)) return 0.0f;
  return std::max(0.0f, W::pdf(lobe, W::to_walk(lobe, wo), W::to_walk(lobe, wi)));
}

template <typename Lobe>
std::optional<LobeSample> RandomWalkLobe<Lobe>::sample(const Vec3& wo, float u1, float u2, float uc) const {
  WalkRandom walk = WalkRandom::seeded(sample_seed(u1, u2, uc));
  return sample(wo, walk);
}

template <typename Lobe>
std::optional<LobeSample> RandomWalkLobe<Lobe>::sample(const Vec3& wo, WalkRandom& walk) const {
  using W = WalkOf<Lobe>;
  const Lobe& lobe = static_cast<const Lobe&>(*this);
  if (wo.z <= 0) return std::nullopt;
  WalkSample s;
  if (!W::sample(lobe, W::to_walk(lobe, wo), walk, s)) return std::nullopt;
  const Vec3 wi = W::from_walk(lobe, s.wi);
  const float p = pdf(wo, wi);
  if (W::misses(wo, wi) || !(p > 0) || is_black(s.weight)) return std::nullopt;
  return LobeSample{wi, s.weight, p, Scatter::Glossy, false};
}

template struct RandomWalkLobe<MultiscatterGgxLobe>;
template struct RandomWalkLobe<MultiscatterGgxGlassLobe>;

void MultiscatterGgxLobe::set_rotation(float radians) {
  rotation = {std::cos(radians), std::sin(radians)};
}

// --- Delta lobes -------------------------------------------------------------------

std::optional<LobeSample> SpecularReflectionLobe::sample(const Vec3& wo, float, float, float) const {
  if (wo.z <= 0) return std::nullopt;
  return LobeSample{{-wo.x, -wo.y, wo.z}, fresnel.eval(wo.z), 1.0f, Scatter::Singular, true};
}

std::optional<LobeSample> SpecularDielectricLobe::sample(const Vec3& wo, float, float, float uc) const {
  if (wo.z <= 0) return std::nullopt;
  const float R = fresnel_dielectric(wo.z, eta), T = 1.0f - R;
  // Without `fresnel`, each side that is allowed (and refraction outside total
  // internal reflection) carries all light: the closure's weight holds the Fresnel.
  const float fr = fresnel ? R : 1.0f, ft = fresnel ? T : (R < 1.0f ? 1.0f : 0.0f);
  const float pr = reflect ? fr : 0.0f, pt = refract ? ft : 0.0f;
  if (!(pr + pt > 0)) return std::nullopt;
  if (uc < pr / (pr + pt)) {
    // Weight R / P(reflect): 1 for glass, the Fresnel loss when refraction is off.
    return LobeSample{{-wo.x, -wo.y, wo.z}, Rgb(fr / (pr / (pr + pt))), pr / (pr + pt), Scatter::Singular, true};
  }
  Vec3 wi;
  if (!strata::refract(wo, {0, 0, 1}, eta, wi)) return std::nullopt;
  const float p = pt / (pr + pt);
  return LobeSample{wi, Rgb(ft / p), p, Scatter::Singular, true};  // no 1 / eta^2, as Cycles
}

}  // namespace strata
