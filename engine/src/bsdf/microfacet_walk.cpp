// The GGX microsurface random walk (see bsdf/microfacet_walk.h). Names follow the
// paper: a ray `wr` travelling into the microsurface at height `hr`, its Smith
// lambda, the height's cumulative C1 and the masking G1 of the way up.
#include "strata/bsdf/microfacet_walk.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "strata/bsdf/microfacet.h"

namespace strata {

namespace {

constexpr int kMaxOrder = 10;

float saturate(float x) { return std::clamp(x, 0.0f, 1.0f); }
float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }

/// Fresnel of a dielectric for |cos|, 1 under total internal reflection.
float fresnel(float cos_i, float eta) { return fresnel_dielectric(std::abs(cos_i), eta); }

/// Cycles' Principled Fresnel colour: cspec0 at normal incidence, white at grazing.
Rgb principled_fresnel(float cos_h, float eta, float f0, const Rgb& cspec0) {
  const float fh = (fresnel(cos_h, eta) - f0) / (1.0f - f0);
  return cspec0 * (1.0f - fh) + Rgb(fh);
}

float ggx_d(const Vec3& m, float ax, float ay) {
  if (ax == ay) {
    const float z2 = m.z * m.z, a2 = ax * ax;
    const float t = (1.0f - z2) + a2 * z2;
    return a2 / std::max(kPi * t * t, 1e-7f);
  }
  const float sx = m.x / ax, sy = m.y / ay;
  const float t = m.z * m.z + sx * sx + sy * sy;
  return 1.0f / std::max(kPi * t * t * ax * ay, 1e-7f);
}

/// Smith's lambda on the whole sphere: negative for rays going down (-1 - Lambda(-w)).
float lambda(const Vec3& w, float ax, float ay) {
  if (w.z > 0.9999f) return 0.0f;
  if (w.z < -0.9999f) return -0.9999f;
  const float inv_z2 = 1.0f / std::max(w.z * w.z, 1e-7f);
  const float wx = w.x * ax, wy = w.y * ay;
  float v = std::sqrt(1.0f + (wx * wx + wy * wy) * inv_z2);
  if (w.z <= 0.0f) v = -v;
  return 0.5f * (v - 1.0f);
}

// Uniform height distribution on [-1, 1]: its CDF and inverse.
float c1(float h) { return saturate(0.5f * (h + 1.0f)); }
float inv_c1(float c) { return 2.0f * saturate(c) - 1.0f; }

/// Masking of a ray going up from a height of CDF c.
float masking(const Vec3& w, float c, float lam) {
  if (w.z > 0.9999f) return 1.0f;
  if (w.z < 1e-5f) return 0.0f;
  return std::pow(c, lam);
}

/// The height of the next intersection of ray wr; false when it escapes.
bool next_height(const Vec3& wr, float& h, float& c, float& g1, float lam, float u) {
  if (wr.z > 0.9999f) return false;
  if (wr.z < -0.9999f) {
    c *= u;
    h = inv_c1(c);
    g1 = masking(wr, c, lam);
  } else if (std::abs(wr.z) >= 1e-4f) {
    if (u > 1.0f - g1) return false;
    c = lam >= 0.0f ? 1.0f : c * std::pow(1.0f - u, -1.0f / lam);
    h = inv_c1(c);
    g1 = masking(wr, c, lam);
  }
  return true;
}

/// Slopes of GGX (alpha 1) visible from a direction of cosine cos_i, which may be
/// negative (a ray going up meets the facets that face it): Heitz & d'Eon 2014's
/// inversion of the slope CDF in x and the fitted inverse in y.
void visible_slopes(float cos_i, float u1, float u2, float& sx, float& sy) {
  if (cos_i > 0.9999f || std::abs(cos_i) < 1e-6f) {
    const float r = std::sqrt(u1 / std::max(1.0f - u1, 1e-7f)), phi = 2.0f * kPi * u2;
    sx = r * std::cos(phi);
    sy = r * std::sin(phi);
    return;
  }
  sx = sy = 0.0f;
  const float tan_i = safe_sqrt(1.0f - cos_i * cos_i) / cos_i;
  const float projected = 0.5f * (cos_i + 1.0f);
  if (projected < 1e-4f) return;
  const float a = 2.0f * u1 * projected / cos_i - 1.0f;
  float t = a * a - 1.0f;
  if (std::abs(t) < 1e-7f) return;
  t = 1.0f / t;
  const float d = safe_sqrt(tan_i * tan_i * t * t - (a * a - tan_i * tan_i) * t);
  const float x2 = tan_i * t + d;
  sx = (a < 0.0f || x2 > 1.0f / tan_i) ? tan_i * t - d : x2;
  const bool upper = u2 >= 0.5f;
  const float v = upper ? 2.0f * (u2 - 0.5f) : 2.0f * (0.5f - u2);
  const float z = (v * (v * (v * 0.27385f - 0.73369f) + 0.46341f)) /
                  (v * (v * (v * 0.093073f + 0.309420f) - 1.0f) + 0.597999f);
  sy = (upper ? 1.0f : -1.0f) * z * std::sqrt(1.0f + sx * sx);
}

/// A visible normal of the microsurface for direction w (any hemisphere).
Vec3 visible_normal(const Vec3& w, float ax, float ay, float u1, float u2) {
  const Vec3 w11 = normalize(Vec3{ax * w.x, ay * w.y, w.z});
  float s11x, s11y;
  visible_slopes(w11.z, u1, u2, s11x, s11y);
  const float len = std::sqrt(w11.x * w11.x + w11.y * w11.y);
  const float cp = len > 0 ? w11.x / len : 1.0f, sp = len > 0 ? w11.y / len : 0.0f;
  const float sx = ax * (cp * s11x - sp * s11y), sy = ay * (sp * s11x + cp * s11y);
  return normalize(Vec3{-sx, -sy, 1.0f});
}

/// Light a conductor facet sends from ray w (with its lambda) towards wo, per unit
/// of the ray's projected area.
float conductor_phase(const Vec3& w, float lam, const Vec3& wo, float ax, float ay) {
  if (w.z > 0.9999f) return 0.0f;
  const Vec3 wh = normalize(wo - w);
  if (wh.z < 0.0f) return 0.0f;
  const float area = w.z < -0.9999f ? 1.0f : lam * w.z;
  const float c = dot(-w, wh);
  if (c < 0.0f) return 0.0f;
  return c * 0.25f / std::max(area * c, 1e-7f) * ggx_d(wh, ax, ay);
}

/// The same for a dielectric facet: reflection towards wo (wo_outside) or refraction.
float dielectric_phase(const Vec3& w, float lam, const Vec3& wo, bool wo_outside, float alpha, float eta) {
  if (w.z > 0.9999f) return 0.0f;
  const float area = w.z < -0.9999f ? 1.0f : lam * w.z;
  if (wo_outside) {
    const Vec3 wh = normalize(wo - w);
    if (wh.z < 0.0f) return 0.0f;
    const float c = dot(-w, wh);
    return fresnel(c, eta) * std::max(0.0f, c) * ggx_d(wh, alpha, alpha) * 0.25f / (area * c);
  }
  Vec3 wh = normalize(wo * eta - w);
  if (wh.z < 0.0f) wh = -wh;
  const float c = dot(-w, wh), co = dot(wo, wh);
  if (c < 0.0f) return 0.0f;
  const float t = c + eta * co;
  return (1.0f - fresnel(c, eta)) * std::max(0.0f, c) * std::max(0.0f, -co) * ggx_d(wh, alpha, alpha) /
         (area * t * t);
}

/// Reflects or refracts w (pointing away from the facet m) by the facet's Fresnel.
Vec3 dielectric_bounce(const Vec3& w, float eta, const Vec3& m, float u, bool& reflected) {
  const float c = dot(w, m);
  reflected = u < fresnel(c, eta);
  if (reflected) return m * (2.0f * c) - w;
  const float inv = 1.0f / eta;
  const float ct = -safe_sqrt(1.0f - (1.0f - c * c) * inv * inv);
  return normalize(m * (c * inv + ct) - w * inv);
}

float beta_function(float x, float y) { return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y)); }

/// Cycles 3.4's fits of single-scattering GGX's albedo (reflection, and
/// transmission through an interface of index ior), which split its stand-in pdf.
float single_albedo(float r) {
  float albedo = 0.806495f * std::exp(-1.98712f * r * r) + 0.199531f;
  albedo -= ((((((1.76741f * r - 8.43891f) * r + 15.784f) * r - 14.398f) * r + 6.45221f) * r - 1.19722f) * r +
             0.027803f) * r + 0.00568739f;
  return saturate(albedo);
}
float single_transmission_albedo(float a, float ior) {
  if (ior < 1.0f) ior = 1.0f / ior;
  a = saturate(a);
  ior = std::clamp(ior, 1.0f, 3.0f);
  const float i1 = 0.0476898f * std::exp(-0.978352f * (ior - 0.65657f) * (ior - 0.65657f)) - 0.033756f * ior + 0.993261f;
  const float r1 = (((0.116991f * a - 0.270369f) * a + 0.0501366f) * a - 0.00411511f) * a + 1.00008f;
  const float i2 = (((-2.08704f * ior + 26.3298f) * ior - 127.906f) * ior + 292.958f) * ior - 287.946f +
                   199.803f / (ior * ior) - 101.668f / (ior * ior * ior);
  const float r2 = ((((5.3725f * a - 24.9307f) * a + 22.7437f) * a - 3.40751f) * a + 0.0986325f) * a + 0.00493504f;
  return saturate(1.0f + i2 * r2 * 0.0019127f - (1.0f - i1) * (1.0f - r1) * 9.3205f);
}

/// splitmix64's finaliser.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint32_t walk_seed(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  std::uint64_t h = 0x6a09e667f3bcc909ULL;
  for (const std::uint32_t k : {a, b, c, d}) h = mix64(h ^ (k + 0x9e3779b97f4a7c15ULL));
  return std::uint32_t(h ^ (h >> 32));
}

std::uint32_t walk_seed(const Vec3& wo, const Vec3& wi) {
  using std::bit_cast;
  return walk_seed(walk_seed(bit_cast<std::uint32_t>(wo.x), bit_cast<std::uint32_t>(wo.y),
                             bit_cast<std::uint32_t>(wo.z)),
                   bit_cast<std::uint32_t>(wi.x), bit_cast<std::uint32_t>(wi.y), bit_cast<std::uint32_t>(wi.z));
}

// --- The walk over the microsurface ------------------------------------------------

namespace {

/// Where a walk's ray is: its direction into the microsurface, Smith lambda, height,
/// the height's CDF and masking, which side of a dielectric it travels on, and the
/// light it still carries.
struct WalkRay {
  Vec3 w;
  float lambda = 0.0f;
  float height = 1.0f, cdf = 1.0f, g1 = 0.0f;
  bool outside = true;
  Rgb throughput{1.0f};
};

/// What eval() sends light towards: the other direction, its lambda and its side.
struct EvalTarget {
  Vec3 wo;
  float lambda_o;
  bool outside_o = true;
};

/// The microsurface the walks of one lobe run on. Conductors and dielectrics differ
/// only in how a facet turns the ray and how much of the ray's light it sends
/// towards a direction; the walks below are one loop for both.
struct Facets {
  float ax, ay;
  float eta;  ///< of the Principled Fresnel (conductor), of the interface (dielectric)
  float f0;   ///< that Fresnel at normal incidence
  const WalkColours& col;
  Rgb fresnel_colour(const Vec3& w_in, const Vec3& m) const {
    return principled_fresnel(dot(w_in, m), eta, f0, col.cspec0);
  }
};

struct ConductorFacets : Facets {
  /// Every facet reflects.
  bool turn(WalkRay& r, const Vec3& m, WalkRandom&) const {
    r.w = reflect(-r.w, m);
    return true;
  }
  /// Light of a later bounce towards t.wo; Cycles weights it by the throughput twice.
  Rgb light_towards(const WalkRay& r, int order, const Rgb& eval, const EvalTarget& t) const {
    if (order == 0) return eval;  // the single scattering is in closed form
    const Rgb phase = r.throughput * conductor_phase(r.w, r.lambda, t.wo, ax, ay);
    return eval + r.throughput * phase * masking(t.wo, c1(r.height), t.lambda_o);
  }
};

struct DielectricFacets : Facets {
  /// A facet reflects or refracts by its Fresnel; crossing the interface turns the
  /// walk's frame over (C1 is kept, as Cycles keeps it).
  bool turn(WalkRay& r, const Vec3& m, WalkRandom& rng) const {
    bool reflected;
    r.w = dielectric_bounce(-r.w, r.outside ? eta : 1.0f / eta, m, rng.uniform(), reflected);
    if (!reflected) {
      r.outside = !r.outside;
      r.w = -r.w;
      r.height = -r.height;
    }
    return reflected;
  }
  /// With the Fresnel colour Cycles replaces even the closed-form single scattering
  /// by the walk's first bounce.
  Rgb light_towards(const WalkRay& r, int order, const Rgb& eval, const EvalTarget& t) const {
    if (order == 0 && !col.fresnel) return eval;
    const float phase = r.outside ? dielectric_phase(r.w, r.lambda, t.wo, t.outside_o, ax, eta)
                                  : dielectric_phase(r.w, r.lambda, -t.wo, !t.outside_o, ax, 1.0f / eta);
    const Rgb term = r.throughput * (phase * masking(t.outside_o ? t.wo : -t.wo,
                                                     c1(r.outside == t.outside_o ? r.height : -r.height), t.lambda_o));
    return order == 0 ? term : eval + term;
  }
};

/// eval()'s walk: from ray r (the closed-form part already in `eval`), every bounce
/// adds the light it sends towards the target (next-event estimation on the
/// microsurface).
template <typename F>
Rgb add_bounces_towards(const F& facets, WalkRay r, Rgb eval, const EvalTarget& target, WalkRandom& rng) {
  const WalkColours& col = facets.col;
  for (int order = 0; order < kMaxOrder; ++order) {
    if (!next_height(r.w, r.height, r.cdf, r.g1, r.lambda, rng.uniform())) break;
    const float uy = rng.uniform(), ux = rng.uniform();
    const Vec3 m = visible_normal(-r.w, facets.ax, facets.ay, ux, uy);
    eval = facets.light_towards(r, order, eval, target);
    if (order + 1 == kMaxOrder) break;
    const Vec3 w_in = -r.w;
    const bool reflected = facets.turn(r, m, rng);
    if (col.fresnel && !reflected)
      r.throughput *= col.color;
    else if (col.fresnel && order > 0)
      r.throughput *= facets.fresnel_colour(w_in, m);
    r.lambda = lambda(r.w, facets.ax, facets.ay);
    if (!col.fresnel) r.throughput *= col.color;
    r.cdf = c1(r.height);
    r.g1 = masking(r.w, r.cdf, r.lambda);
  }
  return eval;
}

/// sample()'s walk: from the viewer until the ray escapes (false: not within
/// kMaxOrder bounces); the first bounce's colour is in the closure's weight.
template <typename F>
bool walk_out(const F& facets, const Vec3& wo_view, WalkRandom& rng, WalkSample& out) {
  const WalkColours& col = facets.col;
  WalkRay r;
  r.w = -wo_view;
  r.lambda = lambda(r.w, facets.ax, facets.ay);
  for (int order = 0; order < kMaxOrder; ++order) {
    if (!next_height(r.w, r.height, r.cdf, r.g1, r.lambda, rng.uniform())) {
      out = {r.outside ? r.w : -r.w, r.throughput};
      return true;
    }
    const float uy = rng.uniform(), ux = rng.uniform();
    const Vec3 m = visible_normal(-r.w, facets.ax, facets.ay, ux, uy);
    if (!col.fresnel && order > 0) r.throughput *= col.color;
    const Vec3 w_in = -r.w;
    const bool reflected = facets.turn(r, m, rng);
    if (col.fresnel) {
      if (!reflected) {
        r.throughput *= col.color;
      } else {
        const Rgb f = facets.fresnel_colour(w_in, m);
        r.throughput = order == 0 ? f : r.throughput * f;
      }
    }
    r.lambda = lambda(r.w, facets.ax, facets.ay);
    r.g1 = masking(r.w, r.cdf, r.lambda);
  }
  return false;
}

}  // namespace

// --- Conductor --------------------------------------------------------------------

Rgb walk_conductor_eval(const Vec3& wo_view, const Vec3& wi_light, float ax, float ay, float eta,
                        const WalkColours& col, WalkRandom& rng) {
  // The walk starts from the shallower direction (less noise); f cos is swapped back.
  Vec3 wi = wo_view, wo = wi_light;  // the walk's names: enters along wi, leaves towards wo
  const bool swapped = wo.z < wi.z;
  if (swapped) std::swap(wi, wo);
  if (wi.z < 1e-5f || wo.z < 1e-5f) return Rgb(0.0f);

  WalkRay r;
  r.w = -wi;
  r.lambda = lambda(-wi, ax, ay);
  const float lambda_o = lambda(wo, ax, ay);
  const Vec3 wh = normalize(wi + wo);
  // Single scattering in closed form, height-correlated masking.
  Rgb eval(1.0f / (1.0f - (r.lambda + 1.0f) + lambda_o) * 0.25f / wi.z * ggx_d(wh, ax, ay));
  const ConductorFacets facets{{ax, ay, eta, fresnel(1.0f, eta), col}};
  if (col.fresnel) {
    r.throughput = facets.fresnel_colour(wi, wh);
    eval *= r.throughput;
  }
  eval = add_bounces_towards(facets, r, eval, {wo, lambda_o}, rng);
  if (swapped) eval *= std::abs(wi.z / wo.z);
  return eval;
}

bool walk_conductor_sample(const Vec3& wo_view, float ax, float ay, float eta, const WalkColours& col,
                           WalkRandom& rng, WalkSample& out) {
  return walk_out(ConductorFacets{{ax, ay, eta, fresnel(1.0f, eta), col}}, wo_view, rng, out);
}

float walk_conductor_pdf(const Vec3& wo, const Vec3& wi, float ax, float ay) {
  const float d = ggx_d(normalize(wo + wi), ax, ay);
  const float single = 0.25f * d / std::max((1.0f + lambda(wo, ax, ay)) * wo.z, 1e-7f);
  const float albedo = single_albedo(ax == ay ? ax : std::sqrt(ax * ay));
  return albedo * single + (1.0f - albedo) * wi.z * kInvPi;
}

// --- Dielectric -------------------------------------------------------------------

Rgb walk_dielectric_eval(const Vec3& wo_view, const Vec3& wi_light, float alpha, float eta, const WalkColours& col_in,
                         WalkRandom& rng) {
  const bool outside_o = wi_light.z > 0;  // the light is on the viewer's side: reflection
  // Cycles applies the Principled Fresnel colours to reflection only.
  WalkColours col = col_in;
  if (!outside_o) col.fresnel = false;
  Vec3 wi = wo_view, wo = wi_light;
  bool swapped = false;
  if (wi.z * wo.z < 0.0f) {
    if (-wo.z < wi.z) {  // a transmission seen from the shallower side (eta kept, as Cycles)
      swapped = true;
      const Vec3 t = -wo;
      wo = -wi;
      wi = t;
    }
  } else if (wo.z < wi.z) {
    swapped = true;
    std::swap(wi, wo);
  }
  if (wi.z < 1e-5f || (wo.z < 1e-5f && outside_o) || (wo.z > -1e-5f && !outside_o)) return Rgb(0.0f);

  WalkRay r;
  r.w = -wi;
  r.lambda = lambda(-wi, alpha, alpha);
  const float lambda_o = lambda(outside_o ? wo : -wo, alpha, alpha);
  float single = dielectric_phase(-wi, r.lambda, wo, outside_o, alpha, eta);
  single *= outside_o ? -r.lambda / (lambda_o - r.lambda) : -r.lambda * beta_function(-r.lambda, lambda_o + 1.0f);
  Rgb eval(single);
  const DielectricFacets facets{{alpha, alpha, eta, fresnel(1.0f, eta), col}};
  if (col.fresnel) {
    r.throughput = facets.fresnel_colour(wi, normalize(wi + wo));
    eval *= r.throughput;
  }
  eval = add_bounces_towards(facets, r, eval, {wo, lambda_o, outside_o}, rng);
  if (swapped) eval *= std::abs(wi.z / wo.z);
  return eval;
}

bool walk_dielectric_sample(const Vec3& wo_view, float alpha, float eta, const WalkColours& col, WalkRandom& rng,
                            WalkSample& out) {
  return walk_out(DielectricFacets{{alpha, alpha, eta, fresnel(1.0f, eta), col}}, wo_view, rng, out);
}

float walk_dielectric_pdf(const Vec3& wo, const Vec3& wi, float alpha, float eta) {
  const bool reflection = wo.z * wi.z > 0.0f;
  Vec3 wh = wo + (reflection ? wi : wi * eta);
  const float wh_len = length(wh);
  if (!(wh_len > 0)) return 0.0f;
  wh = wh / wh_len;
  if (wh.z < 0.0f) wh = -wh;
  const Vec3 r_wo = wo.z < 0.0f ? -wo : wo;
  const float lam = lambda(r_wo, alpha, alpha);
  const float d = ggx_d(wh, alpha, alpha);
  const float f = fresnel(dot(r_wo, wh), eta);
  const float multi = std::abs(wi.z * kInvPi);
  if (reflection) {
    const float single = 0.25f * d / std::max((1.0f + lam) * r_wo.z, 1e-7f);
    const float albedo = single_albedo(alpha);
    return f * (albedo * single + (1.0f - albedo) * multi);
  }
  const float single =
      std::abs(dot(r_wo, wh) * dot(wi, wh) * d * eta * eta / std::max((1.0f + lam) * r_wo.z * wh_len * wh_len, 1e-7f));
  const float albedo = single_transmission_albedo(alpha, eta);
  return (1.0f - f) * (albedo * single + (1.0f - albedo) * multi);
}

}  // namespace strata
