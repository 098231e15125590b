// The shadow terminator on low-poly smooth meshes: the shading normal says a light is
// above the surface while the facet says it is below, so shadow rays from the facet
// hit the mesh itself and the terminator follows the facets in dark steps. Two
// per-object remedies, as Cycles 3.x offers them (Object > Shading > Shadow Terminator):
// - Geometry Offset: the shadow ray starts on the smooth surface the vertex tangent
//   planes imply (Hanika 2021, "Hacking the Shadow Terminator", Ray Tracing Gems II
//   ch. 4), blended in near the terminator as Cycles blends it;
// - Shading Offset: diffuse light falls off faster, pushing the terminator towards
//   the light (Cycles' shift_cos_in).
#pragma once

#include "strata/scene/render_scene.h"

namespace strata {

/// How much of the smooth-surface offset a shadow ray towards `wi` gets, in [0, 1]
/// (Cycles' blend): 1 where the facet hides wi or nearly does, fading out once both
/// cos(n_s, wi) and cos(n_g, wi) exceed `cutoff` (the object's Geometry Offset).
float terminator_offset_amount(float cos_shading, float cos_geometric, float cutoff);

/// Hanika's point: the hit point (barycentrics u, v of the triangle's vertices 1 and
/// 2) moved onto the surface that the three vertex tangent planes interpolate, never
/// below the facet; object space, for the mesh's smooth triangle `primitive`.
Vec3 smooth_surface_point(const RenderMesh& mesh, std::uint32_t primitive, float u, float v);

/// Cycles' shading offset: the factor on diffuse light at cos(n, wi) for a frequency
/// multiplier 1 / (1 - offset / 2) (1 when the object's Shading Offset is 0).
float terminator_shading_factor(float cos_ni, float frequency);
inline float terminator_frequency(float shading_offset) { return 1.0f / (1.0f - 0.5f * shading_offset); }

}  // namespace strata
