// A ray's hit turned into what shading needs: the position rebuilt from barycentrics
// (precise enough for ray offsets), geometric and shading normals facing the ray, and
// the material; for textured materials the UV footprint of the image pixel, which
// filters their texture lookups.
#pragma once

#include "strata/scene/render_scene.h"
#include "strata/shader/shader_globals.h"

namespace strata {

struct SurfacePoint {
  Vec3 p;
  Vec3 p_error;  ///< per-axis bound on the rounding error of p (math/ray_offset.h)
  Vec3 ng;  ///< unit geometric normal, on the side the ray came from
  /// Unit shading normal, in the same hemisphere as ng (the Normal pass); mapped, and by
  /// default smooth, normals bent as Cycles bends them so the mirror reflection of the
  /// viewer stays above the surface (RenderSettings::shading_normals).
  Vec3 ns;
  /// The normal glossy lobes are shaded and sampled around, for this view: with
  /// ShadingNormals::Consistent on smooth meshes the consistent normal
  /// (scene/consistent_normal.h); otherwise ns.
  Vec3 n_view;
  /// Normal-mapped points only: the normal without the map (interpolated or ng) and
  /// the map's normal before Cycles' bending, both on the ray's side like ns.
  Vec3 n_unmapped, n_mapped;
  /// Unit tangent the anisotropic closures' roughness follows (scene_desc.h
  /// TangentSource), orthogonal to the smooth normal; zero when the material has none.
  Vec3 tangent{0.0f};
  float u = 0, v = 0;  ///< UV map coordinates, when the mesh keeps them
  /// Change of (u, v) across one image pixel: pbrt-v4's approximate differentials
  /// (Camera::pixel_footprint) mapped through the triangle's UVs. Zero unless the mesh
  /// has UVs and the material reads an image texture (inputs or normal map).
  UvFootprint uv_footprint;
  bool front_face = true;  ///< the ray arrived on the side the face normal points to
  bool normal_mapped = false;  ///< ns comes from a normal map (diffuse lobes get Cycles' bump shadowing)
  const RenderMaterial* material;
  const RenderInstance* instance;
};

/// `kSurfaceDetail` false: for scenes without textures, normal maps and material
/// tangents (SceneFeatures::has_surface_detail), which then skip testing for them.
template <bool kSurfaceDetail = true>
SurfacePoint make_surface_point(const RenderScene& scene, const Ray& ray, const Hit& hit);

/// What a shading program reads of the hit `sp` was made from: the geometry in absolute
/// world space (as Cycles' shaders see it), its coordinates and differentials, the
/// object's transforms and info. The path state is the integrator's to add.
ShaderGlobals shader_globals_at(const RenderScene& scene, const Ray& ray, const Hit& hit, const SurfacePoint& sp);

/// A program's normal (unit, world space) replaces the shading normal, as a normal map's
/// does: on the viewer's side, bent so that reflections stay above the surface.
void apply_program_normal(const Ray& ray, const Vec3& n, SurfacePoint& sp);

}  // namespace strata
