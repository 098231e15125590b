// Input nodes: Texture Coordinate, Geometry, Object Info, Layer Weight, Fresnel, Light Path, Camera Data, UV Map, Tangent, Attribute, Vertex Color, Wireframe: what their instructions compute (see shader/nodes/node_eval.h).
#pragma once

#include "node_eval.h"

namespace strata::shader {

/// Texture Coordinate's outputs, in TexCoordOutput's order (input_nodes.cpp).
enum class TexCoordOutput : std::uint8_t { Generated, Normal, UV, Object, Camera, Window, Reflection };

/// The transpose of `a`'s 3x3 part times `n`: Cycles' object_inverse_normal_transform.
inline Vec3 transposed_times(const Affine& a, const Vec3& n) {
  const auto& m = a.m;
  return {m[0] * n.x + m[4] * n.y + m[8] * n.z, m[1] * n.x + m[5] * n.y + m[9] * n.z,
          m[2] * n.x + m[6] * n.y + m[10] * n.z};
}

inline Vec3 tex_coord(TexCoordOutput output, const ShaderGlobals& g) {
  switch (output) {
    case TexCoordOutput::Generated: return g.generated;
    case TexCoordOutput::Normal: return transposed_times(g.object_to_world, g.N);
    case TexCoordOutput::UV: return g.uv;
    case TexCoordOutput::Object: return g.world_to_object.point(g.P);
    case TexCoordOutput::Camera: return g.world_to_camera.point(g.P);
    case TexCoordOutput::Window: return Vec3(0.0f);
    case TexCoordOutput::Reflection: return g.N * (2.0f * dot(g.N, g.I)) - g.I;
  }
  return Vec3(0.0f);
}

inline void run_input_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)data;
  switch (ins.op) {
    case ShaderOp::TexCoord: set(r, ins.out[0], tex_coord(TexCoordOutput(ins.mode), g)); break;
    default: break;
  }
}

}  // namespace strata::shader
