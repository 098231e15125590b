// A mesh as the renderer keeps it: validated, stored around its own centre in float,
// and with only the per-corner data some pass or material of the scene reads.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "strata/math/vec.h"
#include "strata/settings/render_settings.h"
#include "strata/scene/consistent_normal.h"
#include "strata/scene/scene_desc.h"

namespace strata {

struct RenderMesh {
  std::string name;
  std::vector<Vec3> positions;  ///< object space minus `centre`, one padding element at the end (Embree)
  Vec3d centre;                 ///< of the mesh's bounding box, folded into its instances' transforms
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> corner_normals; ///< 3 per triangle, packed (math/packed_normal.h); empty: flat
  std::vector<float> corner_uvs;             ///< 6 per triangle; kept only when a pass or a texture reads them
  ConsistentNormalAlphas normal_alphas;      ///< only with corner_normals (scene/consistent_normal.h)
  /// Smooth, its normals bent as Cycles bends them (RenderSettings::shading_normals).
  bool valid_reflection = false;
  /// 3 per triangle, packed unit tangents (object space), with `tangent_signs` (bit k
  /// set: corner k's bitangent sign is -1); only for meshes with a tangent-space normal map.
  std::vector<std::uint32_t> corner_tangents;
  std::vector<std::uint8_t> tangent_signs;
  std::vector<std::uint32_t> material_slots; ///< 1 per triangle; empty: slot 0
  /// Generated coordinates minus 0.5 at a stored position p: (p + generated_offset) x
  /// generated_scale; only for meshes with radial tangents (has_generated).
  bool has_generated = false;
  Vec3 generated_offset{0.0f}, generated_scale{0.0f};
  std::size_t vertex_count() const { return positions.empty() ? 0 : positions.size() - 1; }
  std::size_t memory_bytes() const;
};

/// What the scene reads of a mesh beyond its triangles: the materials on its
/// instances, and the UV pass, decide it.
struct MeshReads {
  bool uvs = false;
  bool tangents = false;
  bool generated = false;  ///< generated coordinates, for radial tangents
};

/// Validates a (repaired, scene/mesh_repair.h) mesh description and converts it.
/// Throws strata::Error naming the mesh; adds a warning where a material needs data
/// the mesh lacks.
RenderMesh convert_mesh(const MeshDesc& d, const MeshReads& reads, ShadingNormals shading_normals,
                        std::vector<std::string>& warnings);

}  // namespace strata
