// The passes a render can produce besides Combined: path-class passes (a light path
// expression each), the Cycles-compatible light passes (classified by the first
// bounce only, Direct/Indirect divided by Color, so compositing set-ups made for
// Cycles work unchanged), and data passes. Only requested passes are accumulated.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace strata {

enum class PassType {
  PathClass,  ///< light whose path matches `expression`
  // Cycles-compatible light passes, Blender's names:
  DiffuseDirect,       ///< DiffDir
  DiffuseIndirect,     ///< DiffInd
  DiffuseColor,        ///< DiffCol
  GlossyDirect,        ///< GlossDir
  GlossyIndirect,      ///< GlossInd
  GlossyColor,         ///< GlossCol
  TransmissionDirect,  ///< TransDir
  TransmissionIndirect,///< TransInd
  TransmissionColor,   ///< TransCol
  Emission,            ///< Emit
  Environment,         ///< Env
  // Data passes:
  Depth,               ///< Depth: distance along the camera's view axis (1e10 for the world)
  Normal,              ///< Normal: world-space shading normal of the first hit
  UV,                  ///< UV: first hit's UV map, (u, v, 1); (0, 0, 0) for the world
  ObjectIndex,         ///< IndexOB: the object's pass index
  MaterialIndex,       ///< IndexMA: the material's pass index
  DenoisingAlbedo,     ///< Denoising Albedo
  DenoisingNormal,     ///< Denoising Normal
  ShadowCatcher,       ///< Shadow Catcher: what other objects make of a shadow catcher's light (film/shadow_catcher.h)
  // The film's own accumulators for shadow catchers (no Blender pass):
  CatcherMatte,        ///< the light before a catcher split, and its alpha
  CatcherLight,        ///< the catcher paths' light
  CatcherSamples,      ///< samples that met a catcher first
  CatcherBackdrop,     ///< the world along the camera rays
};

struct PassRequest {
  std::string name;        ///< as it appears in Blender (unique per render)
  PassType type = PassType::PathClass;
  std::string expression;  ///< PathClass only
};

int pass_channels(PassType type);
/// Data passes that hold one sample's value (index 0), never an average: ids and depth.
bool pass_is_first_sample_only(PassType type);
/// Blender's pass name for a Cycles-compatible or data pass type.
std::string_view blender_pass_name(PassType type);
std::optional<PassType> pass_type_from_blender_name(std::string_view name);

}  // namespace strata
