// Math, Vector Math, Map Range, Clamp, Separate/Combine XYZ: what their instructions
// compute, with Cycles' safe operations (kernel/svm/math_util.h) so that no input
// makes a NaN where Cycles' does not, and NaN where Cycles' does.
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

/// Cycles' min, max and clamp: comparisons, so a NaN gives the other operand (as its
/// SSE min/max do), unlike fmin/fmax.
inline float min_cmp(float a, float b) { return a < b ? a : b; }
inline float max_cmp(float a, float b) { return a > b ? a : b; }
inline float clamp_cmp(float a, float lo, float hi) { return min_cmp(max_cmp(a, lo), hi); }
inline Vec3 min_cmp(const Vec3& a, const Vec3& b) {
  return {min_cmp(a.x, b.x), min_cmp(a.y, b.y), min_cmp(a.z, b.z)};
}
inline Vec3 max_cmp(const Vec3& a, const Vec3& b) {
  return {max_cmp(a.x, b.x), max_cmp(a.y, b.y), max_cmp(a.z, b.z)};
}

/// Blender's Vector Math operations, in the order of VectorMathOperation's names (math_nodes.cpp).
enum class VectorMathOperation : std::uint8_t {
  Add, Subtract, Multiply, Divide, MultiplyAdd, CrossProduct, Project, Reflect, Refract, Faceforward,
  DotProduct, Distance, Length, Scale, Normalize, Absolute, Minimum, Maximum, Floor, Ceil, Fraction, Modulo,
  Wrap, Snap, Sine, Cosine, Tangent
};

/// A Vector Math result: the operations give a value or a vector, the other output is 0.
struct VectorMathResult {
  float value = 0.0f;
  Vec3 vector{0.0f};
};

inline Vec3 per_component(const Vec3& a, float (*op)(float)) { return {op(a.x), op(a.y), op(a.z)}; }
inline Vec3 safe_divide(const Vec3& a, const Vec3& b) {
  return {safe_divide(a.x, b.x), safe_divide(a.y, b.y), safe_divide(a.z, b.z)};
}
/// Cycles' normalize: no guard, a zero vector gives NaN.
inline Vec3 unguarded_normalize(const Vec3& a) { return a / std::sqrt(dot(a, a)); }
inline Vec3 safe_normalize(const Vec3& a) {
  const float t = std::sqrt(dot(a, a));
  return t != 0.0f ? a * (1.0f / t) : a;
}
inline Vec3 project(const Vec3& v, const Vec3& onto) {
  const float len_squared = dot(onto, onto);
  return len_squared != 0.0f ? onto * (dot(v, onto) / len_squared) : Vec3(0.0f);
}
inline Vec3 reflect(const Vec3& incident, const Vec3& normal) {
  const Vec3 n = unguarded_normalize(normal);
  return incident - n * (2.0f * dot(incident, n));
}
inline Vec3 refract(const Vec3& incident, const Vec3& normal, float eta) {
  const float d = dot(normal, incident);
  const float k = 1.0f - eta * eta * (1.0f - d * d);
  if (k < 0.0f) return Vec3(0.0f);
  return incident * eta - normal * (eta * d + std::sqrt(k));
}

inline VectorMathResult vector_math_operation(VectorMathOperation op, const Vec3& a, const Vec3& b, const Vec3& c,
                                              float scale) {
  using Op = VectorMathOperation;
  VectorMathResult r;
  Vec3& v = r.vector;
  switch (op) {
    case Op::Add: v = a + b; break;
    case Op::Subtract: v = a - b; break;
    case Op::Multiply: v = a * b; break;
    case Op::Divide: v = safe_divide(a, b); break;
    case Op::MultiplyAdd: v = a * b + c; break;
    case Op::CrossProduct: v = cross(a, b); break;
    case Op::Project: v = project(a, b); break;
    case Op::Reflect: v = reflect(a, b); break;
    case Op::Refract: v = refract(a, unguarded_normalize(b), scale); break;
    case Op::Faceforward: v = dot(c, b) < 0.0f ? a : -a; break;
    case Op::DotProduct: r.value = dot(a, b); break;
    case Op::Distance: r.value = std::sqrt(dot(a - b, a - b)); break;
    case Op::Length: r.value = std::sqrt(dot(a, a)); break;
    case Op::Scale: v = a * scale; break;
    case Op::Normalize: v = safe_normalize(a); break;
    case Op::Absolute: v = per_component(a, std::fabs); break;
    case Op::Minimum: v = min_cmp(a, b); break;
    case Op::Maximum: v = max_cmp(a, b); break;
    case Op::Floor: v = per_component(a, std::floor); break;
    case Op::Ceil: v = per_component(a, std::ceil); break;
    case Op::Fraction: v = a - per_component(a, std::floor); break;
    case Op::Modulo: v = {safe_modulo(a.x, b.x), safe_modulo(a.y, b.y), safe_modulo(a.z, b.z)}; break;
    case Op::Wrap: v = {wrapf(a.x, b.x, c.x), wrapf(a.y, b.y, c.y), wrapf(a.z, b.z, c.z)}; break;
    case Op::Snap: v = per_component(safe_divide(a, b), std::floor) * b; break;
    case Op::Sine: v = per_component(a, std::sin); break;
    case Op::Cosine: v = per_component(a, std::cos); break;
    case Op::Tangent: v = per_component(a, std::tan); break;
  }
  return r;
}

/// Map Range's interpolation types, in the order of Blender's names.
enum class MapRangeType : std::uint8_t { Linear, Stepped, SmoothStep, SmootherStep };

inline float smoothstep(float edge0, float edge1, float x) {
  if (x < edge0) return 0.0f;
  if (x >= edge1) return 1.0f;
  const float t = (x - edge0) / (edge1 - edge0);
  return (3.0f - 2.0f * t) * (t * t);
}
inline float smootherstep(float edge0, float edge1, float x) {
  x = clamp_cmp(safe_divide(x - edge0, edge1 - edge0), 0.0f, 1.0f);
  return x * x * x * (x * (x * 6.0f - 15.0f) + 10.0f);
}
inline float stepped(float factor, float steps) {
  return steps > 0.0f ? std::floor(factor * (steps + 1.0f)) / steps : 0.0f;
}
/// The result clamped to the target range, either way round (Cycles' Clamp node in Range mode).
inline float clamp_range(float x, float a, float b) { return a > b ? clamp_cmp(x, b, a) : clamp_cmp(x, a, b); }

/// Map Range of a float, as Cycles' kernel: an empty source range gives 0; the smooth
/// types of a reversed source range run backwards.
inline float map_range_float(MapRangeType type, float value, float from_min, float from_max, float to_min,
                             float to_max, float steps, bool clamp) {
  if (from_max == from_min) return clamp ? clamp_range(0.0f, to_min, to_max) : 0.0f;
  float factor = value;
  switch (type) {
    case MapRangeType::Linear: factor = (value - from_min) / (from_max - from_min); break;
    case MapRangeType::Stepped: factor = stepped((value - from_min) / (from_max - from_min), steps); break;
    case MapRangeType::SmoothStep:
      factor = from_min > from_max ? 1.0f - smoothstep(from_max, from_min, value) : smoothstep(from_min, from_max, value);
      break;
    case MapRangeType::SmootherStep:
      factor = from_min > from_max ? 1.0f - smootherstep(from_max, from_min, value)
                                   : smootherstep(from_min, from_max, value);
      break;
  }
  const float result = to_min + factor * (to_max - to_min);
  return clamp ? clamp_range(result, to_min, to_max) : result;
}

/// One component of Map Range of a vector: the factor divides safely and the smooth
/// types clamp it (Cycles' vector kernel, which never clamps the smooth types' result).
inline float map_range_component(MapRangeType type, float value, float from_min, float from_max, float to_min,
                                 float to_max, float steps, bool clamp) {
  float factor = safe_divide(value - from_min, from_max - from_min);
  switch (type) {
    case MapRangeType::Linear: break;
    case MapRangeType::Stepped: factor = stepped(factor, steps); break;
    case MapRangeType::SmoothStep:
      factor = clamp_cmp(factor, 0.0f, 1.0f);
      factor = (3.0f - 2.0f * factor) * (factor * factor);
      break;
    case MapRangeType::SmootherStep:
      factor = clamp_cmp(factor, 0.0f, 1.0f);
      factor = factor * factor * factor * (factor * (factor * 6.0f - 15.0f) + 10.0f);
      break;
  }
  const float result = to_min + factor * (to_max - to_min);
  const bool clamps = clamp && (type == MapRangeType::Linear || type == MapRangeType::Stepped);
  return clamps ? clamp_range(result, to_min, to_max) : result;
}

/// Map Range's settings in an instruction: mode is the type, mode2 these bits.
inline constexpr std::uint8_t kMapRangeClamp = 1, kMapRangeVector = 2;

/// Clamp's types, in the order of Blender's names.
enum class ClampType : std::uint8_t { MinMax, Range };

inline void run_map_range(const ShaderInstruction& ins, Vec3* r) {
  const auto& in = ins.in;
  const auto type = MapRangeType(ins.mode);
  const bool clamp = (ins.mode2 & kMapRangeClamp) != 0;
  if ((ins.mode2 & kMapRangeVector) == 0) {
    set(r, ins.out[0], map_range_float(type, f(r, in[0]), f(r, in[1]), f(r, in[2]), f(r, in[3]), f(r, in[4]),
                                       f(r, in[5]), clamp));
    return;
  }
  Vec3 result;
  for (int i = 0; i < 3; ++i)
    result[i] = map_range_component(type, v(r, in[0])[i], v(r, in[1])[i], v(r, in[2])[i], v(r, in[3])[i],
                                    v(r, in[4])[i], v(r, in[5])[i], clamp);
  set(r, ins.out[0], result);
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
    case ShaderOp::VectorMath: {
      const VectorMathResult x =
          vector_math_operation(VectorMathOperation(ins.mode), v(r, in[0]), v(r, in[1]), v(r, in[2]), f(r, in[3]));
      set(r, ins.out[0], x.value);
      set(r, ins.out[1], x.vector);
      break;
    }
    case ShaderOp::MapRange: run_map_range(ins, r); break;
    case ShaderOp::Clamp: {
      const float x = f(r, in[0]), lo = f(r, in[1]), hi = f(r, in[2]);
      set(r, ins.out[0], ClampType(ins.mode) == ClampType::Range ? clamp_range(x, lo, hi) : clamp_cmp(x, lo, hi));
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
