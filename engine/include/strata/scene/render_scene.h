// The immutable render-time scene that commit() makes from a SceneDesc: validated,
// camera-relative, flat arrays, only the per-vertex data the scene uses (corner
// normals are dropped for flat meshes), the light sampler and the Embree BVH.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "strata/accel/embree_scene.h"
#include "strata/camera/camera.h"
#include "strata/light/light_sampler.h"
#include "strata/math/transform.h"
#include "strata/settings/render_settings.h"
#include "strata/scene/mesh_repair.h"
#include "strata/scene/render_material.h"
#include "strata/scene/render_mesh.h"
#include "strata/scene/scene_desc.h"
#include "strata/texture/image_texture.h"

namespace strata {

struct RenderInstance {
  std::string name;
  std::uint32_t mesh = 0;
  Affine to_world;      ///< object -> camera-relative world
  Affine normal_to_world;
  std::uint32_t material_offset = 0, material_count = 0;  ///< into RenderScene::material_map
  bool negative_scale = false;  ///< determinant < 0: the winding is reversed
  float pass_index = 0;
  /// Shadow terminator (scene/shadow_terminator.h); only smooth meshes use them.
  float terminator_cutoff = 0;     ///< Geometry Offset
  float terminator_frequency = 1;  ///< from the Shading Offset; 1: none
  RayVisibility visibility = kVisibleToAllRays;
  bool is_holdout = false;
  bool is_shadow_catcher = false;
  /// What shading programs read (scene/surface_point.h shader_globals_at): the object's
  /// own transforms in absolute world space, its colour and random number.
  Affine object_to_world, world_to_object;
  Vec3 color{1.0f};
  float alpha = 1, random = 0;
};

/// Feature bits derived once at commit, so the kernel pays only for what a scene uses.
struct SceneFeatures {
  bool has_lights = false;          ///< anything next-event estimation can sample
  bool has_intersectable_lights = false;
  bool has_distant_lights = false;
  bool has_emissive_triangles = false;
  bool has_background = false;      ///< non-black world
  bool has_transparency = false;    ///< some material lets light pass straight through
  bool has_holdout = false;         ///< a holdout object or Holdout shader
  bool has_shadow_catcher = false;  ///< an object is a shadow catcher
  /// Per-hit surface work beyond a constant BSDF: textured inputs, normal maps,
  /// anisotropic tangents.
  bool has_surface_detail = false;
  bool has_dielectrics = false;     ///< a material whose eta flips when a ray leaves it
};

class RenderScene {
 public:
  /// Validates and builds. Throws strata::Error naming the object and the problem.
  RenderScene(const SceneDesc& desc, const FilmDesc& film, const RenderSettings& settings,
              std::vector<std::string>& warnings);

  const Camera& camera() const { return camera_; }
  /// Camera-relative world positions are absolute ones minus this.
  const Vec3d& world_offset() const { return world_offset_; }
  /// Cycles' camera space in absolute world space (x right, y up, z forward): shading
  /// programs' Camera coordinates.
  const Affine& world_to_camera() const { return world_to_camera_; }
  const Affine& camera_to_world() const { return camera_to_world_; }
  /// Cycles' worldtondc (Texture Coordinate's Window), row-major, applied with the divide by w.
  const std::array<float, 16>& world_to_ndc() const { return world_to_ndc_; }
  /// What texture lookups scale the camera's pixel footprint by: pbrt-v4's
  /// max(1/8, 1/sqrt(samples)). Many samples per pixel already average the texture over
  /// the pixel filter; a full-pixel footprint on top blurs it twice, away from Cycles'
  /// image (which looks textures up unfiltered).
  float texture_footprint_scale() const { return texture_footprint_scale_; }
  const EmbreeScene& accel() const { return accel_; }
  const LightSampler& lights() const { return lights_; }
  const SceneFeatures& features() const { return features_; }
  const Rgb& background() const { return background_; }
  const TextureSet& textures() const { return textures_; }

  const RenderInstance& instance(std::uint32_t i) const { return instances_[i]; }
  const RenderMesh& mesh(std::uint32_t i) const { return meshes_[i]; }
  /// The camera-relative world positions a flattened object is traced with (with
  /// Embree's padding element), to_world.point() of its mesh's positions bit for bit, as
  /// hit points are rebuilt; empty for an object traced as an Embree instance.
  const std::vector<Vec3>& flattened_positions(std::uint32_t instance) const { return flattened_positions_[instance]; }
  const RenderMaterial& material_of(const RenderInstance& inst, std::uint32_t primitive) const;
  /// The light sampler's emitter index of an emissive triangle hit by a ray;
  /// LightTree::kNone for a triangle next-event estimation cannot pick (no area).
  std::uint32_t emitter_of(std::uint32_t instance, std::uint32_t primitive) const {
    const std::uint32_t first = emitter_offset_[instance];
    return first == LightTree::kNone ? LightTree::kNone : triangle_emitter_[first + primitive];
  }
  std::size_t memory_bytes() const;
  /// Of memory_bytes(): Embree's BVHs, triangle clusters, flattened world positions.
  std::size_t bvh_memory_bytes() const;
  /// memory_bytes() with the BVH at its build peak (Embree's temporaries included).
  std::size_t peak_memory_bytes() const;
  /// Meshes that had triangles dropped or corner normals replaced (scene/mesh_repair.h).
  const std::vector<MeshDefects>& mesh_defects() const { return mesh_defects_; }

 private:
  // The constructor's steps, in order (each may throw strata::Error or add warnings).
  void add_materials(const SceneDesc& desc, std::vector<std::string>& warnings);
  /// Meshes and, where a material reads them, the textures.
  void add_meshes_and_textures(const SceneDesc& desc, const RenderSettings& settings,
                               std::vector<std::string>& warnings);
  /// Returns the emissive triangles of every instance, in world space.
  std::vector<EmissiveTriangle> add_instances(const SceneDesc& desc);
  RenderInstance make_instance(const InstanceDesc& id, std::size_t scene_materials);
  void add_emissive_triangles(std::uint32_t instance, std::vector<EmissiveTriangle>& emitters);
  void build_bvh(const RenderSettings& settings);
  void add_flattened(std::uint32_t instance);
  void build_light_sampler(std::vector<Light> lamps, std::vector<EmissiveTriangle> emitters,
                           const RenderSettings& settings);
  void derive_features();

  Vec3d world_offset_;
  Camera camera_;
  Affine camera_to_world_, world_to_camera_;
  std::array<float, 16> world_to_ndc_{};
  std::vector<RenderMesh> meshes_;
  std::vector<RenderInstance> instances_;
  std::vector<std::vector<Vec3>> flattened_positions_;  ///< per instance (RenderSettings::flatten_meshes)
  float texture_footprint_scale_ = 1.0f;
  std::vector<RenderMaterial> materials_;     ///< [0] is the default material
  std::vector<std::uint32_t> material_map_;   ///< per instance slot -> materials_ index
  LightSampler lights_;
  /// Per instance, where its triangles start in triangle_emitter_ (kNone: no emissive ones).
  std::vector<std::uint32_t> emitter_offset_;
  std::vector<std::uint32_t> triangle_emitter_;
  Rgb background_;
  SceneFeatures features_;
  TextureSet textures_;
  EmbreeScene accel_;
  std::vector<MeshDefects> mesh_defects_;
};

}  // namespace strata
