// Accounting of SceneDesc (scene/scene_desc.h).
#include "strata/scene/scene_desc.h"

namespace strata {

namespace {

template <typename T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

std::size_t memory_bytes(const SceneDesc& scene) {
  std::size_t bytes = sizeof(SceneDesc);
  for (const MeshDesc& m : scene.meshes)
    bytes += sizeof(MeshDesc) + bytes_of(m.positions) + bytes_of(m.triangles) + bytes_of(m.corner_normals) +
             bytes_of(m.corner_uvs) + bytes_of(m.corner_tangents) + bytes_of(m.material_slots);
  for (const InstanceDesc& i : scene.instances) bytes += sizeof(InstanceDesc) + bytes_of(i.materials);
  for (const MaterialDesc& m : scene.materials) {
    bytes += sizeof(MaterialDesc);
    for (const ClosureDesc& c : m.closures) bytes += sizeof(ClosureDesc) + bytes_of(c.textures);
  }
  for (const TextureDesc& t : scene.textures) bytes += sizeof(TextureDesc) + bytes_of(t.data);
  return bytes + bytes_of(scene.lights);
}

}  // namespace strata
