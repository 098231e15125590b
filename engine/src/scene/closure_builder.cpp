// From Blender's BSDF nodes to lobes, as Cycles 3.4's svm_closure.h sets its closures
// up (see scene/closure_builder.h).
#include "strata/scene/closure_builder.h"

#include <algorithm>
#include <cmath>

namespace strata {

namespace {

Rgb rgb(const Color3& c) { return {c.r, c.g, c.b}; }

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

/// Cycles' Principled Fresnel: `f0` at normal incidence, white at grazing.
Fresnel principled_fresnel(const Rgb& f0, float ior) {
  Fresnel f;
  f.mode = Fresnel::Mode::Principled;
  f.f0 = f0;
  f.ior = ior;
  return f;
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

Rgb unit_clamped(const Rgb& c) { return min(max(c, Rgb(0.0f)), Rgb(1.0f)); }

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
  lobe.colours.color = unit_clamped(colour);
  lobe.colours.cspec0 = unit_clamped(f.f0);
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
  lobe.colours.color = unit_clamped(colour);
  lobe.colours.cspec0 = unit_clamped(cspec0);
  const SampleScale scale = principled ? view_scale(principled_fresnel(lobe.colours.cspec0, eta)) : SampleScale{};
  b.add(lobe, weight, scale);
}

// --- The Principled BSDF (v1) -------------------------------------------------------

/// How Cycles 3.4 shares a Principled BSDF's weight out between its layers.
struct PrincipledLayers {
  Rgb weight, base, tint;  ///< the node's weight, its base colour, and that colour at luminance 1
  float metallic, roughness;
  float diffuse, transmission, specular;  ///< each layer's share
};

PrincipledLayers principled_layers(const ClosureDesc& c) {
  PrincipledLayers l;
  l.weight = rgb(c.weight);
  l.base = max(rgb(c.color), Rgb(0.0f));
  l.metallic = std::clamp(c.metallic, 0.0f, 1.0f);
  l.roughness = std::clamp(c.roughness, 0.0f, 1.0f);
  const float transmission = std::clamp(c.transmission, 0.0f, 1.0f);
  l.diffuse = (1.0f - l.metallic) * (1.0f - transmission);
  l.transmission = transmission * (1.0f - l.metallic);
  l.specular = 1.0f - l.transmission;
  const float lum = luminance(l.base);
  l.tint = lum > 0 ? l.base / lum : Rgb(1.0f);
  return l;
}

/// Diffuse with retro-reflection, and sheen over it. Subsurface scattering is
/// approximated by its colour on the diffuse lobe.
void add_principled_diffuse(Bsdf& b, const ClosureDesc& c, const PrincipledLayers& l) {
  const float ss = std::clamp(c.subsurface, 0.0f, 1.0f);
  const Rgb diffuse_colour = l.base * (1.0f - ss) + rgb(c.subsurface_color) * ss;
  b.add(PrincipledDiffuseLobe{l.roughness}, l.weight * diffuse_colour * l.diffuse);
  if (c.sheen > 1e-5f) {
    const Rgb sheen_colour = Rgb(1.0f) * (1.0f - c.sheen_tint) + l.tint * c.sheen_tint;
    b.add(SheenLobe{}, l.weight * sheen_colour * (c.sheen * l.diffuse), {SampleScale::Kind::Sheen, {}});
  }
}

/// Specular reflection, tinted and with the metallic colour. Cycles 3.4 uses
/// single-scattering GGX up to roughness 0.075 even for Multiscatter GGX.
void add_principled_specular(Bsdf& b, const ClosureDesc& c, const PrincipledLayers& l, float blur_alpha) {
  const Rgb spec_tint = Rgb(1.0f) * (1.0f - c.specular_tint) + l.tint * c.specular_tint;
  const Fresnel f = principled_fresnel(spec_tint * (c.specular * 0.08f) * (1.0f - l.metallic) + l.base * l.metallic,
                                       2.0f / (1.0f - std::sqrt(0.08f * std::max(c.specular, 0.0f))) - 1.0f);
  const Rgb weight = l.weight * l.specular;
  if (c.distribution == Distribution::MultiscatterGGX && c.roughness > 0.075f) {
    const MicrofacetDistribution d = blurred(distribution(Distribution::GGX, c.roughness, c.anisotropic), blur_alpha);
    add_multiscatter_reflection(b, d, f, l.base, weight, c.anisotropic_rotation);
    return;
  }
  const Distribution single =
      c.distribution == Distribution::MultiscatterGGX ? Distribution::GGX : c.distribution;
  add_reflection(b, blurred(distribution(single, c.roughness, c.anisotropic), blur_alpha), f, weight,
                 c.anisotropic_rotation);
}

/// Glass transmission. Multiscatter GGX above roughness 0.05 is Cycles' walk: Roughness
/// only (Transmission Roughness unused), the base colour on refractions. Otherwise
/// single-scattering split glass: reflection of Roughness, white unless tinted
/// (cspec0), refraction of the base colour and, for GGX, Roughness combined with
/// Transmission Roughness (Multiscatter GGX up to 0.05: Roughness).
void add_principled_transmission(Bsdf& b, const ClosureDesc& c, const PrincipledLayers& l, float blur_alpha) {
  const Rgb cspec0 = l.base * c.specular_tint + Rgb(1.0f - c.specular_tint);
  if (c.distribution == Distribution::MultiscatterGGX && l.roughness > 0.05f) {
    add_multiscatter_glass(b, std::max(l.roughness * l.roughness, blur_alpha), c.ior, true, l.base, cspec0,
                           l.weight * l.transmission);
    return;
  }
  const float refraction_roughness =
      c.distribution == Distribution::GGX
          ? 1.0f - (1.0f - l.roughness) * (1.0f - std::clamp(c.transmission_roughness, 0.0f, 1.0f))
          : l.roughness;
  const Fresnel f = principled_fresnel(unit_clamped(cspec0), std::max(c.ior, 1e-5f));
  add_split_glass(b, blurred(distribution(Distribution::GGX, l.roughness), blur_alpha),
                  blurred(distribution(Distribution::GGX, refraction_roughness), blur_alpha), c.ior, f,
                  l.weight * l.transmission, l.weight * l.base * l.transmission);
}

/// The clearcoat: its Color pass counts the node's whole weight, its light a quarter
/// of Clearcoat (Cycles folds 0.25 x Clearcoat into the closure's value).
void add_principled_clearcoat(Bsdf& b, const ClosureDesc& c, const PrincipledLayers& l, float blur_alpha) {
  const Fresnel f = principled_fresnel(Rgb(0.04f), 1.5f);
  const float r = std::clamp(c.clearcoat_roughness, 0.0f, 1.0f);
  const float alpha = std::max(r * r, blur_alpha);
  const Rgb weight = l.weight * (0.25f * c.clearcoat);
  if (alpha < MicrofacetDistribution::kSmoothAlpha)
    b.add(SpecularReflectionLobe{f}, weight, view_scale(f), l.weight);
  else
    b.add(ClearcoatLobe{alpha, f}, weight, view_scale(f), l.weight);
}

/// Cycles 3.4's Principled BSDF (v1): diffuse with retro-reflection, sheen, specular
/// with tint and metallic colour, glass transmission, clearcoat.
void add_principled(Bsdf& b, const ClosureDesc& c, float blur_alpha) {
  const PrincipledLayers l = principled_layers(c);
  if (l.diffuse > 1e-5f) add_principled_diffuse(b, c, l);
  if (l.specular > 1e-5f && (c.specular > 1e-5f || l.metallic > 1e-5f)) add_principled_specular(b, c, l, blur_alpha);
  if (l.transmission > 1e-5f) add_principled_transmission(b, c, l, blur_alpha);
  if (c.clearcoat > 1e-5f) add_principled_clearcoat(b, c, l, blur_alpha);
}

// --- The other BSDF nodes -------------------------------------------------------------

/// Blender 3.4's Glossy BSDF is isotropic; its Anisotropic BSDF maps anisotropy its own way.
void add_glossy(Bsdf& b, const ClosureDesc& c, const Rgb& weight, float blur_alpha) {
  const float anisotropy = c.type == ClosureType::Anisotropic ? c.anisotropic : 0.0f;
  const MicrofacetDistribution d =
      blurred(distribution(c.distribution, c.roughness, anisotropy, Anisotropy::Node), blur_alpha);
  if (c.distribution == Distribution::MultiscatterGGX)
    add_multiscatter_reflection(b, d, Fresnel{}, rgb(c.color), weight, c.anisotropic_rotation);
  else
    add_reflection(b, d, Fresnel{}, weight, c.anisotropic_rotation);
}

void add_glass(Bsdf& b, const ClosureDesc& c, const Rgb& weight, float blur_alpha) {
  if (c.distribution == Distribution::MultiscatterGGX) {
    const float r = std::clamp(c.roughness, 0.0f, 1.0f);
    add_multiscatter_glass(b, std::max(r * r, blur_alpha), c.ior, false, rgb(c.color), Rgb(0.0f), weight);
    return;
  }
  const MicrofacetDistribution d = blurred(distribution(c.distribution, c.roughness), blur_alpha);
  add_split_glass(b, d, d, c.ior, Fresnel{}, weight, weight);
}

void add_closure(Bsdf& b, const ClosureDesc& c, float blur_alpha) {
  const Rgb weight = rgb(c.weight) * max(rgb(c.color), Rgb(0.0f));
  switch (c.type) {
    case ClosureType::Diffuse:
      if (c.roughness > 0)
        b.add(OrenNayarLobe(c.roughness), weight);
      else
        b.add(LambertLobe{}, weight);
      return;
    case ClosureType::Glossy:
    case ClosureType::Anisotropic: return add_glossy(b, c, weight, blur_alpha);
    case ClosureType::Glass: return add_glass(b, c, weight, blur_alpha);
    case ClosureType::Refraction:
      return add_refraction(b, blurred(distribution(c.distribution, c.roughness), blur_alpha), c.ior, weight);
    case ClosureType::Translucent: return b.add(TranslucentLobe{}, weight);
    case ClosureType::Principled: return add_principled(b, c, blur_alpha);
    case ClosureType::Transparent:  // no lobe: the integrator passes through (RenderMaterial::transparency)
    case ClosureType::Holdout:      // no lobe: the camera's cut-out (RenderMaterial::holdout)
      return;
  }
}

}  // namespace

Bsdf build_bsdf(const ClosureDesc* closures, std::size_t count, float blur_alpha) {
  Bsdf b;
  for (std::size_t i = 0; i < count; ++i) add_closure(b, closures[i], blur_alpha);
  return b;
}

}  // namespace strata
