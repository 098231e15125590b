// Multiple scattering on a GGX microsurface by a random walk (Heitz, Hanika, d'Eon,
// Dachsbacher 2016, "Multiple-Scattering Microfacet BSDFs with the Smith Model"), as
// Cycles 3.4 evaluates and samples its Multiscatter GGX closures: conductors (Glossy,
// Anisotropic, Principled specular) and dielectrics (Glass, Principled transmission).
//
// A walk starts at the top of the microsurface, samples a height and a visible
// normal per bounce (at most 10) and leaves when the next ray escapes. sample()
// returns where the walk leaves and its throughput, an estimate of f cos / p whose p
// is the walk's own density, which has no closed form. eval() estimates f cos
// stochastically: the single scattering in closed form plus, at every later bounce,
// the light sent towards the other direction (next-event estimation on the
// microsurface); pdf() is a stand-in (single-scattering visible normals plus a
// cosine term for the rest), fine for MIS weights only. Both keep Cycles' choices
// where they change the expected value, so renders converge to Cycles':
//  - conductor eval multiplies each later bounce's term by the throughput twice, and
//    its first bounce by the Fresnel colour at the half vector of the two directions;
//  - a ray going up that does not escape meets the microsurface at its top (C1 = 1);
//  - the dielectric eval keeps eta when it swaps the directions of a transmission
//    (the walk then starts on the other side, where the index is 1 / eta), its
//    refraction phase carries radiance's 1 / eta^2 (the samples' throughput does
//    not), and with the Principled Fresnel it replaces the closed-form single
//    scattering by the walk's first bounce; sample() keeps the height's cumulative
//    C1 when it crosses the interface (eval recomputes it). So for glass, eval and
//    sample estimate different functions, as in Cycles (microfacet_walk_test.cpp
//    measures them).
// Random numbers come from WalkRandom, Cycles' generator: see there why its seeding
// at path vertices matters.
#pragma once

#include <algorithm>
#include <cstdint>

#include "strata/math/vec.h"

namespace strata {

/// The colours a walk multiplies by. With `fresnel`, each reflection by Cycles'
/// Principled Fresnel between cspec0 (normal incidence) and white (grazing) for a
/// dielectric of `eta`, and (dielectric) each refraction by `color`; without, every
/// bounce after the first by `color` (the first is in the closure's weight).
struct WalkColours {
  Rgb color{1.0f};
  Rgb cspec0{1.0f};
  bool fresnel = false;
};

struct WalkSample {
  Vec3 wi;     ///< where the walk leaves (local frame)
  Rgb weight;  ///< its throughput: an estimate of f cos / (the walk's density)
};

/// The walks' random numbers: Cycles 3.4's 32-bit LCG (kernel/sample/lcg.h). At a
/// path vertex Cycles seeds one stream per shading point with pixel hash + sample x
/// 0xb4bc3953 + the vertex's Sobol offset, 16 (PRNG_BOUNCE_NUM) per bounce, and
/// draws the point's walks from it in order: next-event eval, then the sample. The
/// streams of consecutive vertices are thus seeded 16 apart, and an LCG's outputs
/// from nearby seeds differ by fixed offsets, so the walks along a path are
/// correlated. That moves the expected value of what is seen through rough glass
/// (docs/accuracy.md). Strata seeds as Cycles does (at_vertex), so renders converge
/// to Cycles'; lobes evaluated outside a path seed from their inputs (seeded).
class WalkRandom {
 public:
  /// Cycles' lcg_init: one step from the seed.
  static WalkRandom seeded(std::uint32_t seed) {
    WalkRandom r(seed);
    r.step();
    return r;
  }
  /// The stream of path vertex `vertex` (0: the camera ray's hit) of the path whose
  /// base is `path_base` (Cycles' pixel hash + sample x 0xb4bc3953; any value
  /// uniform over the paths gives the same expected value).
  static WalkRandom at_vertex(std::uint32_t path_base, std::uint32_t vertex) {
    return seeded(path_base + kBounceStride * (vertex + 1u));
  }
  /// Cycles' lcg_step_float (1 excluded).
  float uniform() { return std::min(float(step()) * (1.0f / float(0xFFFFFFFFu)), 0x1.fffffep-1f); }

  static constexpr std::uint32_t kBounceStride = 16;  ///< Cycles 3.4's PRNG_BOUNCE_NUM

 private:
  explicit WalkRandom(std::uint32_t state) : state_(state) {}
  std::uint32_t step() { return state_ = 1103515245u * state_ + 12345u; }
  std::uint32_t state_;
};

/// A seed for a walk from up to four 32-bit words (float bits of its inputs).
std::uint32_t walk_seed(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d = 0);
std::uint32_t walk_seed(const Vec3& wo, const Vec3& wi);

/// Conductor. wo: towards the viewer, wi: towards the light, both local with z > 0;
/// eta: the Fresnel's index (Principled); returns f cos(wi) (one estimate).
Rgb walk_conductor_eval(const Vec3& wo, const Vec3& wi, float alpha_x, float alpha_y, float eta,
                        const WalkColours& c, WalkRandom& rng);
/// Empty when the walk does not leave within its 10 bounces.
bool walk_conductor_sample(const Vec3& wo, float alpha_x, float alpha_y, float eta, const WalkColours& c,
                           WalkRandom& rng, WalkSample& out);
float walk_conductor_pdf(const Vec3& wo, const Vec3& wi, float alpha_x, float alpha_y);

/// Dielectric of relative index eta (inside / outside) seen from wo's side (wo.z > 0);
/// wi on either side. Evaluating a transmission ignores `c.fresnel`, as Cycles' eval does.
Rgb walk_dielectric_eval(const Vec3& wo, const Vec3& wi, float alpha, float eta, const WalkColours& c,
                         WalkRandom& rng);
bool walk_dielectric_sample(const Vec3& wo, float alpha, float eta, const WalkColours& c, WalkRandom& rng,
                            WalkSample& out);
float walk_dielectric_pdf(const Vec3& wo, const Vec3& wi, float alpha, float eta);

}  // namespace strata
