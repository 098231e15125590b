// Shadow terminator remedies (see scene/shadow_terminator.h).
#include "strata/scene/shadow_terminator.h"

#include <algorithm>
#include <cmath>

#include "strata/math/packed_normal.h"

namespace strata {

float terminator_offset_amount(float cos_shading, float cos_geometric, float cutoff) {
  if (!(cutoff > 0)) return 0.0f;
  if (cos_shading < cutoff) return std::clamp(2.0f - (cos_geometric + cos_shading) / cutoff, 0.0f, 1.0f);
  return std::clamp(1.0f - cos_geometric / cutoff, 0.0f, 1.0f);
}

Vec3 smooth_surface_point(const RenderMesh& mesh, std::uint32_t primitive, float u, float v) {
  const auto& tri = mesh.triangles[primitive];
  const std::uint32_t* codes = &mesh.corner_normals[3 * std::size_t(primitive)];
  const float b[3] = {1.0f - u - v, u, v};
  const Vec3 p = mesh.positions[tri[0]] * b[0] + mesh.positions[tri[1]] * b[1] + mesh.positions[tri[2]] * b[2];
  // Project p onto each vertex's tangent plane where it lies below it, then blend the
  // three projections with the barycentrics (Hanika's listing, in object space).
  Vec3 offset(0.0f);
  for (int k = 0; k < 3; ++k) {
    const Vec3 n = unpack_unit_vector(codes[k]);
    const float below = std::min(0.0f, dot(p - mesh.positions[tri[k]], n));
    offset -= n * (below * b[k]);
  }
  return p + offset;
}

float terminator_shading_factor(float cos_ni, float frequency) {
  if (!(frequency > 1.0f) || !(cos_ni > 0)) return 1.0f;
  cos_ni = std::min(cos_ni, 1.0f);
  return std::max(std::cos(std::acos(cos_ni) * frequency), 0.0f) / cos_ni;
}

}  // namespace strata
