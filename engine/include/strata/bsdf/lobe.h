// The interface every BSDF lobe follows. Conventions (stated once, here):
//  - directions are in the local shading frame, normal = +z; wo (towards the viewer)
//    and wi (towards the light) both point away from the surface;
//  - eval() returns f(wo, wi) * |cos(theta_i)|: the cosine is included, so a sample's
//    weight is eval / pdf;
//  - pdf() is the solid-angle density with which sample() produces wi;
//  - sample() takes its random numbers and returns an empty optional when it makes
//    no direction; delta lobes (mirror, smooth glass, transparent) are never
//    evaluated: eval and pdf give 0 and sample() returns weight f*cos/pdf directly.
// Each lobe says what it is for light path classes: scattering D, G or S, and
// whether a direction is reflection (same side as wo) or transmission.
#pragma once

#include <concepts>
#include <optional>

#include "strata/lpe/path_event.h"
#include "strata/math/vec.h"

namespace strata {

struct LobeSample {
  Vec3 wi;
  Rgb weight;       ///< f * |cos| / pdf (for delta lobes: the throughput factor)
  float pdf;        ///< 0 never; for delta lobes the discrete probability (1)
  Scatter scatter;  ///< D, G or S
  bool delta;       ///< a singular direction: no MIS, no evaluation
};

inline float cos_theta(const Vec3& w) { return w.z; }
inline float abs_cos_theta(const Vec3& w) { return std::abs(w.z); }
inline bool same_hemisphere(const Vec3& a, const Vec3& b) { return a.z * b.z > 0; }

template <typename T>
concept Lobe = requires(const T& lobe, const Vec3& w, float u) {
  { lobe.eval(w, w) } -> std::same_as<Rgb>;
  { lobe.pdf(w, w) } -> std::same_as<float>;
  { lobe.sample(w, u, u, u) } -> std::same_as<std::optional<LobeSample>>;
  { lobe.scatter() } -> std::same_as<Scatter>;
};

}  // namespace strata
