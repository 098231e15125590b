// Smooth vertex normals from polygons (see scene/vertex_normals.h).
#include "strata/scene/vertex_normals.h"

#include <algorithm>
#include <cmath>

#include "strata/core/error.h"
#include "strata/math/triangle.h"

namespace strata {

namespace {

/// Vertex i of a flat array of 3 floats per vertex.
Vec3 vertex_at(std::span<const float> positions, std::uint32_t i) {
  const float* p = &positions[3 * std::size_t(i)];
  return {p[0], p[1], p[2]};
}

}  // namespace

std::vector<Vec3> vertex_normals(const std::string& mesh, std::span<const float> positions,
                                 std::span<const std::uint32_t> polygon_corners,
                                 std::span<const std::uint32_t> polygon_starts) {
  const std::size_t nv = positions.size() / 3, nc = polygon_corners.size();
  for (std::size_t c = 0; c < nc; ++c)
    if (polygon_corners[c] >= nv)
      throw Error("mesh '" + mesh + "': polygon corner " + std::to_string(c) + " names vertex " +
                  std::to_string(polygon_corners[c]) + " of " + std::to_string(nv));
  std::vector<Vec3> sum(nv, Vec3(0.0f));  // summed in float, as Blender does
  std::vector<Vec3> ring;  // the polygon's vertices
  for (std::size_t p = 0; p < polygon_starts.size(); ++p) {
    const std::size_t begin = polygon_starts[p], end = p + 1 < polygon_starts.size() ? polygon_starts[p + 1] : nc;
    if (begin > end || end > nc)
      throw Error("mesh '" + mesh + "': polygon " + std::to_string(p) + " starts at corner " + std::to_string(begin) +
                  ", after its end " + std::to_string(end));
    const std::size_t n = end - begin;
    if (n < 3) continue;  // no area, no normal (Blender's polygons have at least 3 corners)
    ring.clear();
    for (std::size_t k = begin; k < end; ++k) ring.push_back(vertex_at(positions, polygon_corners[k]));
    Vec3 face(0.0f);  // Newell's method, in float as Blender's
    for (std::size_t k = 0, prev = n - 1; k < n; prev = k++) {
      const Vec3 &a = ring[prev], &b = ring[k];
      face += Vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    const float len = length(face);
    face = len > 0 ? face / len : Vec3(0.0f, 0.0f, 1.0f);  // Blender's fallback
    // Each corner's angle between its edges' directions (a zero-length edge has none:
    // Blender's normalize gives 0 there, and acos(0) = pi / 2).
    const auto direction = [](const Vec3& v) {
      const float l = length(v);
      return l > 0 ? v / l : Vec3(0.0f);
    };
    Vec3 from_prev = direction(ring[n - 1] - ring[n - 2]);
    for (std::size_t k = 0, here = n - 1; k < n; here = k++) {
      const Vec3 to_next = direction(ring[k] - ring[here]);
      const float angle = std::acos(std::clamp(-dot(from_prev, to_next), -1.0f, 1.0f));
      sum[polygon_corners[begin + here]] += face * angle;
      from_prev = to_next;
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const float len = length(sum[v]);
    const Vec3 p = vertex_at(positions, std::uint32_t(v));
    const float lp = length(p);
    sum[v] = len > 0 ? sum[v] / len : lp > 0 ? p / lp : Vec3(0.0f);
  }
  return sum;
}

std::vector<float> smooth_corner_normals(std::span<const float> positions, std::span<const std::uint32_t> triangles,
                                         const std::vector<Vec3>& normals, std::span<const std::uint32_t> smooth) {
  const std::size_t nt = triangles.size() / 3;
  std::vector<float> out(9 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* tri = &triangles[3 * t];
    const bool is_smooth = smooth.empty() || smooth[t] != 0;
    const Vec3 face = is_smooth ? Vec3(0.0f)
                                : triangle_normal(vertex_at(positions, tri[1]) - vertex_at(positions, tri[0]),
                                                 vertex_at(positions, tri[2]) - vertex_at(positions, tri[0]));
    for (int k = 0; k < 3; ++k) {
      const Vec3 n = is_smooth ? normals[tri[k]] : face;
      out[9 * t + 3 * k] = n.x;
      out[9 * t + 3 * k + 1] = n.y;
      out[9 * t + 3 * k + 2] = n.z;
    }
  }
  return out;
}

}  // namespace strata
