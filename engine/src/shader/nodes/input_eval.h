// Input nodes: Texture Coordinate, Geometry, Object Info, Layer Weight, Fresnel, Light Path, Camera Data, UV Map, Tangent, Attribute, Vertex Color, Wireframe: what their instructions compute (see shader/nodes/node_eval.h).
// Each follows Cycles' kernel (svm_node_tex_coord, svm_node_geometry, svm_node_fresnel, ...).
#pragma once

#include <algorithm>
#include <cmath>

#include "bump_offsets.h"
#include "node_eval.h"

namespace strata::shader {

/// Texture Coordinate's outputs, in TexCoordOutput's order (input_nodes.cpp).
enum class TexCoordOutput : std::uint8_t { Generated, Normal, UV, Object, Camera, Window, Reflection, ObjectFrom };
/// Geometry's outputs.
enum class GeometryOutput : std::uint8_t {
  Position, Normal, Tangent, TrueNormal, Incoming, Parametric, Backfacing, Pointiness, RandomPerIsland
};
enum class ObjectInfoOutput : std::uint8_t { Location, Color, Alpha, ObjectIndex, MaterialIndex, Random };
enum class LayerWeightOutput : std::uint8_t { Fresnel, Facing };
/// Light Path's outputs, in Blender's order.
enum class LightPathOutput : std::uint8_t {
  IsCamera, IsShadow, IsDiffuse, IsGlossy, IsSingular, IsReflection, IsTransmission, RayLength, RayDepth,
  DiffuseDepth, GlossyDepth, TransparentDepth, TransmissionDepth
};
enum class CameraDataOutput : std::uint8_t { ViewVector, ViewZDepth, ViewDistance };
enum class TangentAxis : std::uint8_t { X, Y, Z };
/// Tangent node's direction types (mode2 of the Tangent op).
enum class TangentType : std::uint8_t { Radial, UvMap };

namespace input_ops {

using vector_ops::make_orthonormals;

/// The transpose of `a`'s 3x3 part times `n`, normalized: with object_to_world, Cycles'
/// object_inverse_normal_transform; with world_to_object, object_normal_transform.
inline Vec3 transposed_normal(const Affine& a, const Vec3& n) {
  const auto& m = a.m;
  return normalize(Vec3(m[0] * n.x + m[4] * n.y + m[8] * n.z, m[1] * n.x + m[5] * n.y + m[9] * n.z,
                        m[2] * n.x + m[6] * n.y + m[10] * n.z));
}

/// Cycles' transform_perspective: the 4x4 `t` (row-major) applied to the point `p`, divided by w.
inline Vec3 perspective(const std::array<float, 16>& t, const Vec3& p) {
  const Vec3 c(t[0] * p.x + t[1] * p.y + t[2] * p.z + t[3], t[4] * p.x + t[5] * p.y + t[6] * p.z + t[7],
               t[8] * p.x + t[9] * p.y + t[10] * p.z + t[11]);
  const float w = t[12] * p.x + t[13] * p.y + t[14] * p.z + t[15];
  return w != 0.0f ? c / w : Vec3(0.0f);
}

/// An affine 3x4 (row-major) kept in the program's data.
inline Vec3 data_point(const float* m, const Vec3& p) {
  return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
          m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
}

inline Vec3 tex_coord(TexCoordOutput output, const ShaderGlobals& g, const float* from) {
  switch (output) {
    case TexCoordOutput::Generated: return g.generated;
    case TexCoordOutput::Normal: return transposed_normal(g.object_to_world, g.N);
    case TexCoordOutput::UV: return g.uv;
    case TexCoordOutput::Object: return g.world_to_object.point(g.P);
    case TexCoordOutput::Camera: return g.world_to_camera.point(g.P);
    case TexCoordOutput::Window: {
      Vec3 ndc = perspective(g.world_to_ndc, g.P);
      ndc.z = 0;
      return ndc;
    }
    case TexCoordOutput::Reflection: return g.N * (2.0f * dot(g.N, g.I)) - g.I;
    case TexCoordOutput::ObjectFrom: return data_point(from, g.P);
  }
  return Vec3(0.0f);
}

/// The point and its generated coordinates as they are without Bump's offsets (which
/// Cycles' Camera Data and Tangent nodes do not see).
inline const Vec3& unmoved_P(const ShaderGlobals& g) { return g.bump_depth > 0 ? g.unmoved_P : g.P; }
inline const Vec3& unmoved_generated(const ShaderGlobals& g) {
  return g.bump_depth > 0 ? g.unmoved_generated : g.generated;
}

/// A tangent around the axis through the centre of the texture space (Cycles' radial
/// tangent), made perpendicular to N.
inline Vec3 radial_tangent(TangentAxis axis, const Vec3& c, const ShaderGlobals& g) {
  Vec3 t;
  if (axis == TangentAxis::X) t = Vec3(0.0f, -(c.z - 0.5f), (c.y - 0.5f));
  else if (axis == TangentAxis::Y) t = Vec3(-(c.z - 0.5f), 0.0f, (c.x - 0.5f));
  else t = Vec3(-(c.y - 0.5f), (c.x - 0.5f), 0.0f);
  t = transposed_normal(g.world_to_object, t);
  return cross(g.N, normalize(cross(t, g.N)));
}

inline Vec3 geometry(GeometryOutput output, const ShaderGlobals& g) {
  switch (output) {
    case GeometryOutput::Position: return g.P;
    case GeometryOutput::Normal: return g.N;
    case GeometryOutput::Tangent: return radial_tangent(TangentAxis::Z, unmoved_generated(g), g);
    case GeometryOutput::TrueNormal: return g.Ng;
    case GeometryOutput::Incoming: return g.I;
    case GeometryOutput::Parametric: return {1.0f - g.bary_u - g.bary_v, g.bary_u, 0.0f};
    case GeometryOutput::Backfacing: return Vec3(g.backfacing ? 1.0f : 0.0f, 0, 0);
    case GeometryOutput::Pointiness: return Vec3(0.5f, 0, 0);  // no pointiness attribute: flat
    case GeometryOutput::RandomPerIsland: return Vec3(g.random_per_island, 0, 0);
  }
  return Vec3(0.0f);
}

inline Vec3 object_info(ObjectInfoOutput output, const ShaderGlobals& g) {
  switch (output) {
    case ObjectInfoOutput::Location: return g.object_location;
    case ObjectInfoOutput::Color: return g.object_color;
    case ObjectInfoOutput::Alpha: return Vec3(g.object_alpha, 0, 0);
    case ObjectInfoOutput::ObjectIndex: return Vec3(g.object_index, 0, 0);
    case ObjectInfoOutput::MaterialIndex: return Vec3(g.material_index, 0, 0);
    case ObjectInfoOutput::Random: return Vec3(g.object_random, 0, 0);
  }
  return Vec3(0.0f);
}

/// Cycles' fresnel_dielectric_cos: unpolarised Fresnel reflectance at cos `cosi`.
inline float fresnel_dielectric_cos(float cosi, float eta) {
  const float c = std::fabs(cosi);
  float g = eta * eta - 1 + c * c;
  if (g > 0) {
    g = std::sqrt(g);
    const float a = (g - c) / (g + c);
    const float b = (c * (g + c) - 1) / (c * (g - c) + 1);
    return 0.5f * a * a * (1 + b * b);
  }
  return 1.0f;  // total internal reflection
}

inline float fresnel(float ior, const Vec3& n, const ShaderGlobals& g) {
  float eta = std::fmax(ior, 1e-5f);
  eta = g.backfacing ? 1.0f / eta : eta;
  return fresnel_dielectric_cos(dot(g.I, n), eta);
}

inline float layer_weight(LayerWeightOutput output, float blend, const Vec3& n, const ShaderGlobals& g) {
  if (output == LayerWeightOutput::Fresnel) {
    float eta = std::fmax(1.0f - blend, 1e-5f);
    eta = g.backfacing ? eta : 1.0f / eta;
    return fresnel_dielectric_cos(dot(g.I, n), eta);
  }
  float f = std::fabs(dot(g.I, n));
  if (blend != 0.5f) {
    blend = std::clamp(blend, 0.0f, 1.0f - 1e-5f);
    blend = blend < 0.5f ? 2.0f * blend : 0.5f / (1.0f - blend);
    f = std::pow(f, blend);
  }
  return 1.0f - f;
}

inline float light_path(LightPathOutput output, const ShaderGlobals& g) {
  const auto flag = [&](std::uint32_t bit) { return (g.path_flags & bit) != 0 ? 1.0f : 0.0f; };
  switch (output) {
    case LightPathOutput::IsCamera: return flag(kPathCamera);
    case LightPathOutput::IsShadow: return flag(kPathShadow);
    case LightPathOutput::IsDiffuse: return flag(kPathDiffuse);
    case LightPathOutput::IsGlossy: return flag(kPathGlossy);
    case LightPathOutput::IsSingular: return flag(kPathSingular);
    case LightPathOutput::IsReflection: return flag(kPathReflect);
    case LightPathOutput::IsTransmission: return flag(kPathTransmit);
    case LightPathOutput::RayLength: return g.ray_length;
    // Shadow rays and light emission are one bounce further along, as Cycles counts.
    case LightPathOutput::RayDepth: return g.ray_depth + ((g.path_flags & (kPathShadow | kPathEmission)) ? 1.0f : 0.0f);
    case LightPathOutput::DiffuseDepth: return g.diffuse_depth;
    case LightPathOutput::GlossyDepth: return g.glossy_depth;
    case LightPathOutput::TransparentDepth: return g.transparent_depth;
    case LightPathOutput::TransmissionDepth: return g.transmission_depth;
  }
  return 0.0f;
}

inline Vec3 camera_data(CameraDataOutput output, const ShaderGlobals& g) {
  const Vec3 v = g.world_to_camera.point(unmoved_P(g));
  switch (output) {
    case CameraDataOutput::ViewVector: return normalize(v);
    case CameraDataOutput::ViewZDepth: return Vec3(v.z, 0, 0);
    case CameraDataOutput::ViewDistance: return Vec3(length(v), 0, 0);
  }
  return Vec3(0.0f);
}

inline Vec3 tangent(TangentType type, TangentAxis axis, const ShaderGlobals& g) {
  if (type == TangentType::UvMap) {
    if (g.uv_tangent.x == 0.0f && g.uv_tangent.y == 0.0f && g.uv_tangent.z == 0.0f) return Vec3(0.0f);
    const Vec3 t = transposed_normal(g.world_to_object, g.uv_tangent);
    return cross(g.N, normalize(cross(t, g.N)));
  }
  return radial_tangent(axis, unmoved_generated(g), g);
}

/// Cycles' wireframe: 1 within half of `size` (world units, or pixels with
/// `pixel_size`) of one of the triangle's edges, else 0.
inline float wireframe_at(const Vec3& p, float size, bool pixel_size, const Vec3& dx, const Vec3& dy,
                          const ShaderGlobals& g) {
  float width = 1.0f;
  if (pixel_size) {
    // The differentials projected to the plane facing the viewer: a pixel's size here.
    const float wx = length(dx - g.I * dot(dx, g.I)), wy = length(dy - g.I * dot(dy, g.I));
    width = (wx + wy) * 0.5f;
  }
  width *= 0.5f * size;  // half: the neighbouring face draws the other half
  width *= width;
  for (int i = 0; i < 3; ++i) {
    const int i2 = i ? i - 1 : 2;
    const Vec3 dir = p - g.triangle[std::size_t(i)];
    const Vec3 edge = g.triangle[std::size_t(i)] - g.triangle[std::size_t(i2)];
    const Vec3 c = cross(edge, dir);
    if (dot(c, c) < dot(edge, edge) * width) return 1.0f;
  }
  return 0.0f;
}

/// In Bump's offsets Cycles evaluates Wireframe at the unmoved point, plus its own
/// difference towards the offset's opposite.
inline float wireframe(float size, bool pixel_size, const ShaderGlobals& g) {
  Vec3 dx, dy;
  make_orthonormals(g.Ng, dx, dy);
  dx *= g.dP;
  dy *= g.dP;
  const Vec3& p = unmoved_P(g);
  float f = wireframe_at(p, size, pixel_size, dx, dy, g);
  if (g.bump_depth > 0) {
    const Vec3& d = g.bump_offset == 0 ? dx : dy;
    f += (f - wireframe_at(p - d, size, pixel_size, dx, dy, g)) / length(d);
  }
  return f;
}

}  // namespace input_ops

inline void run_input_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  using namespace input_ops;
  const auto& in = ins.in;
  // An input node's Normal input: the shading normal where it is not linked.
  const auto normal_in = [&](ShaderReg reg) { return reg != kNoReg ? v(r, reg) : g.N; };
  switch (ins.op) {
    case ShaderOp::TexCoord: set(r, ins.out[0], tex_coord(TexCoordOutput(ins.mode), g, data + ins.data)); break;
    case ShaderOp::Geometry: set(r, ins.out[0], geometry(GeometryOutput(ins.mode), g)); break;
    case ShaderOp::ObjectInfo: set(r, ins.out[0], object_info(ObjectInfoOutput(ins.mode), g)); break;
    case ShaderOp::Fresnel: set(r, ins.out[0], fresnel(f(r, in[0]), normal_in(in[1]), g)); break;
    case ShaderOp::LayerWeight:
      set(r, ins.out[0], layer_weight(LayerWeightOutput(ins.mode), f(r, in[0]), normal_in(in[1]), g));
      break;
    case ShaderOp::LightPath: set(r, ins.out[0], light_path(LightPathOutput(ins.mode), g)); break;
    case ShaderOp::CameraData: set(r, ins.out[0], camera_data(CameraDataOutput(ins.mode), g)); break;
    case ShaderOp::UVMap: set(r, ins.out[0], g.uv); break;
    case ShaderOp::Tangent: set(r, ins.out[0], tangent(TangentType(ins.mode2), TangentAxis(ins.mode), g)); break;
    case ShaderOp::Wireframe: set(r, ins.out[0], wireframe(f(r, in[0]), ins.mode != 0, g)); break;
    default: break;
  }
}

}  // namespace strata::shader
