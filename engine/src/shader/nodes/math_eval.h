// Math, Vector Math, Map Range, Clamp, Separate/Combine XYZ: what their instructions
// compute, with Cycles' safe operations (kernel/svm/math_util.h) so that no input
// makes a NaN where Cycles' does not.
#pragma once

#include <cfloat>
#include <cmath>

#include "node_eval.h"

namespace strata::shader {

inline float safe_divide(float a, float b) { return b != 0.0f ? a / b : 0.0f; }
inline float safe_powf(float a, float b) {
  if (a < 0.0f && b != std::floor(b)) return 0.0f;
  return std::pow(a, b);
}
inline float safe_logf(float a, float b) {
  if (a <= 0.0f || b <= 0.0f) return 0.0f;
  return safe_divide(std::log(a), std::log(b));
}
inline float safe_sqrtf(float a) { return std::sqrt(std::max(a, 0.0f)); }
inline float inversesqrtf(float a) { return a > 0.0f ? 1.0f / std::sqrt(a) : 0.0f; }
inline float safe_modulo(float a, float b) { return b != 0.0f ? std::fmod(a, b) : 0.0f; }
inline float safe_asinf(float a) { return std::asin(std::clamp(a, -1.0f, 1.0f)); }
inline float safe_acosf(float a) { return std::acos(std::clamp(a, -1.0f, 1.0f)); }
inline float compatible_signf(float a) { return a == 0.0f ? 0.0f : (a > 0.0f ? 1.0f : -1.0f); }
inline float wrapf(float value, float max, float min) {
  const float range = max - min;
  return range != 0.0f ? value - (range * std::floor((value - min) / range)) : min;
}
inline float fractf(float x) { return x - std::floor(x); }
inline float pingpongf(float a, float b) {
  return b != 0.0f ? std::fabs(fractf((a - b) / (b * 2.0f)) * b * 2.0f - b) : 0.0f;
}
inline float smoothminf(float a, float b, float k) {
  if (k != 0.0f) {
    const float h = std::max(k - std::fabs(a - b), 0.0f) / k;
    return std::min(a, b) - h * h * h * k * (1.0f / 6.0f);
  }
  return std::min(a, b);
}

/// Blender's Math operations, in the order of MathOperation's names (math_nodes.cpp).
enum class MathOperation : std::uint8_t {
  Add, Subtract, Multiply, Divide, MultiplyAdd, Power, Logarithm, Sqrt, InverseSqrt, Absolute, Exponent,
  Minimum, Maximum, LessThan, GreaterThan, Sign, Compare, SmoothMin, SmoothMax, Round, Floor, Ceil, Trunc,
  Fraction, Modulo, Wrap, Snap, PingPong, Sine, Cosine, Tangent, Arcsine, Arccosine, Arctangent, Arctan2,
  Sinh, Cosh, Tanh, Radians, Degrees
};

inline float math_operation(MathOperation op, float a, float b, float c) {
  constexpr float kPi = 3.14159265358979323846f;
  switch (op) {
    case MathOperation::Add: return a + b;
    case MathOperation::Subtract: return a - b;
    case MathOperation::Multiply: return a * b;
    case MathOperation::Divide: return safe_divide(a, b);
    case MathOperation::MultiplyAdd: return a * b + c;
    case MathOperation::Power: return safe_powf(a, b);
    case MathOperation::Logarithm: return safe_logf(a, b);
    case MathOperation::Sqrt: return safe_sqrtf(a);
    case MathOperation::InverseSqrt: return inversesqrtf(a);
    case MathOperation::Absolute: return std::fabs(a);
    case MathOperation::Exponent: return std::exp(a);
    case MathOperation::Minimum: return std::fmin(a, b);
    case MathOperation::Maximum: return std::fmax(a, b);
    case MathOperation::LessThan: return a < b ? 1.0f : 0.0f;
    case MathOperation::GreaterThan: return a > b ? 1.0f : 0.0f;
    case MathOperation::Sign: return compatible_signf(a);
    case MathOperation::Compare: return (a == b || std::fabs(a - b) <= std::fmax(c, FLT_EPSILON)) ? 1.0f : 0.0f;
    case MathOperation::SmoothMin: return smoothminf(a, b, c);
    case MathOperation::SmoothMax: return -smoothminf(-a, -b, c);
    case MathOperation::Round: return std::floor(a + 0.5f);
    case MathOperation::Floor: return std::floor(a);
    case MathOperation::Ceil: return std::ceil(a);
    case MathOperation::Trunc: return a >= 0.0f ? std::floor(a) : std::ceil(a);
    case MathOperation::Fraction: return a - std::floor(a);
    case MathOperation::Modulo: return safe_modulo(a, b);
    case MathOperation::Wrap: return wrapf(a, b, c);
    case MathOperation::Snap: return std::floor(safe_divide(a, b)) * b;
    case MathOperation::PingPong: return pingpongf(a, b);
    case MathOperation::Sine: return std::sin(a);
    case MathOperation::Cosine: return std::cos(a);
    case MathOperation::Tangent: return std::tan(a);
    case MathOperation::Arcsine: return safe_asinf(a);
    case MathOperation::Arccosine: return safe_acosf(a);
    case MathOperation::Arctangent: return std::atan(a);
    case MathOperation::Arctan2: return std::atan2(a, b);
    case MathOperation::Sinh: return std::sinh(a);
    case MathOperation::Cosh: return std::cosh(a);
    case MathOperation::Tanh: return std::tanh(a);
    case MathOperation::Radians: return a * (kPi / 180.0f);
    case MathOperation::Degrees: return a * (180.0f / kPi);
  }
  return 0.0f;
}

inline void run_math_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)data;
  (void)g;
  const auto& in = ins.in;
  switch (ins.op) {
    case ShaderOp::Math: {
      float x = math_operation(MathOperation(ins.mode), f(r, in[0]), f(r, in[1]), f(r, in[2]));
      if (ins.mode2 != 0) x = x > 0.0f ? std::min(x, 1.0f) : 0.0f;  // Clamp: saturate, NaN to 0
      set(r, ins.out[0], x);
      break;
    }
    case ShaderOp::SeparateXyz: {
      const Vec3& a = v(r, in[0]);
      set(r, ins.out[0], a.x);
      set(r, ins.out[1], a.y);
      set(r, ins.out[2], a.z);
      break;
    }
    case ShaderOp::CombineXyz: set(r, ins.out[0], Vec3(f(r, in[0]), f(r, in[1]), f(r, in[2]))); break;
    default: break;
  }
}

}  // namespace strata::shader
