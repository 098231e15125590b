// A compiled shading program (shader/shader_compiler.h): a flat list of instructions
// over a register file of float3 values (a float in x), in the manner of Cycles' SVM.
// Running one allocates nothing and calls nothing virtual (shader/shader_vm.h). Its
// outputs are the closures with their weights and inputs, and the emission.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "strata/math/vec.h"
#include "strata/shader/closure_desc.h"

namespace strata {

using ShaderReg = std::uint16_t;
inline constexpr ShaderReg kNoReg = 0xffff;

/// What an instruction computes; `mode` and `mode2` carry its node's settings.
enum class ShaderOp : std::uint16_t {
  // Plumbing: Blender's implicit socket conversions, closure weights, Bump's offsets.
  ColorToFloat, VectorToFloat, FloatToVector, ScaleColor, MultiplyColor, AddColor, OneMinusClamped, Clamp01,
  BumpEnter, BumpLeave,
  // Input
  TexCoord, Geometry, ObjectInfo, LayerWeight, Fresnel, LightPath, CameraData, UVMap, Tangent, Attribute,
  VertexColor, Wireframe,
  // Converter, colour and vector
  Math, VectorMath, MapRange, Clamp, Mix, Invert, Gamma, BrightContrast, HueSaturation, RgbToBw, ColorRamp,
  RgbCurves, VectorCurves, FloatCurve, SeparateColor, CombineColor, SeparateXyz, CombineXyz, Blackbody, Wavelength,
  Mapping, VectorRotate, VectorTransform, Normal, NormalMap, Bump,
  SetNormal,  // the material's Displacement (Bump Only): the shading normal the surface sees
  Displacement, VectorDisplacement,
  // Texture
  TexImage, TexNoise, TexVoronoi, TexMusgrave, TexWave, TexMagic, TexBrick, TexChecker, TexGradient, TexWhiteNoise,
  TexMapping,  // a procedural texture's own mapping of its vector
};

inline constexpr int kMaxInstructionInputs = 10;
inline constexpr int kMaxInstructionOutputs = 5;

struct ShaderInstruction {
  ShaderOp op = ShaderOp::Clamp01;
  std::uint8_t mode = 0, mode2 = 0;
  std::array<ShaderReg, kMaxInstructionInputs> in;
  std::array<ShaderReg, kMaxInstructionOutputs> out;
  std::uint32_t data = 0;  ///< offset into ShaderProgram::data (ramps, curves, extra settings)
  ShaderInstruction() { in.fill(kNoReg); out.fill(kNoReg); }
};

/// The closure inputs a program sets per point (ClosureDesc's fields).
enum class ClosureParam : std::uint8_t {
  Color, Roughness, Ior, Anisotropic, AnisotropicRotation, Metallic, Specular, SpecularTint, Sheen, SheenTint,
  Clearcoat, ClearcoatRoughness, Transmission, TransmissionRoughness, Subsurface, SubsurfaceColor, Count
};
inline constexpr int kClosureParamCount = int(ClosureParam::Count);

/// One BSDF node reached from the output: its kind and settings, and the registers
/// its weight, inputs and normal are read from at a point.
struct ProgramClosure {
  ClosureDesc base;  ///< type, distribution; the inputs' values where no register sets them
  ShaderReg weight = kNoReg;  ///< colour; kNoReg: base.weight
  std::array<ShaderReg, kClosureParamCount> params;
  ShaderReg normal = kNoReg;  ///< kNoReg: the surface's own normal
  ProgramClosure() { params.fill(kNoReg); }
};

/// What a program reads of the point, so the kernel computes only that.
struct ShaderNeeds {
  bool uv = false, generated = false, tangent = false, derivatives = false, object_info = false;
  bool path_state = false, camera = false, textures = false;
  bool filtered_images = false;  ///< an image looked up over the pixel's footprint
};

struct ShaderProgram {
  std::vector<ShaderInstruction> code;
  std::vector<Vec3> registers;  ///< the register file's initial values (constants; the rest 0)
  std::vector<float> data;
  std::vector<ProgramClosure> closures;
  ShaderReg emission = kNoReg;  ///< emitted radiance; kNoReg: none
  ShaderNeeds needs;
  /// The tangent its anisotropic closures follow (scene_desc.h TangentSource): an
  /// unlinked Tangent input is Cycles' radial tangent around Z, a Tangent node its own.
  TangentSource tangent = TangentSource::None;
  /// Everything folded: the closures' bases and `constant_emission` are the material.
  bool is_constant() const { return code.empty(); }
  /// Something must run per hit: instructions, or a closure's own normal.
  bool varies() const {
    if (!code.empty()) return true;
    for (const ProgramClosure& c : closures)
      if (c.normal != kNoReg) return true;
    return false;
  }
  Rgb constant_emission{0.0f};  ///< when `emission` is kNoReg (as computed: may be negative)
  /// The emission register's value as computed (tests compare it with Cycles' bake).
  Rgb raw_emission(const Vec3* r) const { return emission == kNoReg ? constant_emission : r[emission]; }
};

/// An image a program looks up: over the pixel's footprint at the mesh's UVs, or at
/// its finest level at other coordinates.
struct ShaderImageRead {
  std::uint32_t texture = 0;
  bool filtered = false;
};
std::vector<ShaderImageRead> image_reads(const ShaderProgram& program);

}  // namespace strata
