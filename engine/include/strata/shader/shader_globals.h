// What a shading program may read at the point it runs: the geometry of the hit, its
// coordinates, the object it belongs to and the path that reached it. The kernel fills
// only what the program needs (ShaderNeeds); the rest keeps its defaults.
#pragma once

#include <array>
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
  /// Evaluating a light's or the background's emission reached by a bounce (Cycles'
  /// PATH_RAY_EMISSION): Ray Depth counts one more, as for shadow rays.
  kPathEmission = 1u << 8,
};

struct ShaderGlobals {
  Vec3 P;                ///< world position
  /// Unit shading normal without maps, on the viewer's side (Cycles' sd->N). A material's
  /// Displacement (Bump Only) replaces it while the program runs: afterwards it is the
  /// normal of the closures that have no normal register.
  Vec3 N{0, 0, 1};
  Vec3 Ng{0, 0, 1};      ///< unit geometric normal, on the viewer's side (Cycles' sd->Ng)
  Vec3 I{0, 0, 1};       ///< unit direction towards the viewer (Cycles' sd->I)
  /// Cycles' compact differential: the radius of one pixel's footprint at P. Bump
  /// offsets P by dP along make_orthonormals(Ng) (shader/nodes/bump_offsets.h), as Cycles.
  float dP = 0;
  Vec3 uv;               ///< the UV map's (u, v, 0)
  /// Change of uv for Bump's two offsets of P: dP times make_orthonormals(Ng)'s two
  /// directions, mapped to UV through the triangle's dP/du, dP/dv (Cycles' du, dv).
  Vec3 duv_dx, duv_dy;
  Vec3 generated;        ///< Blender's generated (texture space) coordinates
  Vec3 generated_dx, generated_dy;  ///< change of `generated` for Bump's two offsets (as duv_dx)
  Vec3 object_position;  ///< P in object space
  /// The UV map's MikkTSpace tangent in object space as the triangle interpolates it
  /// (not normalized: Cycles' tangent attribute) and its bitangent sign; zero without one.
  Vec3 uv_tangent;
  float tangent_sign = 1;
  /// The unit smooth normal before the viewer's side is chosen (world space).
  Vec3 interpolated_normal{0, 0, 1};
  /// The normal Cycles' tangent-space Normal Map builds on, in object space, before the
  /// viewer's side is chosen: on smooth faces the vertex normals (each in object space,
  /// unit) interpolated and not normalized; on flat faces the geometric normal taken
  /// to object space (normalize(transpose(object_to_world) Ng)).
  Vec3 object_normal{0, 0, 1};
  float bary_u = 0, bary_v = 0;  ///< the triangle's barycentrics (Cycles' sd->u, sd->v); Parametric is (1-u-v, u)
  Vec3 dbary_dx, dbary_dy;       ///< change of (bary_u, bary_v, 0) for Bump's two offsets (Cycles' du, dv)
  /// Geometry's Random Per Island, as Cycles' sync makes it per triangle: the mesh's
  /// vertices joined along its edges into islands (Cycles' DisjointSet, union by rank, in
  /// edge order); hash_uint_to_float(the island's root vertex) (util/hash.h).
  float random_per_island = 0;
  /// The triangle's vertices in world space (Wireframe: the distance to its edges).
  std::array<Vec3, 3> triangle{};
  bool backfacing = false;       ///< the viewer sees the face's back (N and Ng already flipped)
  Affine object_to_world, world_to_object;
  /// Cycles' camera space: x right, y up, z forward (Blender's camera matrix with its z
  /// axis negated).
  Affine world_to_camera, camera_to_world;
  /// Cycles' worldtondc: world to the camera's normalized device coordinates ((0, 0) the
  /// frame's bottom left, (1, 1) its top right), a projective 4x4 (row-major) applied with
  /// the division by w; Texture Coordinate's Window.
  std::array<float, 16> world_to_ndc{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  // Object Info
  Vec3 object_location;  ///< the object's origin in world space
  Vec3 object_color{1, 1, 1};  ///< the object's Color property (rgb; its alpha is object_alpha)
  float object_alpha = 1;
  float object_index = 0, material_index = 0;  ///< the object's and the material's Pass Index
  /// Cycles' random number of the object: hash_uint2(hash_string(name), 0) / (2^32 - 1)
  /// for an object that is no instance (util/hash.h; an instance: its own random id).
  float object_random = 0;
  // Light Path
  std::uint32_t path_flags = kPathCamera;
  float ray_length = 0;  ///< distance the ray travelled to the point
  /// Bounces of the path before this point: total, diffuse, glossy, transparent,
  /// transmission (Cycles' integrator state; the program adds the one more total bounce
  /// Cycles counts for shadow rays and kPathEmission).
  float ray_depth = 0, diffuse_depth = 0, glossy_depth = 0, transparent_depth = 0, transmission_depth = 0;
  // Bump's offsets (the program's own state: the kernel leaves these as they are). While
  // BumpEnter has moved the point, the nodes Cycles has no offset variant of (Camera Data,
  // Tangent, Geometry's Tangent) read the point as it was.
  int bump_depth = 0;
  int bump_offset = 0;  ///< the outermost offset: 0 along dx, 1 along dy (Wireframe's own offset)
  Vec3 unmoved_P, unmoved_generated;
  // Image textures
  const TextureSet* textures = nullptr;
  UvFootprint uv_footprint;
};

}  // namespace strata
