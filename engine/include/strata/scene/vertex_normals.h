// Smooth corner normals from a mesh's polygons, as Blender computes its vertex
// normals (mesh_calc_normals_poly_and_vertex: each polygon's Newell normal weighted by
// the angle of its corner, summed per vertex and normalized; the vertex's position
// where the sum is zero), in one fixed order. Blender sums them from many threads with
// atomic adds, so its own vertex normals change in the last bits from one load of a
// file to the next, and a few packed normals with them: the same frame rendered twice
// differed in 84 pixels of the caustic scene.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "strata/math/vec.h"

namespace strata {

/// `polygon_corners`: each polygon's vertex indices, polygon after polygon;
/// `polygon_starts`: each polygon's first corner (increasing; the last polygon ends at
/// the end of polygon_corners). Throws Error (naming `mesh`) on an index out of range
/// or starts out of order.
std::vector<Vec3> vertex_normals(const std::string& mesh, std::span<const float> positions,
                                 std::span<const std::uint32_t> polygon_corners,
                                 std::span<const std::uint32_t> polygon_starts);

/// 9 floats per triangle: the vertex normals of the triangle's corners, or its face
/// normal three times where smooth[t] is 0 (`smooth` empty: every triangle is smooth).
std::vector<float> smooth_corner_normals(std::span<const float> positions, std::span<const std::uint32_t> triangles,
                                         const std::vector<Vec3>& normals, std::span<const std::uint32_t> smooth);

}  // namespace strata
