// Lobe mixtures: their weights, eval, pdf and sample (see bsdf/bsdf.h).
#include "strata/bsdf/bsdf.h"

#include <algorithm>
#include <cmath>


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

}  // namespace strata
