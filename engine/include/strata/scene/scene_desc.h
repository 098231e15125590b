// The edit-time description of a scene, as the add-on exports it: plain arrays and
// small records, no Embree, no derived data. `commit()` (render/render_scene.h)
// validates it and turns it into the immutable render-time scene.
//
// Conventions: metres; matrices are row-major 4x4 in double, mapping the object's
// local space to world space (Blender's `matrix_world`); colours are linear RGB in
// the scene-linear space; light power as Blender shows it (W, or W/m^2 for a sun),
// already multiplied by the light's colour.
//
// The records a subsystem reads live with it (camera/camera_desc.h, light/light_desc.h,
// texture/texture_desc.h, shader/closure_desc.h, core/color3.h); this header adds the mesh, material, instance
// and world records and aggregates them all into SceneDesc.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "strata/camera/camera_desc.h"
#include "strata/core/color3.h"
#include "strata/core/ray_visibility.h"
#include "strata/light/light_desc.h"
#include "strata/math/matrix4.h"
#include "strata/shader/closure_desc.h"
#include "strata/texture/texture_desc.h"

namespace strata {

struct ShaderProgram;  // shader/shader_program.h

/// One mesh in object space, shared by every instance that uses it.
struct MeshDesc {
  std::string name;                     ///< mesh (or object) name, for messages
  std::vector<float> positions;         ///< 3 per vertex
  std::vector<std::uint32_t> triangles; ///< 3 vertex indices per triangle
  std::vector<float> corner_normals;    ///< 9 per triangle (3 corners x xyz); empty: flat
  std::vector<float> corner_uvs;        ///< 6 per triangle (3 corners x uv); may be empty
  /// 12 per triangle (3 corners x tangent xyz + bitangent sign), MikkTSpace as Blender's
  /// calc_tangents() gives them; only for meshes with a tangent-space normal map.
  std::vector<float> corner_tangents;
  std::vector<std::uint32_t> material_slots;  ///< 1 per triangle; empty: slot 0 everywhere
  /// Blender's texture space (Mesh.texspace_location / texspace_size, object space): the
  /// generated coordinates (co - location) / (2 size) + 0.5 that Cycles' radial tangents
  /// are made from. Only for meshes whose materials have such tangents.
  bool has_texture_space = false;
  std::array<float, 3> texture_space_location{0, 0, 0}, texture_space_size{1, 1, 1};
};

/// A placement of a mesh. `materials[slot]` is an index into SceneDesc::materials.
struct InstanceDesc {
  std::string name;  ///< object name, for messages
  std::uint32_t mesh = 0;
  Matrix4d object_to_world = identity_matrix();
  std::vector<std::uint32_t> materials;  ///< empty: the default material
  int pass_index = 0;                    ///< Blender's object pass index (IndexOB)
  /// Cycles' Object > Shading > Shadow Terminator (scene/shadow_terminator.h), in [0, 1].
  float shadow_terminator_geometry_offset = 0.1f;
  float shadow_terminator_offset = 0.0f;  ///< Shading Offset
  RayVisibility visibility = kVisibleToAllRays;  ///< the rays that see it (and its emission)
  /// Object > Visibility > Mask > Holdout, or its view layer's collection Holdout: the
  /// camera sees a cut-out where it is (black; alpha 0 with Film > Transparent).
  bool is_holdout = false;
  /// Object > Visibility > Mask > Shadow Catcher: the camera sees the shadows and
  /// light other objects add to it, not the object itself (Cycles' compositing).
  bool is_shadow_catcher = false;
  /// Object Info: the object's Color property (RGBA) and, for an instance (particles,
  /// collection instances), Blender's per-instance random id (DEG ObjectInstance.random_id);
  /// none: an object of its own, whose random number Cycles makes from its name. Read by
  /// shading programs only.
  std::array<float, 4> color{1, 1, 1, 1};
  std::optional<std::uint32_t> random_id;
};

enum class NormalMapSpace { Tangent, Object, World };

/// A Normal Map node feeding the material's BSDFs (all closures share it).
struct NormalMapDesc {
  std::int32_t texture = -1;  ///< into SceneDesc::textures; -1: no normal map
  NormalMapSpace space = NormalMapSpace::Tangent;
  float strength = 1;
};


/// A material: its BSDF nodes and its emission. Without closures the material is a
/// Lambertian surface of `base_color` (the foundation's form, still accepted).
struct MaterialDesc {
  std::string name;
  Color3 base_color{0.8f, 0.8f, 0.8f};  ///< diffuse albedo when `closures` is empty
  std::vector<ClosureDesc> closures;
  Color3 emission{0, 0, 0};             ///< emitted radiance (colour x strength)
  int pass_index = 0;                   ///< Blender's material pass index (IndexMA)
  NormalMapDesc normal_map;
  TangentSource tangent = TangentSource::None;  ///< for its anisotropic closures
  /// Its node graph compiled (shader/shader_compiler.h), where it varies over the surface
  /// or along paths: run at every hit. Null: `closures` and `emission` are the material.
  std::shared_ptr<const ShaderProgram> program;
};

struct WorldDesc {
  Color3 background{0.05f, 0.05f, 0.05f};  ///< radiance (colour x strength)
};

struct SceneDesc {
  std::vector<MeshDesc> meshes;
  std::vector<InstanceDesc> instances;
  std::vector<MaterialDesc> materials;
  std::vector<LightDesc> lights;
  std::vector<TextureDesc> textures;
  CameraDesc camera;
  WorldDesc world;
  /// OCIO config that names the textures' colour spaces (Blender's own); its
  /// scene_linear role is the render's space. Empty: $OCIO.
  std::string color_config;
};

/// Bytes the description's arrays hold (meshes, packed images): what the core keeps
/// alive, beside the scene it builds from them, until a session is constructed.
std::size_t memory_bytes(const SceneDesc& scene);

}  // namespace strata
