// Degenerate input that must not stop a render: commit() drops the triangles of a
// mesh it cannot render (a NaN or infinite vertex, zero area) and replaces broken
// corner normals (zero length, NaN) by the face normal, and counts both. The counts
// go back to the add-on, which names the objects that use the mesh in its warning
// (the core knows meshes, the add-on knows which objects show them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "strata/scene/scene_desc.h"

namespace strata {

struct MeshDefects {
  std::uint32_t mesh = 0;                ///< index into SceneDesc::meshes
  std::size_t triangles = 0;             ///< before anything was dropped
  std::size_t non_finite_triangles = 0;  ///< dropped: a vertex position is NaN or infinite
  std::size_t degenerate_triangles = 0;  ///< dropped: zero area in float (repeated or collinear vertices)
  std::size_t bad_normals = 0;           ///< corner normals of zero length or not finite, now the face normal
  std::size_t dropped() const { return non_finite_triangles + degenerate_triangles; }
  bool any() const { return dropped() > 0 || bad_normals > 0; }
};

/// `mesh` without the triangles it cannot render, with unused non-finite positions
/// replaced by a finite one (they would spoil the bounding box) and broken corner
/// normals replaced by their face's normal; nullopt when nothing needed repair (the
/// common case costs one pass over the data and no copy). Fills `defects`.
/// Vertex indices must already be in range (commit() checks them first).
std::optional<MeshDesc> repair_mesh(const MeshDesc& mesh, MeshDefects& defects);

}  // namespace strata
