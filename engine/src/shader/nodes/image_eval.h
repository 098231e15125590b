// The Image Texture node: what its instruction computes (see shader/nodes/node_eval.h).
#pragma once

#include <cmath>

#include "node_eval.h"
#include "strata/math/vec.h"

namespace strata::shader {

enum class ImageProjection : std::uint8_t { Flat, Sphere, Tube };

/// Cycles' map_to_sphere and map_to_tube of a point remapped from [0, 1] to [-1, 1].
inline Vec3 projected(ImageProjection p, const Vec3& co) {
  constexpr float kPi = 3.14159265358979323846f;
  if (p == ImageProjection::Flat) return co;
  const Vec3 c = (co - Vec3(0.5f)) * 2.0f;
  if (p == ImageProjection::Tube) {
    const float len = std::sqrt(c.x * c.x + c.y * c.y);
    if (!(len > 0.0f)) return Vec3(0.0f);
    return {(1.0f - std::atan2(c.x / len, c.y / len) / kPi) * 0.5f, (c.z + 1.0f) * 0.5f, 0.0f};
  }
  const float l = dot(c, c);
  if (!(l > 0.0f)) return Vec3(0.0f);
  const float u = c.x == 0.0f && c.y == 0.0f ? 0.0f : 0.5f - std::atan2(c.x, c.y) * (0.5f / kPi);
  return {u, 1.0f - std::acos(std::clamp(c.z / std::sqrt(l), -1.0f, 1.0f)) * (1.0f / kPi), 0.0f};
}

/// in[0]: the coordinates; data: the texture index. mode: the projection; mode2 1:
/// the colour premultiplied by alpha (Cycles' associated alpha); out: colour, alpha.
inline void run_image_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  if (ins.op != ShaderOp::TexImage) return;
  const auto texture = static_cast<std::uint32_t>(data[ins.data]);
  const bool at_uv = data[ins.data + 1] != 0.0f;  // the mesh's own UVs: filtered over the pixel
  const Vec3 co = projected(ImageProjection(ins.mode), v(r, ins.in[0]));
  const TextureSample s = g.textures != nullptr
                              ? g.textures->lookup(texture, co.x, co.y, at_uv ? g.uv_footprint : UvFootprint{})
                              : TextureSample{Rgb(1.0f, 0.0f, 1.0f), 1.0f, false};
  set(r, ins.out[0], ins.mode2 != 0 ? s.associated() : s.color);
  set(r, ins.out[1], s.alpha);
}

}  // namespace strata::shader
