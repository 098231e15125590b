// From a mesh description to the render-time mesh (see scene/render_mesh.h). Every
// check names the mesh, so a user can find it.
#include "strata/scene/render_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "strata/core/error.h"
#include "strata/math/packed_normal.h"
#include "strata/math/triangle.h"

namespace strata {

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// An array of per-triangle data must hold `per_triangle` values for each triangle,
/// or none.
void check_per_triangle(const std::string& what, const char* name, std::size_t size, std::size_t triangles,
                        std::size_t per_triangle, const std::string& unit) {
  if (size == 0 || size == per_triangle * triangles) return;
  throw Error(what + ": " + name + " hold " + std::to_string(size) + " " + (per_triangle == 1 ? "entries" : "floats") +
              ", expected " + std::to_string(per_triangle * triangles) + " (" + unit + ")");
}

void check_array_sizes(const MeshDesc& d, const std::string& what) {
  if (d.positions.size() % 3 != 0)
    throw Error(what + ": positions hold " + std::to_string(d.positions.size()) + " floats, not a multiple of 3");
  if (d.triangles.size() % 3 != 0)
    throw Error(what + ": triangles hold " + std::to_string(d.triangles.size()) + " indices, not a multiple of 3");
  const std::size_t nt = d.triangles.size() / 3;
  if (d.positions.size() / 3 >= std::size_t(UINT32_MAX)) throw Error(what + ": too many vertices");
  check_per_triangle(what, "corner normals", d.corner_normals.size(), nt, 9, "9 per triangle");
  check_per_triangle(what, "corner UVs", d.corner_uvs.size(), nt, 6, "6 per triangle");
  check_per_triangle(what, "corner tangents", d.corner_tangents.size(), nt, 12,
                     "12 per triangle: 3 corners x tangent and sign");
  check_per_triangle(what, "material slots", d.material_slots.size(), nt, 1, "1 per triangle");
}

struct Bounds {
  Vec3d lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
};

Vec3 position(const MeshDesc& d, std::size_t i) {
  return {d.positions[3 * i], d.positions[3 * i + 1], d.positions[3 * i + 2]};
}

Bounds finite_bounds(const MeshDesc& d, const std::string& what) {
  Bounds b;
  for (std::size_t i = 0; i < d.positions.size() / 3; ++i) {
    const Vec3 p = position(d, i);
    if (!is_finite(p)) throw Error(what + ": vertex " + std::to_string(i) + " has a non-finite position");
    b.lo = min(b.lo, Vec3d(p));
    b.hi = max(b.hi, Vec3d(p));
  }
  return b;
}

/// Stores the mesh around its own centre (in double, then float): small coordinates
/// make Embree's robust test watertight at vertices too, far from the origin.
void store_positions(const MeshDesc& d, const Bounds& b, RenderMesh& m) {
  const std::size_t nv = d.positions.size() / 3;
  m.positions.resize(nv + 1);
  m.centre = nv ? (b.lo + b.hi) * 0.5 : Vec3d(0.0);
  for (std::size_t i = 0; i < nv; ++i)
    m.positions[i] = Vec3(Vec3d(d.positions[3 * i], d.positions[3 * i + 1], d.positions[3 * i + 2]) - m.centre);
}

void store_triangles(const MeshDesc& d, const std::string& what, RenderMesh& m) {
  const std::size_t nv = d.positions.size() / 3, nt = d.triangles.size() / 3;
  m.triangles.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = d.triangles[3 * t + k];
      if (v >= nv)
        throw Error(what + ": triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) +
                    " but the mesh has " + std::to_string(nv) + " vertices");
      m.triangles[t][k] = v;
    }
  }
}

/// Blender's texture space, or its automatic one (the bounding box) when not given;
/// Cycles' generated coordinates are (co - location) / (2 size) + 0.5, 0 on an axis of size 0.
void store_generated(const MeshDesc& d, const Bounds& b, RenderMesh& m) {
  Vec3d location = m.centre, size = (b.hi - b.lo) * 0.5;
  if (d.has_texture_space) {
    location = Vec3d(d.texture_space_location[0], d.texture_space_location[1], d.texture_space_location[2]);
    size = Vec3d(d.texture_space_size[0], d.texture_space_size[1], d.texture_space_size[2]);
  } else {
    for (int k = 0; k < 3; ++k) size[k] = size[k] == 0 ? 1.0 : std::max(size[k], 1e-5);
  }
  m.has_generated = true;
  m.generated_offset = Vec3(m.centre - location);
  for (int k = 0; k < 3; ++k) m.generated_scale[k] = size[k] != 0 && std::isfinite(size[k]) ? float(0.5 / size[k]) : 0.0f;
  if (!is_finite(m.generated_offset)) m.generated_offset = Vec3(0.0f);
}

void store_uvs(const MeshDesc& d, RenderMesh& m) {
  m.corner_uvs = d.corner_uvs;
  for (float& v : m.corner_uvs)
    if (!std::isfinite(v)) v = 0;
}

void store_tangents(const MeshDesc& d, const std::string& what, RenderMesh& m, std::vector<std::string>& warnings) {
  if (d.corner_tangents.empty() || d.corner_uvs.empty()) {
    warnings.push_back(what + ": a tangent-space normal map or UV-map tangent needs UVs and tangents; it has " +
                       std::string(d.corner_uvs.empty() ? "no UV map" : "no tangents") +
                       ", so the map (or the anisotropy's direction) is ignored there");
    return;
  }
  const std::size_t nt = d.triangles.size() / 3;
  m.corner_tangents.resize(3 * nt);
  m.tangent_signs.assign(nt, 0);
  for (std::size_t i = 0; i < 3 * nt; ++i) {
    const float* t = &d.corner_tangents[4 * i];
    Vec3 tv{t[0], t[1], t[2]};
    if (!is_finite(tv) || !(length_squared(tv) > 0)) tv = Vec3(1.0f, 0.0f, 0.0f);
    m.corner_tangents[i] = pack_unit_vector(tv);
    if (t[3] < 0) m.tangent_signs[i / 3] |= std::uint8_t(1u << (i % 3));
  }
}

/// Slot 0 everywhere needs no array.
void store_material_slots(const MeshDesc& d, RenderMesh& m) {
  bool any_nonzero = false;
  for (std::uint32_t s : d.material_slots) any_nonzero |= s != 0;
  if (any_nonzero) m.material_slots = d.material_slots;
}

/// Whether some corner normal differs from its face's normal: a flat-shaded mesh
/// needs no corner normals. repair_mesh() has already dropped zero-area triangles and
/// replaced every unusable corner normal.
bool has_smooth_corners(const MeshDesc& d, const RenderMesh& m) {
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 c = triangle_normal(m.positions[tri[1]] - m.positions[tri[0]], m.positions[tri[2]] - m.positions[tri[0]]);
    for (int k = 0; k < 3; ++k) {
      const float* n = &d.corner_normals[9 * t + 3 * k];
      const Vec3 cn{n[0], n[1], n[2]};
      if (dot(cn, c) < 0.99999f * length(cn)) return true;
    }
  }
  return false;
}

void store_corner_normals(const MeshDesc& d, ShadingNormals shading_normals, RenderMesh& m) {
  const std::size_t corners = 3 * m.triangles.size();
  m.corner_normals.resize(corners);
  for (std::size_t i = 0; i < corners; ++i)
    m.corner_normals[i] =
        pack_unit_vector({d.corner_normals[3 * i], d.corner_normals[3 * i + 1], d.corner_normals[3 * i + 2]});
  m.valid_reflection = shading_normals == ShadingNormals::ValidReflection;
  if (shading_normals == ShadingNormals::Consistent)
    m.normal_alphas = compute_consistent_normal_alphas(m.positions, m.vertex_count(), m.triangles, m.corner_normals);
}

}  // namespace

std::size_t RenderMesh::memory_bytes() const {
  return positions.capacity() * sizeof(Vec3) + triangles.capacity() * sizeof(triangles[0]) +
         corner_normals.capacity() * sizeof(std::uint32_t) + material_slots.capacity() * sizeof(std::uint32_t) +
         corner_uvs.capacity() * sizeof(float) + corner_tangents.capacity() * sizeof(std::uint32_t) +
         tangent_signs.capacity() + normal_alphas.alphas.capacity() * sizeof(std::uint16_t);
}

RenderMesh convert_mesh(const MeshDesc& d, const MeshReads& reads, ShadingNormals shading_normals,
                        std::vector<std::string>& warnings) {
  const std::string what = "mesh " + quoted(d.name);
  check_array_sizes(d, what);
  RenderMesh m;
  m.name = d.name;
  const Bounds bounds = finite_bounds(d, what);
  store_positions(d, bounds, m);
  store_triangles(d, what, m);
  if (reads.generated) store_generated(d, bounds, m);
  if (reads.uvs && !d.corner_uvs.empty()) store_uvs(d, m);
  if (reads.tangents) store_tangents(d, what, m, warnings);
  if (!d.material_slots.empty()) store_material_slots(d, m);
  if (!d.corner_normals.empty() && has_smooth_corners(d, m)) store_corner_normals(d, shading_normals, m);
  return m;
}

}  // namespace strata
