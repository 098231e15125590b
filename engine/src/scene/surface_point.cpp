// Hit reconstruction (see scene/surface_point.h).
#include "strata/scene/surface_point.h"

#include <algorithm>
#include <cmath>

#include "strata/math/packed_normal.h"
#include "strata/math/ray_offset.h"
#include "strata/math/triangle.h"
#include "strata/scene/consistent_normal.h"
#include "strata/scene/shading.h"

namespace strata {

namespace {

/// Cycles 3.4's tangent (svm_node_tangent, primitive_tangent): radial around an object
/// axis from the generated coordinates g, t = (-(g.y - 0.5), g.x - 0.5, 0) for Z, or
/// the UV map's interpolated MikkTSpace tangent; transformed as a normal, then made
/// orthogonal to the smooth normal n: cross(n, normalize(cross(t, n))). Zero where it
/// is undefined (on the axis, or no tangents).
Vec3 material_tangent(TangentSource source, const RenderMesh& mesh, const RenderInstance& inst,
                      const std::array<std::uint32_t, 3>& tri, std::uint32_t primitive, float w, float u, float v,
                      const Vec3& n) {
  Vec3 t_object(0.0f);
  if (source == TangentSource::UVMap) {
    if (mesh.corner_tangents.empty()) return Vec3(0.0f);
    const std::uint32_t* t = &mesh.corner_tangents[3 * std::size_t(primitive)];
    t_object = unpack_unit_vector(t[0]) * w + unpack_unit_vector(t[1]) * u + unpack_unit_vector(t[2]) * v;
  } else {
    if (!mesh.has_generated) return Vec3(0.0f);
    const Vec3 p = mesh.positions[tri[0]] * w + mesh.positions[tri[1]] * u + mesh.positions[tri[2]] * v;
    const Vec3 g = (p + mesh.generated_offset) * mesh.generated_scale;  // generated - 0.5
    t_object = source == TangentSource::RadialX   ? Vec3(0.0f, -g.z, g.y)
               : source == TangentSource::RadialY ? Vec3(-g.z, 0.0f, g.x)
                                                  : Vec3(-g.y, g.x, 0.0f);
  }
  const Vec3 b = cross(inst.normal_to_world.vector(t_object), n);
  const float len = length(b);
  if (!(len > 0) || !std::isfinite(len)) return Vec3(0.0f);
  return cross(n, b / len);
}

/// pbrt-v4's SurfaceInteraction::ComputeDifferentials on a triangle: the least-squares
/// barycentric change (a, b) with e1 a + e2 b closest to the point's change dp, then
/// d(u, v) = a duv1 + b duv2. The same as solving through dp/du, dp/dv, without
/// dividing by the UV determinant (zero on a degenerate UV triangle).
UvFootprint uv_footprint(const Vec3& e1, const Vec3& e2, const float* uv, const PixelFootprint& f) {
  const double a00 = dot(e1, e1), a01 = dot(e1, e2), a11 = dot(e2, e2);
  double inv_det = 1.0 / (a00 * a11 - a01 * a01);
  if (!std::isfinite(inv_det)) inv_det = 0;
  const float du1 = uv[2] - uv[0], dv1 = uv[3] - uv[1], du2 = uv[4] - uv[0], dv2 = uv[5] - uv[1];
  // pbrt-v4's clamp keeps grazing footprints finite (they select the coarsest level).
  const auto finite = [](double x) { return std::isfinite(x) ? float(std::clamp(x, -1e8, 1e8)) : 0.0f; };
  UvFootprint out;
  const auto solve = [&](const Vec3& dp, float& du, float& dv) {
    const double b0 = dot(e1, dp), b1 = dot(e2, dp);
    const double a = (a11 * b0 - a01 * b1) * inv_det, b = (a00 * b1 - a01 * b0) * inv_det;
    du = finite(a * du1 + b * du2);
    dv = finite(a * dv1 + b * dv2);
  };
  solve(f.dp_dx, out.du_dx, out.dv_dx);
  solve(f.dp_dy, out.du_dy, out.dv_dy);
  return out;
}

}  // namespace

template <bool kSurfaceDetail>
SurfacePoint make_surface_point(const RenderScene& scene, const Ray& ray, const Hit& hit) {
  const RenderInstance& inst = scene.instance(hit.instance);
  const RenderMesh& mesh = scene.mesh(inst.mesh);
  const auto& tri = mesh.triangles[hit.primitive];
  // A flattened object's world vertices are stored (the very ones traced): neither a
  // transform nor its object-space vertices (another cache line) are needed.
  const std::vector<Vec3>& world = scene.flattened_positions(hit.instance);
  const auto world_vertex = [&](std::uint32_t v) {
    return world.empty() ? inst.to_world.point(mesh.positions[v]) : world[v];
  };
  const Vec3 p0 = world_vertex(tri[0]);
  const Vec3 e1 = world_vertex(tri[1]) - p0;
  const Vec3 e2 = world_vertex(tri[2]) - p0;

  SurfacePoint sp;
  sp.p = p0 + e1 * hit.u + e2 * hit.v;
  sp.p_error = world.empty() ? triangle_point_error(inst.to_world, mesh.positions[tri[0]], mesh.positions[tri[1]],
                                                     mesh.positions[tri[2]])
                             : traced_triangle_point_error(p0, world[tri[1]], world[tri[2]]);
  // Huge triangles (edges above ~1e19) overflow a float cross product: see math/triangle.h.
  const Vec3 n_face = triangle_normal(e1, e2);
  sp.ng = n_face != Vec3(0.0f) ? n_face : -ray.direction;
  if (inst.negative_scale) sp.ng = -sp.ng;  // a mirrored object reverses the winding

  sp.ns = sp.ng;
  const float w = 1.0f - hit.u - hit.v;
  Vec3 n_object(0.0f);  // unnormalized interpolated normal, object space (normal maps)
  if (!mesh.corner_normals.empty()) {
    const std::uint32_t* n = &mesh.corner_normals[3 * std::size_t(hit.primitive)];
    n_object = unpack_unit_vector(n[0]) * w + unpack_unit_vector(n[1]) * hit.u + unpack_unit_vector(n[2]) * hit.v;
    const Vec3 interpolated = inst.normal_to_world.vector(n_object);
    const float len = length(interpolated);
    if (len > 0 && std::isfinite(len)) sp.ns = interpolated / len;
  }
  if (!mesh.corner_uvs.empty()) {
    const float* uv = &mesh.corner_uvs[6 * std::size_t(hit.primitive)];
    sp.u = uv[0] * w + uv[2] * hit.u + uv[4] * hit.v;
    sp.v = uv[1] * w + uv[3] * hit.u + uv[5] * hit.v;
  }
  sp.material = &scene.material_of(inst, hit.primitive);
  if (kSurfaceDetail && !mesh.corner_uvs.empty() && n_face != Vec3(0.0f) && sp.material->textured()) {
    PixelFootprint f = scene.camera().pixel_footprint(sp.p, n_face);
    f.dp_dx = f.dp_dx * scene.texture_footprint_scale();
    f.dp_dy = f.dp_dy * scene.texture_footprint_scale();
    sp.uv_footprint = uv_footprint(e1, e2, &mesh.corner_uvs[6 * std::size_t(hit.primitive)], f);
  }

  // Normal map (the map's normal replaces the smooth one, before facing the ray).
  const NormalMapDesc& nm = sp.material->normal_map;
  bool mapped = false;
  Vec3 n_unmapped = sp.ns;
  if (kSurfaceDetail && nm.texture >= 0 && !mesh.corner_uvs.empty()) {
    // At the finest level, as Cycles reads it: a normal map averaged over the pixel's
    // footprint is a flatter map, not the mean of the shading (normalmap.blend at 64^2
    // came out 5.7 % brighter than Cycles with filtered normal maps).
    const Rgb c = scene.textures().lookup(std::uint32_t(nm.texture), sp.u, sp.v).color;
    Vec3 n_world(0.0f);
    if (nm.space == NormalMapSpace::Tangent) {
      if (!mesh.corner_tangents.empty()) {
        if (mesh.corner_normals.empty()) {  // flat: the face normal, in object space
          const Vec3 q0 = mesh.positions[tri[0]];
          n_object = triangle_normal(mesh.positions[tri[1]] - q0, mesh.positions[tri[2]] - q0);
        }
        const std::uint32_t* t = &mesh.corner_tangents[3 * std::size_t(hit.primitive)];
        const Vec3 t_object =
            unpack_unit_vector(t[0]) * w + unpack_unit_vector(t[1]) * hit.u + unpack_unit_vector(t[2]) * hit.v;
        const std::uint8_t signs = mesh.tangent_signs[hit.primitive];
        // The sign is constant over a face in practice; take the dominant corner's.
        const int k = w >= hit.u && w >= hit.v ? 0 : hit.u >= hit.v ? 1 : 2;
        const float sign = (signs >> k) & 1u ? -1.0f : 1.0f;
        n_world = inst.normal_to_world.vector(tangent_space_normal(n_object, t_object, sign, c, nm.strength));
      }
    } else {
      Vec3 mapped_n(2.0f * c.x - 1.0f, 2.0f * c.y - 1.0f, 2.0f * c.z - 1.0f);
      if (nm.space == NormalMapSpace::Object) mapped_n = inst.normal_to_world.vector(mapped_n);
      const float len = length(mapped_n);
      if (len > 0 && std::isfinite(len)) n_world = sp.ns + (mapped_n / len - sp.ns) * nm.strength;
    }
    const float len = length(n_world);
    if (len > 0 && std::isfinite(len)) {
      sp.ns = n_world / len;
      mapped = true;
      sp.normal_mapped = true;
    }
  }

  // Both sides of a surface are shaded: face the normals towards the ray.
  sp.front_face = dot(sp.ng, ray.direction) <= 0;
  if (!sp.front_face) {
    sp.ng = -sp.ng;
    sp.ns = -sp.ns;
  }
  if (mapped) {  // a perturbed normal must not send reflections below the surface
    if (!sp.front_face) n_unmapped = -n_unmapped;
    sp.n_unmapped = dot(n_unmapped, sp.ng) > 0 ? n_unmapped : sp.ng;
    sp.n_mapped = sp.ns;
    sp.ns = ensure_valid_reflection(sp.ng, -ray.direction, sp.ns);
  } else if (dot(sp.ns, sp.ng) < 0) {
    sp.ns = sp.ng;  // interpolation turned it inside the surface
  } else if (mesh.valid_reflection) {
    sp.ns = ensure_valid_reflection(sp.ng, -ray.direction, sp.ns);
  }
  sp.n_view = sp.ns;
  if (!mapped && !mesh.normal_alphas.empty()) {
    const auto& alphas = mesh.normal_alphas;
    const std::size_t base = 3 * std::size_t(hit.primitive);
    const auto alpha_at = [&](int k) {
      return decode_consistent_alpha(alphas.alphas[alphas.per_corner ? base + k : tri[k]]);
    };
    const float alpha = alpha_at(0) * w + alpha_at(1) * hit.u + alpha_at(2) * hit.v;
    sp.n_view = consistent_normal(sp.ns, -ray.direction, sp.ng, alpha);
  }
  if (kSurfaceDetail && sp.material->tangent != TangentSource::None)  // its sign does not depend on n's
    sp.tangent = material_tangent(sp.material->tangent, mesh, inst, tri, hit.primitive, w, hit.u, hit.v, n_unmapped);
  sp.instance = &inst;
  return sp;
}

template SurfacePoint make_surface_point<true>(const RenderScene&, const Ray&, const Hit&);
template SurfacePoint make_surface_point<false>(const RenderScene&, const Ray&, const Hit&);

}  // namespace strata
