// What a shading program may read at the point it runs: the geometry of the hit, its
// coordinates, the object it belongs to and the path that reached it. The kernel fills
// only what the program needs (ShaderNeeds); the rest keeps its defaults.
#pragma once

#include <cstdint>

#include "strata/math/transform.h"
#include "strata/math/vec.h"
#include "strata/texture/image_texture.h"

namespace strata {

/// Cycles' Light Path flags of the ray that reached the point.
enum LightPathFlag : std::uint32_t {
  kPathCamera = 1u << 0,
  kPathShadow = 1u << 1,
  kPathDiffuse = 1u << 2,
  kPathGlossy = 1u << 3,
  kPathSingular = 1u << 4,
  kPathReflect = 1u << 5,
  kPathTransmit = 1u << 6,
  kPathVolumeScatter = 1u << 7,
};

struct ShaderGlobals {
  Vec3 P;                ///< world position
  Vec3 N{0, 0, 1};       ///< unit shading normal without maps, on the viewer's side
  Vec3 Ng{0, 0, 1};      ///< unit geometric normal, on the viewer's side
  Vec3 I{0, 0, 1};       ///< unit direction towards the viewer
  /// Cycles' compact differential: the radius of one pixel's footprint at P. Bump
  /// offsets P by dP along make_orthonormals(Ng) (shader/bump_offsets.h), as Cycles.
  float dP = 0;
  Vec3 uv;               ///< the UV map's (u, v, 0)
  Vec3 duv_dx, duv_dy;   ///< change of uv for Bump's two offsets
  Vec3 generated;        ///< Blender's generated (texture space) coordinates
  Vec3 object_position;  ///< P in object space
  /// MikkTSpace tangent of the UV map (unit, world space) and its bitangent sign;
  /// zero without one.
  Vec3 uv_tangent;
  float tangent_sign = 1;
  Vec3 interpolated_normal{0, 0, 1};  ///< the unit smooth normal before the viewer's side is chosen
  float bary_u = 0, bary_v = 0;  ///< Blender's Parametric: (1 - u - v, u) of the triangle
  bool backfacing = false;
  Affine object_to_world, world_to_object;
  Affine world_to_camera, camera_to_world;
  // Object Info
  Vec3 object_location;
  Vec3 object_color{1, 1, 1};
  float object_alpha = 1, object_index = 0, material_index = 0, object_random = 0;
  // Light Path
  std::uint32_t path_flags = kPathCamera;
  float ray_length = 0;
  float ray_depth = 0, diffuse_depth = 0, glossy_depth = 0, transparent_depth = 0, transmission_depth = 0;
  // Image textures
  const TextureSet* textures = nullptr;
  UvFootprint uv_footprint;
};

}  // namespace strata
