// What varies over a surface: BSDF inputs read from image textures and normal maps.
// Only materials that use them pay for them; the others keep their prebuilt BSDF.
#pragma once

#include "strata/bsdf/bsdf.h"
#include "strata/scene/closure_builder.h"
#include "strata/scene/render_scene.h"

namespace strata {

/// The BSDF of a textured material at UV (u, v): its closures with the bound inputs
/// read from the textures, filtered over the pixel's UV footprint, built on the stack
/// (no allocation). `blur_alpha`: as build_bsdf's (Filter Glossy).
Bsdf material_bsdf_at(const TextureSet& textures, const RenderMaterial& material, float u, float v,
                      const UvFootprint& footprint, float blur_alpha = 0);

/// What passes through a surface and what is held out, at a point of a material with
/// textured closure weights (RenderMaterial::textured_weights).
struct SurfaceMasks {
  Rgb transparency{0.0f}, holdout{0.0f};
};
/// What constant closures let through and hold out: Transparent and Holdout nodes,
/// weight x colour each, negative parts dropped.
SurfaceMasks pass_through_of(const ClosureDesc* closures, std::size_t count);

SurfaceMasks surface_masks_at(const TextureSet& textures, const RenderMaterial& material, float u, float v,
                              const UvFootprint& footprint);

/// Cycles 3.4's ensure_valid_reflection (kernel/closure/bsdf_util.h): bends the unit
/// shading normal `n` towards the unit geometric normal `ng` just enough that the
/// mirror reflection of `wo` (unit, towards the viewer, on ng's side) stays above the
/// surface (dot(ng, R) >= min(0.9 dot(ng, wo), 0.01)); `n` unchanged when it already does.
Vec3 ensure_valid_reflection(const Vec3& ng, const Vec3& wo, const Vec3& n);

/// Cycles' bump shadowing term for diffuse lobes on a mapped normal `n` (Chiang, Li,
/// Burley 2019, "Taming the Shadow Terminator"): g = (n0.wi) / ((n.wi)(n0.n)),
/// 1 for g >= 1, 0 for g < 0, else -g^3 + g^2 + g. `n0` is the normal without the map
/// (Cycles' sd->N: the interpolated normal on smooth meshes); it flips with the side of wi.
float bump_shadowing_term(Vec3 n0, const Vec3& n, const Vec3& wi);

/// Tangent-space normal map (Blender/MikkTSpace convention): from the unnormalized
/// interpolated normal `n` and tangent `t` (same space), bitangent sign * cross(n, t),
/// perturbed normal normalize(x t + y b + z n) with (x, y, z) = 2 colour - 1, and
/// strength s applied as (s x, s y, 1 + s (z - 1)) (0: n, 1: the map). Not normalized
/// when the result is degenerate (returns n then).
Vec3 tangent_space_normal(const Vec3& n, const Vec3& t, float sign, const Rgb& color, float strength);

}  // namespace strata
