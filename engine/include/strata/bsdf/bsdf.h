// A BSDF at a shading point: a weighted sum of lobes (Cycles' closures), evaluated
// together and sampled by picking one lobe by its sample weight, then weighting
// with the pdf of the whole mixture (one-sample MIS over lobes). Sample weights are
// Cycles 3.4's: the average of the closure weight, for Fresnel-weighted microfacet
// lobes times the average Fresnel seen from the viewer, for sheen times its value
// at the viewer, at the camera vertex raised to 1/8 of their sum (defensive
// sampling). They only steer sampling, except for the clearcoat, whose estimate
// depends on them as Cycles' does (bsdf/lobes.h). Evaluation keeps
// diffuse, glossy-reflection and transmission light apart for path classes and for
// the Cycles-compatible passes.
#pragma once

#include <array>
#include <optional>

#include "strata/bsdf/lobes.h"
#include "strata/math/frame.h"
#include "strata/core/ray_visibility.h"

namespace strata {

struct BsdfEval {
  Rgb diffuse{0.0f};       ///< D lobes, either side
  Rgb glossy{0.0f};        ///< G lobes, reflection side
  Rgb transmission{0.0f};  ///< G lobes, transmission side
  float pdf = 0;           ///< of the whole mixture
  Rgb total() const { return diffuse + glossy + transmission; }
};

struct BsdfSample {
  Vec3 wi;        ///< in the space of wo (local, or world with ShadingFrames)
  Rgb weight;     ///< f |cos| / pdf of the mixture (delta: the lobe's weight / its pick probability)
  float pdf;      ///< mixture pdf (delta: pick probability)
  Scatter scatter;
  bool delta;
  bool transmission;  ///< wi lies behind the sampled lobe's normal
  /// The sampled lobe's alpha_x x alpha_y (0 for a smooth one, 1 for diffuse and
  /// others), for Cycles' Film > Transparent Glass threshold.
  float roughness_squared = 1.0f;
  /// The mixture's eval in wi, split by lobe family, where sample() computed it (a
  /// non-delta direction of a BSDF without random-walk lobes): the path's pass split
  /// and bump shadowing read it instead of evaluating the BSDF again.
  std::optional<BsdfEval> value;
};

/// The local frames lobes are evaluated in: diffuse and dielectric lobes around
/// `diffuse` (the interpolated or mapped normal), glossy and mirror reflection lobes
/// around `glossy` (on smooth meshes the view's consistent normal,
/// scene/consistent_normal.h, which Reshetov et al. derive for reflections only).
/// Both identity: wo and wi are local.
struct ShadingFrames {
  Frame diffuse, glossy;
  static ShadingFrames local() { return {Frame::identity(), Frame::identity()}; }
};

/// How a closure's sample weight depends on the viewer (Cycles' setup functions).
struct SampleScale {
  enum class Kind { None, ViewFresnel, Sheen } kind = Kind::None;
  Fresnel fresnel;  ///< ViewFresnel: its average at the viewer's cosine
  float at(float cos_o) const;
};

/// A factor of a closure's weight that depends on the viewer: Cycles 3.4 splits rough
/// glass (Glass BSDF, Principled transmission) into a reflection closure of weight
/// Fresnel(N.I) and a refraction closure of weight max(1e-4, 1 - Fresnel(N.I)), with
/// N the lobe's normal and I the viewer.
struct ViewWeight {
  enum class Kind { None, Fresnel, OneMinusFresnel } kind = Kind::None;
  float eta = 1.5f;  ///< relative index seen from the viewer's side
  float at(float cos_o) const;
};

struct BsdfClosure {
  AnyLobe lobe;
  Rgb weight;           ///< colour x mix factor (x view.at(cos_o) wherever it is used)
  float sample_weight;  ///< average of weight; times scale.at(cos_o) when sampling
  SampleScale scale;
  bool dielectric;      ///< its eta depends on which side the ray arrives from
  /// What it adds to its Color pass: Cycles' closure weight, without the factors
  /// Cycles folds into the closure's value (the clearcoat's 0.25 x Clearcoat).
  Rgb pass_color;
  ViewWeight view;
};

class Bsdf {
 public:
  static constexpr int kMaxClosures = 8;

  /// `pass_color`: its Color pass weight when not `weight` (BsdfClosure::pass_color).
  void add(const AnyLobe& lobe, const Rgb& weight, const SampleScale& scale = {},
           const std::optional<Rgb>& pass_color = std::nullopt, const ViewWeight& view = {});
  int size() const { return count_; }
  const BsdfClosure& closure(int i) const { return closures_[i]; }
  bool has_non_delta() const { return non_delta_weight_ > 0; }
  /// Some lobe is evaluated in ShadingFrames::glossy (glossy or mirror reflection).
  bool has_reflection_lobes() const { return has_reflection_lobes_; }
  /// Some lobe sends light to the other side (dielectric or translucent).
  bool has_transmission_lobes() const { return has_transmission_lobes_; }
  /// Some lobe's eval is an estimate and its samples' weight not eval / pdf
  /// (Multiscatter GGX's random walk): only Bsdf::sample's weight is right for them.
  bool has_stochastic_lobes() const { return has_stochastic_lobes_; }
  /// Sum of the diffuse / glossy / transmission closure weights (Cycles' Color passes).
  Rgb diffuse_color() const;
  Rgb glossy_color() const;
  Rgb transmission_color() const;
  /// The Color passes seen from a viewer at cos_o (local frame), as Cycles splits a
  /// dielectric: its weight times Fresnel is glossy, the rest transmission.
  void split_colors(float cos_o, Rgb& diffuse, Rgb& glossy, Rgb& transmission) const;

  /// For a ray arriving at the back of a dielectric interface: invert eta (and the
  /// index of the view weights and of the Fresnel of their reflection closures).
  void set_exiting(bool exiting);
  /// Cycles' defensive sampling at the camera vertex: with more than one closure,
  /// each is picked (and counted in the mixture's pdf) with a sample weight of at
  /// least 1/8 of their sum. It moves the clearcoat's estimate, which depends on the
  /// weights (bsdf/lobes.h), and steers more samples to rarely picked lobes.
  Bsdf& set_defensive_sampling(bool on) {
    defensive_ = on;
    return *this;
  }

  /// wo, wi in the lobes' local frame.
  BsdfEval eval(const Vec3& wo, const Vec3& wi) const { return eval(ShadingFrames::local(), wo, wi); }
  float pdf(const Vec3& wo, const Vec3& wi) const { return pdf(ShadingFrames::local(), wo, wi); }
  std::optional<BsdfSample> sample(const Vec3& wo, float u_lobe, float u1, float u2, float uc) const {
    return sample(ShadingFrames::local(), wo, u_lobe, u1, u2, uc);
  }
  /// wo, wi in world space, each lobe in its frame of `frames`. `walk`: the path
  /// vertex's random numbers for random-walk lobes, drawn in Cycles' order (eval,
  /// then sample; bsdf/microfacet_walk.h); without, each walk seeds from its inputs.
  BsdfEval eval(const ShadingFrames& frames, const Vec3& wo, const Vec3& wi, WalkRandom* walk = nullptr) const;
  float pdf(const ShadingFrames& frames, const Vec3& wo, const Vec3& wi) const;
  std::optional<BsdfSample> sample(const ShadingFrames& frames, const Vec3& wo, float u_lobe, float u1, float u2,
                                   float uc, WalkRandom* walk = nullptr) const;

 private:
  /// Closure sample weights for a viewer at cosine cos_d to the diffuse frame's
  /// normal and cos_g to the other lobes'; returns their sum.
  float sample_weights(float cos_d, float cos_g, bool defensive, std::array<float, kMaxClosures>& w) const;
  friend class BsdfView;

  std::array<BsdfClosure, kMaxClosures> closures_{};
  int count_ = 0;
  float non_delta_weight_ = 0;
  bool has_reflection_lobes_ = false;
  bool has_transmission_lobes_ = false;
  /// One Lambert closure and nothing else (the most common material): eval, pdf and
  /// sample take a direct path, without the mixture's lobe weights and variant visits.
  bool single_lambert_ = false;
  bool has_stochastic_lobes_ = false;
  bool defensive_ = false;
};

/// A Bsdf seen from one viewer, for one path vertex: the closures' sample weights,
/// which depend on wo (Fresnel at the viewer, Cycles' defensive floor), are computed
/// once for the vertex's light-sample eval, BSDF sample and pass split. Lives on the
/// stack of the vertex: a material's Bsdf is shared by every thread and keeps nothing.
class BsdfView {
 public:
  /// `defensive`: Cycles' defensive sampling (Bsdf::set_defensive_sampling) for this view.
  BsdfView(const Bsdf& bsdf, const ShadingFrames& frames, const Vec3& wo, bool defensive = false);
  BsdfEval eval(const Vec3& wi, WalkRandom* walk = nullptr) const;
  /// eval() of only the lobes of `families` (kRayDiffuse, kRayGlossy, kRayTransmission)
  /// in value and pdf, as Cycles evaluates a light sample of a lamp hidden from the others.
  BsdfEval eval_families(const Vec3& wi, RayVisibility families, WalkRandom* walk = nullptr) const;
  float pdf(const Vec3& wi) const;
  std::optional<BsdfSample> sample(float u_lobe, float u1, float u2, float uc, WalkRandom* walk = nullptr) const;

 private:
  /// eval() of every closure but `skip` (value and pdf; the pdf still divided by all weights).
  BsdfEval eval_except(const Vec3& wi, int skip, WalkRandom* walk,
                       RayVisibility families = kRayDiffuse | kRayGlossy | kRayTransmission) const;

  const Bsdf& bsdf_;
  ShadingFrames frames_;
  Vec3 wo_, wo_d_, wo_g_;  ///< world, and local to the diffuse and the glossy frame
  std::array<float, Bsdf::kMaxClosures> w_;
  float total_ = 0;
};

}  // namespace strata
