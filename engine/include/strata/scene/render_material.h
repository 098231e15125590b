// A material as the renderer keeps it: its BSDF prebuilt from the constant inputs,
// what it lets through or cuts out, its colours for the Color passes, and only for a
// material that varies over the surface, what the per-hit build reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "strata/bsdf/bsdf.h"
#include "strata/scene/scene_desc.h"
#include "strata/shader/shader_program.h"

namespace strata {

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
  /// A node graph that varies: run at every hit (its closures replace `bsdf`).
  std::shared_ptr<const ShaderProgram> program;
  bool textured() const { return !textures.empty(); }
  bool needs_uvs() const {
    return !textures.empty() || normal_map.texture >= 0 || tangent == TangentSource::UVMap ||
           (program && program->needs.uv);
  }
  bool needs_tangents() const {
    return (normal_map.texture >= 0 && normal_map.space == NormalMapSpace::Tangent) ||
           tangent == TangentSource::UVMap || (program && program->needs.tangent);
  }
  bool needs_generated() const {
    return tangent == TangentSource::RadialX || tangent == TangentSource::RadialY ||
           tangent == TangentSource::RadialZ || (program && program->needs.generated);
  }
};

/// Blender's material for objects without one: grey diffuse.
RenderMaterial default_material();

/// Validates a material description (its inputs finite, its textures among the
/// scene's `texture_count`) and converts it. Throws strata::Error naming the
/// material; warns where Cycles would change an input too.
RenderMaterial convert_material(const MaterialDesc& md, std::size_t texture_count, std::vector<std::string>& warnings);

}  // namespace strata
