// Programmed emitters: triangles whose material's emission a shading program computes
// per point. Next-event estimation picks them by an estimate of their radiance made at
// commit and runs the program at each light sample's point, as Cycles evaluates an
// emissive mesh's shader at its light samples; any estimate gives an unbiased image
// as long as no triangle that can emit has selection probability zero.
#pragma once

#include <vector>

#include "strata/light/light_sampler.h"
#include "strata/scene/render_scene.h"
#include "strata/scene/surface_point.h"

namespace strata {

/// The material's emission varies over the surface: its program computes it per point.
inline bool has_programmed_emission(const RenderMaterial& m) { return m.program && m.program->emission != kNoReg; }

/// For tests: whether programmed emission is an emitter for next-event estimation (on by
/// default; off, only BSDF sampling finds it, as before it was one). Read at commit.
void set_program_emitters(bool enabled);
bool program_emitters_enabled();

/// What the program reads at an emitter's point `sp`, reached along `ray`: as at a hit,
/// but without differentials and with no ray-type flag, as Cycles shades a light
/// sample (PATH_RAY_EMISSION). The path's depths are the caller's to add.
ShaderGlobals emitter_globals_at(const RenderScene& scene, const Ray& ray, const Hit& hit, const SurfacePoint& sp);

/// The emission the material's program gives at `hit` (an emitter's point) seen along
/// `ray`, with the path depths `depths` holds; black where negative.
Rgb program_emission_at(const RenderScene& scene, const Ray& ray, const Hit& hit, const ShaderGlobals& depths);

/// Sets the radiance of every programmed emitter to its selection estimate: the
/// emission's mean over a few points of the triangle, seen from both sides, at least a
/// tenth of its object's mean (or 1, Cycles' estimate of a linked strength, where none
/// of those points emits), so that every triangle that may emit can be chosen.
void estimate_programmed_radiance(const RenderScene& scene, std::vector<EmissiveTriangle>& emitters);

}  // namespace strata
