// The BSDF lobes Strata renders, each a small struct with eval / sample / pdf side by
// side (conventions in bsdf/lobe.h). Parameters follow Cycles 3.4's closures so that
// the same Blender material looks the same in both engines.
#pragma once

#include <optional>
#include <variant>

#include "strata/bsdf/lobe.h"
#include "strata/bsdf/microfacet.h"
#include "strata/bsdf/microfacet_walk.h"
#include "strata/math/sampling.h"

namespace strata {

/// Lambertian reflection.
struct LambertLobe final {
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Diffuse; }
};

/// Oren–Nayar rough diffuse reflection, in Cycles' form (sigma = Blender's roughness).
struct OrenNayarLobe final {
  float a = 0, b = 0;
  explicit OrenNayarLobe(float sigma);
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Diffuse; }
};

/// The Principled BSDF's diffuse part (Disney diffuse with retro-reflection, as
/// Cycles 3.4's principled_diffuse "full" mode).
struct PrincipledDiffuseLobe final {
  float roughness = 0.5f;
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Diffuse; }
};

/// The Principled BSDF's sheen: (1 - l.h)^5 cos, sampled by the cosine (Cycles 3.4).
struct SheenLobe final {
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Diffuse; }
};

/// Diffuse transmission to the other side.
struct TranslucentLobe final {
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Diffuse; }
};

/// How a reflection lobe's Fresnel term is computed.
struct Fresnel {
  enum class Mode { One, Dielectric, Principled } mode = Mode::One;
  float ior = 1.5f;
  Rgb f0{1.0f};  ///< Principled: colour at normal incidence (cspec0)
  Rgb eval(float cos_h) const;
};

/// An anisotropic lobe's turn of its tangent about the normal (Cycles' Anisotropic
/// Rotation x 2 pi, counter-clockwise): from the frame into the rotated one (x along the
/// rotated tangent) and back.
struct TangentRotation {
  float cos = 1, sin = 0;
  Vec3 to_rotated(const Vec3& w) const { return {cos * w.x + sin * w.y, cos * w.y - sin * w.x, w.z}; }
  Vec3 from_rotated(const Vec3& w) const { return {cos * w.x - sin * w.y, sin * w.x + cos * w.y, w.z}; }
};

/// Single-scattering microfacet reflection (Glossy BSDF, Principled specular). An anisotropic lobe's
/// alpha_x runs along the frame's x axis (the material's tangent) turned about the
/// normal by `rotation` (Cycles' Anisotropic Rotation x 2 pi, counter-clockwise).
struct MicrofacetReflectionLobe final {
  MicrofacetDistribution dist;
  Fresnel fresnel;
  TangentRotation rotation;
  void set_rotation(float radians);
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Glossy; }

 private:
  Rgb eval_rotated(const Vec3& wo, const Vec3& wi) const;
  float pdf_rotated(const Vec3& wo, const Vec3& wi) const;
};

/// The Principled BSDF's clearcoat as Cycles 3.4 has it: Burley's GTR1 (Berry)
/// distribution of roughness alpha, separable GGX masking of a fixed alpha 0.25, and
/// the Principled Fresnel (f0 0.04, IOR 1.5). Sampled as Cycles 3.4 samples it: GGX's
/// visible normals of the same alpha, with GTR1's visible-normal density as the pdf,
/// so sample() does not follow pdf() (no χ² test) but converges to Cycles' image.
struct ClearcoatLobe final {
  float alpha = 0.1f;
  Fresnel fresnel;
  float D(const Vec3& h) const;
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Glossy; }
};

/// Rough dielectric interface: reflection and refraction. `eta` is the relative index
/// across the interface seen from wo's side. Without `fresnel` (Cycles 3.4's separate
/// refraction closure of Glass, Refraction and Principled BSDFs, whose weight carries
/// the Fresnel at the shading normal) refraction is not scaled by 1 - F of the facet,
/// and, refraction only, eval() and pdf() are Cycles' for every pair on opposite sides,
/// also through facets that face away from one of them or reflect totally: sample()
/// never goes there (a Cycles bias its next-event estimates carry, so Strata's do).
struct MicrofacetDielectricLobe final {
  MicrofacetDistribution dist;
  float eta = 1.5f;
  bool reflect = true, refract = true;
  bool fresnel = true;
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Glossy; }

 private:
  /// How often sample() reflects / refracts at a facet of cosine cos_h to wo.
  void split_probabilities(float cos_h, float& pr, float& pt) const;
};

/// What the Multiscatter GGX lobes share, one implementation for both (bsdf/lobes.cpp):
/// they run a random walk of bsdf/microfacet_walk.h, so eval() is an estimate (without
/// a path's WalkRandom seeded by the two directions: the same pair gives the same
/// value) and sample() returns the walk's throughput, not eval / pdf; pdf() is the
/// walk's stand-in for MIS. Bsdf::sample() takes the picked lobe's value from its
/// sample (kStochastic), as Cycles does.
template <typename Lobe>
struct RandomWalkLobe {
  static constexpr bool kStochastic = true;
  /// The walk seeded by its inputs (seeded), or drawing from a path vertex's `walk`.
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  Rgb eval(const Vec3& wo, const Vec3& wi, WalkRandom& walk) const;
  float pdf(const Vec3& wo, const Vec3& wi) const;
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  std::optional<LobeSample> sample(const Vec3& wo, WalkRandom& walk) const;
  Scatter scatter() const { return Scatter::Glossy; }
};

/// Multiscatter GGX reflection as Cycles 3.4 renders it: the conductor walk.
/// Rotation as MicrofacetReflectionLobe's.
struct MultiscatterGgxLobe final : RandomWalkLobe<MultiscatterGgxLobe> {
  float alpha_x = 0.5f, alpha_y = 0.5f;
  float eta = 1.0f;  ///< the Principled Fresnel's index (colours.fresnel)
  WalkColours colours;
  TangentRotation rotation;
  void set_rotation(float radians);
};

/// Multiscatter GGX glass (Glass BSDF, Principled transmission) as Cycles 3.4 renders
/// it: the dielectric walk, reflection and refraction through an interface of
/// relative index `eta` seen from wo's side. As in Cycles, the transmitted light its
/// eval() sends carries radiance's 1 / eta^2 and its samples' throughput does not
/// (Bsdf::sample reports eta 1 for them: Russian roulette has nothing to undo).
struct MultiscatterGgxGlassLobe final : RandomWalkLobe<MultiscatterGgxGlassLobe> {
  float alpha = 0.5f;
  float eta = 1.5f;
  WalkColours colours;
};

/// Whether a lobe's eval() is an estimate and its sample() weight not eval / pdf.
template <typename L>
constexpr bool is_stochastic_lobe = requires { L::kStochastic; };

/// Perfect mirror.
struct SpecularReflectionLobe final {
  Fresnel fresnel;
  Rgb eval(const Vec3&, const Vec3&) const { return Rgb(0.0f); }
  float pdf(const Vec3&, const Vec3&) const { return 0.0f; }
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Singular; }
};

/// Smooth dielectric interface (glass with roughness 0); `fresnel` as MicrofacetDielectricLobe's.
struct SpecularDielectricLobe final {
  float eta = 1.5f;
  bool reflect = true, refract = true;
  bool fresnel = true;
  Rgb eval(const Vec3&, const Vec3&) const { return Rgb(0.0f); }
  float pdf(const Vec3&, const Vec3&) const { return 0.0f; }
  std::optional<LobeSample> sample(const Vec3& wo, float u1, float u2, float uc) const;
  Scatter scatter() const { return Scatter::Singular; }
};

static_assert(Lobe<LambertLobe> && Lobe<OrenNayarLobe> && Lobe<PrincipledDiffuseLobe> && Lobe<SheenLobe> &&
              Lobe<TranslucentLobe> && Lobe<MicrofacetReflectionLobe> && Lobe<ClearcoatLobe> &&
              Lobe<MicrofacetDielectricLobe> && Lobe<MultiscatterGgxLobe> && Lobe<MultiscatterGgxGlassLobe> &&
              Lobe<SpecularReflectionLobe> && Lobe<SpecularDielectricLobe>);

using AnyLobe = std::variant<LambertLobe, OrenNayarLobe, PrincipledDiffuseLobe, SheenLobe, TranslucentLobe,
                             MicrofacetReflectionLobe, ClearcoatLobe, MicrofacetDielectricLobe, MultiscatterGgxLobe,
                             MultiscatterGgxGlassLobe, SpecularReflectionLobe, SpecularDielectricLobe>;

}  // namespace strata
