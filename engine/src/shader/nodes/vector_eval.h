// Vector nodes: Mapping, Vector Rotate, Vector Transform, Normal, Normal Map, Bump (and Bump's offsets of the point), Displacement, Vector Displacement: what their instructions compute (see shader/nodes/node_eval.h).
// Each follows Cycles' kernel (svm_mapping, svm_node_vector_rotate, ..., svm_node_set_bump).
#pragma once

#include "bump_offsets.h"
#include "node_eval.h"
#include "rotation.h"
#include "strata/scene/shading.h"

namespace strata::shader {

enum class MappingType : std::uint8_t { Point, Texture, Vector, Normal };
enum class VectorRotateType : std::uint8_t { AxisAngle, X, Y, Z, EulerXyz };
enum class VectorTransformType : std::uint8_t { Point, Vector, Normal };
enum class TransformSpace : std::uint8_t { World, Object, Camera };
enum class NormalMapSpace : std::uint8_t { Tangent, Object, World, BlenderObject, BlenderWorld };
/// The Displacement node's spaces; the Vector Displacement node's are Tangent, Object, World.
enum class DisplacementSpace : std::uint8_t { Object, World };
enum class VectorDisplacementSpace : std::uint8_t { Tangent, Object, World };

namespace vector_ops {

inline Vec3 mapping(MappingType type, const Vec3& v, const Vec3& location, const Vec3& rotation, const Vec3& scale) {
  const Rotation3 r = euler_to_rotation(rotation);
  switch (type) {
    case MappingType::Point: return r.apply(v * scale) + location;
    case MappingType::Texture: return safe_divide(r.apply_transposed(v - location), scale);
    case MappingType::Vector: return r.apply(v * scale);
    case MappingType::Normal: return safe_normalize(r.apply(safe_divide(v, scale)));
  }
  return Vec3(0.0f);
}

inline Vec3 vector_rotate(VectorRotateType type, bool invert, const Vec3& v, const Vec3& center, const Vec3& axis_in,
                          float angle, const Vec3& euler) {
  if (type == VectorRotateType::EulerXyz) {
    const Rotation3 r = euler_to_rotation(euler);
    return (invert ? r.apply_transposed(v - center) : r.apply(v - center)) + center;
  }
  Vec3 axis = axis_in;
  float axis_length = 1;
  if (type == VectorRotateType::X) axis = Vec3(1, 0, 0);
  else if (type == VectorRotateType::Y) axis = Vec3(0, 1, 0);
  else if (type == VectorRotateType::Z) axis = Vec3(0, 0, 1);
  else axis_length = length(axis);
  if (invert) angle = -angle;
  return axis_length != 0.0f ? rotate_around_axis(v - center, axis / axis_length, angle) + center : v;
}

/// `a` through `t` as a point or as a direction.
inline Vec3 through(const Affine& t, const Vec3& a, bool direction) { return direction ? t.vector(a) : t.point(a); }

inline Vec3 vector_transform(VectorTransformType type, TransformSpace from, TransformSpace to, Vec3 v,
                             const ShaderGlobals& g) {
  const bool dir = type != VectorTransformType::Point;
  using S = TransformSpace;
  if (from == S::World) {
    if (to == S::Camera) v = through(g.world_to_camera, v, dir);
    else if (to == S::Object) v = through(g.world_to_object, v, dir);
  } else if (from == S::Camera) {
    if (to == S::World || to == S::Object) v = through(g.camera_to_world, v, dir);
    if (to == S::Object) v = through(g.world_to_object, v, dir);
  } else {
    if (to == S::World || to == S::Camera) v = through(g.object_to_world, v, dir);
    if (to == S::Camera) v = through(g.world_to_camera, v, dir);
  }
  return type == VectorTransformType::Normal ? normalize(v) : v;
}

/// The transpose of `a`'s 3x3 part times `n`, normalized: with world_to_object, Cycles'
/// object_normal_transform; with object_to_world, object_inverse_normal_transform.
inline Vec3 normal_through(const Affine& a, const Vec3& n) {
  const auto& m = a.m;
  return normalize(Vec3(m[0] * n.x + m[4] * n.y + m[8] * n.z, m[1] * n.x + m[5] * n.y + m[9] * n.z,
                        m[2] * n.x + m[6] * n.y + m[10] * n.z));
}

inline bool is_zero(const Vec3& a) { return a.x == 0.0f && a.y == 0.0f && a.z == 0.0f; }

inline Vec3 normal_map(NormalMapSpace space, Vec3 color, float strength, const ShaderGlobals& g) {
  color = (color - Vec3(0.5f)) * 2.0f;
  Vec3 n;
  if (space == NormalMapSpace::Tangent) {
    // Without a tangent (no UV map): the unperturbed normal, as Cycles.
    if (is_zero(g.uv_tangent)) return g.N;
    const Vec3& t = g.uv_tangent;
    const Vec3& normal = g.object_normal;
    const Vec3 b = cross(normal, t) * g.tangent_sign;
    n = normal_through(g.world_to_object, safe_normalize(t * color.x + b * color.y + normal * color.z));
  } else {
    if (space == NormalMapSpace::BlenderObject || space == NormalMapSpace::BlenderWorld) {
      color.y = -color.y;  // Blender's own convention for these spaces
      color.z = -color.z;
    }
    n = space == NormalMapSpace::Object || space == NormalMapSpace::BlenderObject
            ? normal_through(g.world_to_object, color)
            : safe_normalize(color);
  }
  if (g.backfacing) n = -n;
  if (strength != 1.0f) n = safe_normalize(g.N + (n - g.N) * std::max(strength, 0.0f));
  return is_zero(n) ? g.N : n;
}

/// The Displacement node: the normal times (height - midlevel) scale, in object or world space.
inline Vec3 displacement(DisplacementSpace space, float height, float midlevel, float scale, const Vec3& normal,
                         const ShaderGlobals& g) {
  if (space == DisplacementSpace::World) return normal * ((height - midlevel) * scale);
  const Vec3 n = normal_through(g.object_to_world, normal) * ((height - midlevel) * scale);
  return g.object_to_world.vector(n);
}

/// The Vector Displacement node: (vector - midlevel) scale in tangent (x along the UV
/// map's tangent, y along the normal, z along the bitangent), object or world space.
inline Vec3 vector_displacement(VectorDisplacementSpace space, const Vec3& vector, float midlevel, float scale,
                                const ShaderGlobals& g) {
  Vec3 d = (vector - Vec3(midlevel)) * scale;
  if (space == VectorDisplacementSpace::Tangent) {
    const Vec3 normal = normal_through(g.object_to_world, g.N);
    const Vec3& tangent = g.uv_tangent;
    const Vec3 bitangent = normalize(cross(normal, tangent)) * g.tangent_sign;
    d = tangent * d.x + normal * d.y + bitangent * d.z;
  }
  return space == VectorDisplacementSpace::World ? d : g.object_to_world.vector(d);
}

/// Cycles' signf: 1 or -1 (NaN gives 1).
inline float sign_of(float x) { return x < 0.0f ? -1.0f : 1.0f; }

/// Bump's perturbed normal from the heights at the point and at its two offsets.
inline Vec3 bump(float h_c, float h_x, float h_y, float strength, float distance, bool invert, const Vec3& normal_in,
                 const ShaderGlobals& g) {
  Vec3 dx, dy;
  bump_differentials(g, dx, dy);
  const Vec3 rx = cross(dy, normal_in), ry = cross(normal_in, dx);
  const float det = dot(dx, rx);
  const Vec3 surfgrad = rx * (h_x - h_c) + ry * (h_y - h_c);
  const float scale = invert ? -distance : distance;
  strength = std::max(strength, 0.0f);
  Vec3 out = safe_normalize(normal_in * std::fabs(det) - surfgrad * (scale * sign_of(det)));
  out = is_zero(out) ? normal_in : normalize(out * strength + normal_in * (1.0f - strength));
  return ensure_valid_reflection(g.Ng, g.I, out);
}

}  // namespace vector_ops

inline void run_vector_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)data;
  using namespace vector_ops;
  const auto& in = ins.in;
  switch (ins.op) {
    case ShaderOp::Mapping:
      set(r, ins.out[0], mapping(MappingType(ins.mode), v(r, in[0]), v(r, in[1]), v(r, in[2]), v(r, in[3])));
      break;
    case ShaderOp::VectorRotate:
      set(r, ins.out[0], vector_rotate(VectorRotateType(ins.mode), ins.mode2 != 0, v(r, in[0]), v(r, in[1]),
                                       v(r, in[2]), f(r, in[3]), v(r, in[4])));
      break;
    case ShaderOp::VectorTransform:
      set(r, ins.out[0], vector_transform(VectorTransformType(ins.mode), TransformSpace(ins.mode2 / 3),
                                          TransformSpace(ins.mode2 % 3), v(r, in[0]), g));
      break;
    case ShaderOp::Normal: {
      const Vec3 direction = normalize(v(r, in[1]));
      set(r, ins.out[0], direction);
      set(r, ins.out[1], dot(direction, normalize(v(r, in[0]))));
      break;
    }
    case ShaderOp::NormalMap:
      set(r, ins.out[0], normal_map(NormalMapSpace(ins.mode), v(r, in[0]), f(r, in[1]), g));
      break;
    case ShaderOp::Bump: {
      const Vec3 normal = in[5] != kNoReg ? v(r, in[5]) : g.N;
      // mode2 1: the heights are a material's Displacement vectors, taken along the
      // shading normal (Cycles' dot with Geometry's Normal).
      const auto height = [&](ShaderReg reg) { return ins.mode2 != 0 ? dot(v(r, reg), g.N) : f(r, reg); };
      set(r, ins.out[0], bump(height(in[0]), height(in[1]), height(in[2]), f(r, in[3]), f(r, in[4]), ins.mode != 0,
                              normal, g));
      break;
    }
    case ShaderOp::Displacement:
      set(r, ins.out[0], displacement(DisplacementSpace(ins.mode), f(r, in[0]), f(r, in[1]), f(r, in[2]),
                                      in[3] != kNoReg ? v(r, in[3]) : g.N, g));
      break;
    case ShaderOp::VectorDisplacement:
      set(r, ins.out[0],
          vector_displacement(VectorDisplacementSpace(ins.mode), v(r, in[0]), f(r, in[1]), f(r, in[2]), g));
      break;
    case ShaderOp::SetNormal:
      g.N = v(r, in[0]);
      set(r, ins.out[0], 0.0f);
      break;
    case ShaderOp::BumpEnter:
      // The state the offset changes, kept in the output registers for BumpLeave.
      set(r, ins.out[0], g.P);
      set(r, ins.out[1], g.object_position);
      set(r, ins.out[2], g.uv);
      set(r, ins.out[3], g.generated);
      set(r, ins.out[4], Vec3(g.bary_u, g.bary_v, 0));
      if (g.bump_depth++ == 0) {
        g.bump_offset = ins.mode;
        g.unmoved_P = g.P;
        g.unmoved_generated = g.generated;
      }
      move_to_bump_offset(g, ins.mode);
      break;
    case ShaderOp::BumpLeave:
      g.P = v(r, in[0]);
      g.object_position = v(r, in[1]);
      g.uv = v(r, in[2]);
      g.generated = v(r, in[3]);
      g.bary_u = r[in[4]].x;
      g.bary_v = r[in[4]].y;
      --g.bump_depth;
      set(r, ins.out[0], 0.0f);
      break;
    default: break;
  }
}

}  // namespace strata::shader
