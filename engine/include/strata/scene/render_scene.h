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
#include "strata/bsdf/bsdf.h"
#include "strata/camera/camera.h"
#include "strata/light/light_sampler.h"
#include "strata/math/transform.h"
#include "strata/render/settings.h"
#include "strata/scene/consistent_normal.h"
#include "strata/scene/mesh_repair.h"
#include "strata/scene/scene_desc.h"
#include "strata/texture/image_texture.h"

namespace strata {

struct RenderMesh {
  std::string name;
  std::vector<Vec3> positions;  ///< object space minus `centre`, one padding element at the end (Embree)
  Vec3d centre;                 ///< of the mesh's bounding box, folded into its instances' transforms
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> corner_normals; ///< 3 per triangle, packed (math/packed_normal.h); empty: flat
  std::vector<float> corner_uvs;             ///< 6 per triangle; kept only when a pass or a texture reads them
  ConsistentNormalAlphas normal_alphas;      ///< only with corner_normals (scene/consistent_normal.h)
  /// Smooth, its normals bent as Cycles bends them (RenderSettings::shading_normals).
  bool valid_reflection = false;
  /// 3 per triangle, packed unit tangents (object space), with `tangent_signs` (bit k
  /// set: corner k's bitangent sign is -1); only for meshes with a tangent-space normal map.
  std::vector<std::uint32_t> corner_tangents;
  std::vector<std::uint8_t> tangent_signs;
  std::vector<std::uint32_t> material_slots; ///< 1 per triangle; empty: slot 0
  /// Generated coordinates minus 0.5 at a stored position p: (p + generated_offset) x
  /// generated_scale; only for meshes with radial tangents (has_generated).
  bool has_generated = false;
  Vec3 generated_offset{0.0f}, generated_scale{0.0f};
  std::size_t vertex_count() const { return positions.empty() ? 0 : positions.size() - 1; }
};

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
};

/// BSDF nodes a material with texture-bound inputs may have (built per hit on the stack).
inline constexpr std::size_t kMaxTexturedClosures = 8;

/// A closure input bound to a texture, for the per-hit BSDF build.
struct MaterialTexture {
  std::uint32_t closure = 0;  ///< index into RenderMaterial::closures
  TextureBinding binding;
};

struct RenderMaterial {
  Bsdf bsdf;  ///< prebuilt from the constant inputs (textured inputs at their defaults)
  Rgb emission;
  /// What passes straight through (Transparent BSDF nodes, Principled Alpha): the
  /// integrator continues a path through the surface with probability of its mean.
  Rgb transparency{0.0f};
  /// Holdout shader nodes: how much of the surface is cut out of the camera's view.
  Rgb holdout{0.0f};
  float pass_index = 0;
  bool has_dielectric = false;  ///< eta depends on the side a ray arrives from
  /// Some closure's weight is read from a texture (a Mix Fac, Principled Alpha): its
  /// transparency and holdout vary over the surface (surface_masks_at); the constant
  /// ones above are their values with every such factor 1.
  bool textured_weights = false;
  Rgb diffuse_color, glossy_color, transmission_color;  ///< for the Color passes
  // Only for materials whose BSDF varies over the surface (built per hit):
  std::vector<ClosureDesc> closures;  ///< without their texture bindings; also of glossy ones (Filter Glossy)
  std::vector<MaterialTexture> textures;
  NormalMapDesc normal_map;
  TangentSource tangent = TangentSource::None;  ///< only when a closure is anisotropic
  bool textured() const { return !textures.empty(); }
  bool needs_uvs() const { return !textures.empty() || normal_map.texture >= 0 || tangent == TangentSource::UVMap; }
  bool needs_tangents() const {
    return (normal_map.texture >= 0 && normal_map.space == NormalMapSpace::Tangent) || tangent == TangentSource::UVMap;
  }
  bool needs_generated() const {
    return tangent == TangentSource::RadialX || tangent == TangentSource::RadialY || tangent == TangentSource::RadialZ;
  }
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
  Vec3d world_offset_;
  Camera camera_;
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
