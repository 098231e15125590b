// The shading program's virtual machine (see shader/shader_vm.h).
#include "strata/shader/shader_vm.h"

#include <algorithm>
#include <cstring>

#include "nodes/color_eval.h"
#include "nodes/image_eval.h"
#include "nodes/input_eval.h"
#include "nodes/math_eval.h"
#include "nodes/node_eval.h"
#include "nodes/texture_eval.h"
#include "nodes/vector_eval.h"

namespace strata {

namespace {

using shader::f;
using shader::set;
using shader::v;

/// Cycles' colour-to-float conversion, with the weights of RGB to BW.
float rgb_to_gray(const Vec3& c) {
  return shader::kRgbToY[0] * c.x + shader::kRgbToY[1] * c.y + shader::kRgbToY[2] * c.z;
}

/// Blender's implicit conversions and the closures' weights.
void run_plumbing(const ShaderInstruction& ins, Vec3* r) {
  const auto& in = ins.in;
  switch (ins.op) {
    case ShaderOp::ColorToFloat: set(r, ins.out[0], rgb_to_gray(v(r, in[0]))); break;
    case ShaderOp::VectorToFloat: {
      const Vec3& a = v(r, in[0]);
      set(r, ins.out[0], (a.x + a.y + a.z) * (1.0f / 3.0f));
      break;
    }
    case ShaderOp::FloatToVector: set(r, ins.out[0], Vec3(f(r, in[0]))); break;
    case ShaderOp::ScaleColor: set(r, ins.out[0], v(r, in[0]) * f(r, in[1])); break;
    case ShaderOp::MultiplyColor: set(r, ins.out[0], v(r, in[0]) * v(r, in[1])); break;
    case ShaderOp::AddColor: set(r, ins.out[0], v(r, in[0]) + v(r, in[1])); break;
    case ShaderOp::OneMinusClamped: {
      const float x = f(r, in[0]);
      set(r, ins.out[0], 1.0f - (x > 0.0f ? std::min(x, 1.0f) : 0.0f));  // NaN: 0, as saturate
      break;
    }
    case ShaderOp::Clamp01: {
      const float x = f(r, in[0]);
      set(r, ins.out[0], x > 0.0f ? std::min(x, 1.0f) : 0.0f);
      break;
    }
    default: break;
  }
}

}  // namespace

void run_instruction(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  switch (ins.op) {
    case ShaderOp::ColorToFloat:
    case ShaderOp::VectorToFloat:
    case ShaderOp::FloatToVector:
    case ShaderOp::ScaleColor:
    case ShaderOp::MultiplyColor:
    case ShaderOp::AddColor:
    case ShaderOp::OneMinusClamped:
    case ShaderOp::Clamp01: run_plumbing(ins, r); break;
    case ShaderOp::TexCoord:
    case ShaderOp::Geometry:
    case ShaderOp::ObjectInfo:
    case ShaderOp::LayerWeight:
    case ShaderOp::Fresnel:
    case ShaderOp::LightPath:
    case ShaderOp::CameraData:
    case ShaderOp::UVMap:
    case ShaderOp::Tangent:
    case ShaderOp::Attribute:
    case ShaderOp::VertexColor:
    case ShaderOp::Wireframe: shader::run_input_op(ins, data, g, r); break;
    case ShaderOp::Math:
    case ShaderOp::VectorMath:
    case ShaderOp::MapRange:
    case ShaderOp::Clamp:
    case ShaderOp::SeparateXyz:
    case ShaderOp::CombineXyz: shader::run_math_op(ins, data, g, r); break;
    case ShaderOp::Mix:
    case ShaderOp::Invert:
    case ShaderOp::Gamma:
    case ShaderOp::BrightContrast:
    case ShaderOp::HueSaturation:
    case ShaderOp::RgbToBw:
    case ShaderOp::ColorRamp:
    case ShaderOp::RgbCurves:
    case ShaderOp::VectorCurves:
    case ShaderOp::FloatCurve:
    case ShaderOp::SeparateColor:
    case ShaderOp::CombineColor:
    case ShaderOp::Blackbody:
    case ShaderOp::Wavelength: shader::run_color_op(ins, data, g, r); break;
    case ShaderOp::BumpEnter:
    case ShaderOp::BumpLeave:
    case ShaderOp::Mapping:
    case ShaderOp::VectorRotate:
    case ShaderOp::VectorTransform:
    case ShaderOp::Normal:
    case ShaderOp::NormalMap:
    case ShaderOp::Bump:
    case ShaderOp::SetNormal:
    case ShaderOp::Displacement:
    case ShaderOp::VectorDisplacement: shader::run_vector_op(ins, data, g, r); break;
    case ShaderOp::TexImage: shader::run_image_op(ins, data, g, r); break;
    case ShaderOp::TexNoise:
    case ShaderOp::TexVoronoi:
    case ShaderOp::TexMusgrave:
    case ShaderOp::TexWave:
    case ShaderOp::TexMagic:
    case ShaderOp::TexBrick:
    case ShaderOp::TexChecker:
    case ShaderOp::TexGradient:
    case ShaderOp::TexWhiteNoise:
    case ShaderOp::TexMapping: shader::run_texture_op(ins, data, g, r); break;
  }
}

void run_shader(const ShaderProgram& program, ShaderGlobals& g, Vec3* r) {
  std::memcpy(static_cast<void*>(r), program.registers.data(), program.registers.size() * sizeof(Vec3));
  const float* data = program.data.data();
  for (const ShaderInstruction& ins : program.code) run_instruction(ins, data, g, r);
}

}  // namespace strata
