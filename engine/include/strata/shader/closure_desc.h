// ClosureDesc: one BSDF node of a material, the closure a shading program outputs
// (shader/shader_program.h) and the scene description's closures (scene/scene_desc.h).
#pragma once

#include <cstdint>
#include <vector>

#include "strata/core/color3.h"

namespace strata {

/// One BSDF node of a material, after Mix and Add Shader nodes were folded into its
/// weight. Parameters are Blender 3.4's node inputs (roughness as the user sets it).
/// Anisotropic: Blender 3.4's Anisotropic BSDF node (its own roughness-to-alpha mapping).
/// Transparent: Blender's Transparent BSDF, light passing straight through, tinted by
/// weight x color (Principled Alpha below 1 is exported as one beside the Principled).
/// Holdout: Blender's Holdout shader, a cut-out of the camera's view (weight x color).
enum class ClosureType { Diffuse, Glossy, Glass, Refraction, Translucent, Principled, Anisotropic, Transparent, Holdout };
enum class Distribution { Sharp, Beckmann, GGX, MultiscatterGGX };

/// ClosureDesc inputs that may be bound to an image texture.
enum class ClosureInput : std::uint8_t {
  Color, SubsurfaceColor, Roughness, Metallic, Specular, SpecularTint, Sheen, Clearcoat,
  ClearcoatRoughness, Transmission, TransmissionRoughness, Subsurface,
  /// A factor of the closure's weight: a Mix Shader's Fac (Weight for its second
  /// shader, WeightComplement, 1 - Fac, for its first) or Principled Alpha, clamped to [0, 1].
  Weight, WeightComplement
};
/// Which output of an Image Texture node drives the input: its colour (a float input
/// takes its luminance, as Blender converts colour to float) or its alpha. Cycles gives
/// an image's colour premultiplied by its alpha unless the node's Alpha output is used
/// too (ColorAssociated: the add-on decides, as Cycles' ImageTextureNode does).
enum class TextureOutput : std::uint8_t { Color, Alpha, ColorAssociated };

/// A ClosureDesc input read per shading point from SceneDesc::textures[texture]
/// (at the mesh's UV map) instead of its constant value.
struct TextureBinding {
  ClosureInput input = ClosureInput::Color;
  std::uint32_t texture = 0;
  TextureOutput output = TextureOutput::Color;
};

struct ClosureDesc {
  ClosureType type = ClosureType::Diffuse;
  Color3 weight{1, 1, 1};               ///< product of the Mix factors above it
  Color3 color{0.8f, 0.8f, 0.8f};       ///< Color input; Principled: Base Color
  float roughness = 0.5f;
  Distribution distribution = Distribution::GGX;
  float ior = 1.45f;
  /// Principled: Anisotropic in [0, 1]; Anisotropic BSDF: Anisotropy in [-1, 1]. Rotation
  /// turns the material's tangent about the normal by 2 pi x rotation (as Cycles).
  float anisotropic = 0, anisotropic_rotation = 0;
  // Principled BSDF (v1) only:
  float metallic = 0, specular = 0.5f, specular_tint = 0;
  float sheen = 0, sheen_tint = 0.5f;
  float clearcoat = 0, clearcoat_roughness = 0.03f;
  float transmission = 0, transmission_roughness = 0;
  float subsurface = 0;
  Color3 subsurface_color{0.8f, 0.8f, 0.8f};
  std::vector<TextureBinding> textures;  ///< inputs read from image textures
};


/// The tangent anisotropic closures align their roughness with, as Cycles 3.4 makes it
/// (svm_node_tangent): radial around the object's X, Y or Z axis from the generated
/// coordinates (an unlinked Tangent input is RadialZ), or the UV map's MikkTSpace
/// tangent (Tangent node, UV Map mode; the mesh's corner_tangents).
enum class TangentSource : std::uint8_t { None, RadialX, RadialY, RadialZ, UVMap };

}  // namespace strata
