// Hit reconstruction (see scene/surface_point.h).
#include "strata/scene/surface_point.h"

#include "strata/math/packed_normal.h"

namespace strata {

SurfacePoint make_surface_point(const RenderScene& scene, const Ray& ray, const Hit& hit) {
  const RenderInstance& inst = scene.instance(hit.instance);
  const RenderMesh& mesh = scene.mesh(inst.mesh);
  const auto& tri = mesh.triangles[hit.primitive];
  const Vec3 p0 = inst.to_world.point(mesh.positions[tri[0]]);
  const Vec3 e1 = inst.to_world.point(mesh.positions[tri[1]]) - p0;
  const Vec3 e2 = inst.to_world.point(mesh.positions[tri[2]]) - p0;

  SurfacePoint sp;
  sp.p = p0 + e1 * hit.u + e2 * hit.v;
  Vec3 c = cross(e1, e2);
  const float c_len = length(c);
  sp.area = 0.5f * c_len;
  sp.ng = c_len > 0 ? c / c_len : -ray.direction;
  if (inst.negative_scale) sp.ng = -sp.ng;  // a mirrored object reverses the winding

  sp.ns = sp.ng;
  if (!mesh.corner_normals.empty()) {
    const std::uint32_t* n = &mesh.corner_normals[3 * std::size_t(hit.primitive)];
    const float w = 1.0f - hit.u - hit.v;
    const Vec3 interpolated = inst.normal_to_world.vector(unpack_unit_vector(n[0]) * w + unpack_unit_vector(n[1]) * hit.u +
                                                          unpack_unit_vector(n[2]) * hit.v);
    const float len = length(interpolated);
    if (len > 0 && std::isfinite(len)) sp.ns = interpolated / len;
  }
  // Both sides of a surface are shaded: face the normals towards the ray.
  sp.front_face = dot(sp.ng, ray.direction) <= 0;
  if (!sp.front_face) {
    sp.ng = -sp.ng;
    sp.ns = -sp.ns;
  }
  if (dot(sp.ns, sp.ng) < 0) sp.ns = sp.ng;  // interpolation turned it inside the surface
  if (!mesh.corner_uvs.empty()) {
    const float* uv = &mesh.corner_uvs[6 * std::size_t(hit.primitive)];
    const float w = 1.0f - hit.u - hit.v;
    sp.u = uv[0] * w + uv[2] * hit.u + uv[4] * hit.v;
    sp.v = uv[1] * w + uv[3] * hit.u + uv[5] * hit.v;
  }
  sp.material = &scene.material_of(inst, hit.primitive);
  sp.instance = &inst;
  return sp;
}

}  // namespace strata
