// Ray visibility as Cycles defines it (Object Properties > Visibility > Ray Visibility):
// an object or lamp may be hidden from the camera, from rays leaving a diffuse,
// glossy or transmitting scatter, from shadow rays and from volume scattering. In
// core/: the scene description, the BVH's masks, the BSDF's lobe families and the
// integrator all speak it, and none of them should depend on another for it.
#pragma once

#include <cstdint>

#include "strata/lpe/path_event.h"

namespace strata {

/// One bit per kind of ray; a RayVisibility holds the kinds an object or lamp is seen by.
enum RayKind : std::uint8_t {
  kRayCamera = 1u << 0,
  kRayDiffuse = 1u << 1,
  kRayGlossy = 1u << 2,
  kRayTransmission = 1u << 3,
  kRayShadow = 1u << 4,
  kRayVolumeScatter = 1u << 5,
};
using RayVisibility = std::uint8_t;
inline constexpr RayVisibility kVisibleToAllRays = 0x3f;

/// The kind of ray a scatter sends on, as objects see it (Cycles'
/// path_state_ray_visibility: a transmitted ray is only Transmission).
constexpr RayVisibility object_ray_kind(Scatter s, bool transmission) {
  return transmission ? kRayTransmission : s == Scatter::Diffuse ? kRayDiffuse : kRayGlossy;
}

/// The kinds a lamp checks a ray against (Cycles' shade_light): a diffuse transmission
/// is both Diffuse and Transmission; singular reflections count as Glossy.
constexpr RayVisibility lamp_ray_kinds(Scatter s, bool transmission) {
  const RayVisibility scatter = s == Scatter::Diffuse ? kRayDiffuse : transmission ? 0 : kRayGlossy;
  return RayVisibility(scatter | (transmission ? kRayTransmission : 0));
}

/// The Embree mask of a ray of `kinds`. Cycles' shadow catcher paths see only shadow
/// catcher objects: their rays carry the kinds shifted into the second byte, which
/// only the masks of catcher objects repeat.
constexpr unsigned ray_mask(RayVisibility kinds, bool catcher_path) {
  return catcher_path ? unsigned(kinds) << 8 : unsigned(kinds);
}
/// The Embree mask of an object seen by rays of `visibility` (see ray_mask).
constexpr unsigned object_mask(RayVisibility visibility, bool is_shadow_catcher) {
  return unsigned(visibility) | (is_shadow_catcher ? unsigned(visibility) << 8 : 0u);
}

/// Whether an emitter with `visibility` is seen by a ray of `kinds` (all of them).
constexpr bool sees(RayVisibility visibility, RayVisibility kinds) { return (kinds & ~visibility) == 0; }

}  // namespace strata
