// Hit reconstruction (see scene/surface_point.h).
#include "strata/scene/surface_point.h"

#include <algorithm>
#include <cmath>

#include "strata/math/packed_normal.h"
#include "strata/math/ray_offset.h"
#include "strata/math/triangle.h"
#include "strata/scene/consistent_normal.h"
#include "strata/scene/shading.h"
#include "shader/nodes/bump_offsets.h"
#include "shader/nodes/input_eval.h"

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

/// The hit triangle of an instance, and the hit's barycentrics (w of vertex 0).
struct HitTriangle {
  const RenderInstance& inst;
  const RenderMesh& mesh;
  const std::array<std::uint32_t, 3>& tri;
  std::uint32_t primitive;
  float w, u, v;
  template <typename T>
  T interpolate(const T& a, const T& b, const T& c) const { return a * w + b * u + c * v; }
};

/// The hit triangle in world space: its first vertex, edges and face normal.
struct WorldTriangle {
  Vec3 p0, e1, e2, n_face;
};

/// The position (with its error bound) and the geometric normal. A flattened object's
/// world vertices are stored (the very ones traced): neither a transform nor its
/// object-space vertices (another cache line) are needed.
WorldTriangle place_hit(const RenderScene& scene, const Ray& ray, const Hit& hit, const HitTriangle& h,
                        SurfacePoint& sp) {
  const std::vector<Vec3>& world = scene.flattened_positions(hit.instance);
  const auto world_vertex = [&](std::uint32_t v) {
    return world.empty() ? h.inst.to_world.point(h.mesh.positions[v]) : world[v];
  };
  WorldTriangle t;
  t.p0 = world_vertex(h.tri[0]);
  t.e1 = world_vertex(h.tri[1]) - t.p0;
  t.e2 = world_vertex(h.tri[2]) - t.p0;
  sp.p = t.p0 + t.e1 * hit.u + t.e2 * hit.v;
  sp.p_error = world.empty() ? triangle_point_error(h.inst.to_world, h.mesh.positions[h.tri[0]],
                                                     h.mesh.positions[h.tri[1]], h.mesh.positions[h.tri[2]])
                             : traced_triangle_point_error(t.p0, world[h.tri[1]], world[h.tri[2]]);
  // Huge triangles (edges above ~1e19) overflow a float cross product: see math/triangle.h.
  t.n_face = triangle_normal(t.e1, t.e2);
  sp.ng = t.n_face != Vec3(0.0f) ? t.n_face : -ray.direction;
  if (h.inst.negative_scale) sp.ng = -sp.ng;  // a mirrored object reverses the winding
  return t;
}

/// The smooth shading normal (ng on a flat mesh); returns the interpolated normal in
/// object space, unnormalized, which tangent-space normal maps build on.
Vec3 interpolate_normal(const HitTriangle& h, SurfacePoint& sp) {
  sp.ns = sp.ng;
  if (h.mesh.corner_normals.empty()) return Vec3(0.0f);
  const std::uint32_t* n = &h.mesh.corner_normals[3 * std::size_t(h.primitive)];
  const Vec3 n_object = h.interpolate(unpack_unit_vector(n[0]), unpack_unit_vector(n[1]), unpack_unit_vector(n[2]));
  const Vec3 interpolated = h.inst.normal_to_world.vector(n_object);
  const float len = length(interpolated);
  if (len > 0 && std::isfinite(len)) sp.ns = interpolated / len;
  return n_object;
}

void interpolate_uv(const HitTriangle& h, SurfacePoint& sp) {
  const float* uv = &h.mesh.corner_uvs[6 * std::size_t(h.primitive)];
  sp.u = uv[0] * h.w + uv[2] * h.u + uv[4] * h.v;
  sp.v = uv[1] * h.w + uv[3] * h.u + uv[5] * h.v;
}

UvFootprint uv_footprint_at(const RenderScene& scene, const HitTriangle& h, const WorldTriangle& t,
                            const SurfacePoint& sp) {
  PixelFootprint f = scene.camera().pixel_footprint(sp.p, t.n_face);
  f.dp_dx = f.dp_dx * scene.texture_footprint_scale();
  f.dp_dy = f.dp_dy * scene.texture_footprint_scale();
  return uv_footprint(t.e1, t.e2, &h.mesh.corner_uvs[6 * std::size_t(h.primitive)], f);
}

/// A tangent-space map's normal in world space (zero where the mesh has no tangents).
/// `n_object`: the interpolated normal, or on a flat mesh zero (the face normal is used).
Vec3 tangent_mapped_normal(const HitTriangle& h, Vec3 n_object, const Rgb& c, float strength) {
  const RenderMesh& mesh = h.mesh;
  if (mesh.corner_tangents.empty()) return Vec3(0.0f);
  if (mesh.corner_normals.empty()) {  // flat: the face normal, in object space
    const Vec3 q0 = mesh.positions[h.tri[0]];
    n_object = triangle_normal(mesh.positions[h.tri[1]] - q0, mesh.positions[h.tri[2]] - q0);
  }
  const std::uint32_t* t = &mesh.corner_tangents[3 * std::size_t(h.primitive)];
  const Vec3 t_object = h.interpolate(unpack_unit_vector(t[0]), unpack_unit_vector(t[1]), unpack_unit_vector(t[2]));
  const std::uint8_t signs = mesh.tangent_signs[h.primitive];
  // The sign is constant over a face in practice; take the dominant corner's.
  const int k = h.w >= h.u && h.w >= h.v ? 0 : h.u >= h.v ? 1 : 2;
  const float sign = (signs >> k) & 1u ? -1.0f : 1.0f;
  return h.inst.normal_to_world.vector(tangent_space_normal(n_object, t_object, sign, c, strength));
}

/// An object- or world-space map's normal, blended with the smooth one by strength
/// (zero where the map's colour is no direction).
Vec3 space_mapped_normal(const HitTriangle& h, const Rgb& c, const NormalMapDesc& nm, const Vec3& ns) {
  Vec3 mapped(2.0f * c.x - 1.0f, 2.0f * c.y - 1.0f, 2.0f * c.z - 1.0f);
  if (nm.space == NormalMapSpace::Object) mapped = h.inst.normal_to_world.vector(mapped);
  const float len = length(mapped);
  if (!(len > 0 && std::isfinite(len))) return Vec3(0.0f);
  return ns + (mapped / len - ns) * nm.strength;
}

/// The map's normal replaces the smooth one (before facing the ray); false where the
/// map gives none. Read at the finest level, as Cycles reads it: a normal map averaged
/// over the pixel's footprint is a flatter map, not the mean of the shading.
bool apply_normal_map(const RenderScene& scene, const HitTriangle& h, const Vec3& n_object, SurfacePoint& sp) {
  const NormalMapDesc& nm = sp.material->normal_map;
  const Rgb c = scene.textures().lookup(std::uint32_t(nm.texture), sp.u, sp.v).color;
  const Vec3 n_world = nm.space == NormalMapSpace::Tangent ? tangent_mapped_normal(h, n_object, c, nm.strength)
                                                           : space_mapped_normal(h, c, nm, sp.ns);
  const float len = length(n_world);
  if (!(len > 0 && std::isfinite(len))) return false;
  sp.ns = n_world / len;
  sp.normal_mapped = true;
  return true;
}

/// Both sides of a surface are shaded: the normals face the ray. A mapped or, by
/// default, smooth normal is then bent so reflections stay above the surface.
void face_the_ray(const Ray& ray, const RenderMesh& mesh, bool mapped, Vec3& n_unmapped, SurfacePoint& sp) {
  sp.front_face = dot(sp.ng, ray.direction) <= 0;
  if (!sp.front_face) {
    sp.ng = -sp.ng;
    sp.ns = -sp.ns;
  }
  if (mapped) {
    if (!sp.front_face) n_unmapped = -n_unmapped;
    sp.n_unmapped = dot(n_unmapped, sp.ng) > 0 ? n_unmapped : sp.ng;
    sp.n_mapped = sp.ns;
    sp.ns = ensure_valid_reflection(sp.ng, -ray.direction, sp.ns);
  } else if (dot(sp.ns, sp.ng) < 0) {
    sp.ns = sp.ng;  // interpolation turned it inside the surface
  } else if (mesh.valid_reflection) {
    sp.ns = ensure_valid_reflection(sp.ng, -ray.direction, sp.ns);
  }
}

/// The normal glossy lobes see from this view: the consistent normal on smooth
/// meshes that keep its alphas (ShadingNormals::Consistent), else ns.
Vec3 view_normal(const HitTriangle& h, const Ray& ray, bool mapped, const SurfacePoint& sp) {
  const ConsistentNormalAlphas& alphas = h.mesh.normal_alphas;
  if (mapped || alphas.empty()) return sp.ns;
  const std::size_t base = 3 * std::size_t(h.primitive);
  const auto alpha_at = [&](int k) {
    return decode_consistent_alpha(alphas.alphas[alphas.per_corner ? base + k : h.tri[k]]);
  };
  const float alpha = alpha_at(0) * h.w + alpha_at(1) * h.u + alpha_at(2) * h.v;
  return consistent_normal(sp.ns, -ray.direction, sp.ng, alpha);
}

}  // namespace

template <bool kSurfaceDetail>
SurfacePoint make_surface_point(const RenderScene& scene, const Ray& ray, const Hit& hit) {
  const RenderInstance& inst = scene.instance(hit.instance);
  const RenderMesh& mesh = scene.mesh(inst.mesh);
  const HitTriangle h{inst, mesh, mesh.triangles[hit.primitive], hit.primitive, 1.0f - hit.u - hit.v, hit.u, hit.v};
  SurfacePoint sp;
  const WorldTriangle t = place_hit(scene, ray, hit, h, sp);
  const Vec3 n_object = interpolate_normal(h, sp);
  const bool has_uvs = !mesh.corner_uvs.empty();
  if (has_uvs) interpolate_uv(h, sp);
  sp.material = &scene.material_of(inst, hit.primitive);
  if (kSurfaceDetail && has_uvs && t.n_face != Vec3(0.0f) && sp.material->textured())
    sp.uv_footprint = uv_footprint_at(scene, h, t, sp);
  Vec3 n_unmapped = sp.ns;
  const bool mapped = kSurfaceDetail && sp.material->normal_map.texture >= 0 && has_uvs &&
                      apply_normal_map(scene, h, n_object, sp);
  face_the_ray(ray, mesh, mapped, n_unmapped, sp);
  sp.n_view = view_normal(h, ray, mapped, sp);
  if (kSurfaceDetail && sp.material->tangent != TangentSource::None)  // its sign does not depend on n's
    sp.tangent = material_tangent(sp.material->tangent, mesh, inst, h.tri, hit.primitive, h.w, hit.u, hit.v, n_unmapped);
  sp.instance = &inst;
  return sp;
}

namespace {

/// The smooth normal before it faces the viewer (ng's own side on a flat mesh).
Vec3 unfaced_smooth_normal(const HitTriangle& h, const SurfacePoint& sp) {
  SurfacePoint tmp = sp;
  tmp.ng = sp.front_face ? sp.ng : -sp.ng;
  interpolate_normal(h, tmp);
  return tmp.ns;
}

/// The change of a world point's barycentrics (Cycles' order: the weights of vertices
/// 0 and 1) and generated coordinates for an offset d in the triangle's plane.
void offset_changes(const HitTriangle& h, const WorldTriangle& t, const Vec3& d, Vec3& dbary, Vec3& dgenerated) {
  constexpr float kCorners[6] = {0, 0, 1, 0, 0, 1};
  const UvFootprint b = uv_footprint(t.e1, t.e2, kCorners, PixelFootprint{d, Vec3(0.0f)});
  dbary = Vec3(-(b.du_dx + b.dv_dx), b.du_dx, 0.0f);
  dgenerated = h.inst.world_to_object.vector(d) * h.mesh.generated_scale;
}

/// dP as Cycles' compact differential, and what Bump's two offsets along
/// make_orthonormals(Ng) change: the UV, barycentrics and generated coordinates.
void add_differentials(const RenderScene& scene, const HitTriangle& h, const WorldTriangle& t, ShaderGlobals& g) {
  const PixelFootprint f = scene.camera().pixel_footprint(t.p0 + t.e1 * h.u + t.e2 * h.v, t.n_face);
  const float dp = 0.5f * (length(f.dp_dx) + length(f.dp_dy));
  g.dP = std::isfinite(dp) ? dp : 0.0f;
  Vec3 a, b;
  shader::vector_ops::make_orthonormals(g.Ng, a, b);
  offset_changes(h, t, a * g.dP, g.dbary_dx, g.generated_dx);
  offset_changes(h, t, b * g.dP, g.dbary_dy, g.generated_dy);
  if (h.mesh.corner_uvs.empty()) return;
  const UvFootprint uv = uv_footprint(t.e1, t.e2, &h.mesh.corner_uvs[6 * std::size_t(h.primitive)],
                                      PixelFootprint{a * g.dP, b * g.dP});
  g.duv_dx = Vec3(uv.du_dx, uv.dv_dx, 0.0f);
  g.duv_dy = Vec3(uv.du_dy, uv.dv_dy, 0.0f);
}

/// The UV map's MikkTSpace tangent in object space, interpolated, and its sign.
void add_uv_tangent(const HitTriangle& h, ShaderGlobals& g) {
  const RenderMesh& mesh = h.mesh;
  if (mesh.corner_tangents.empty()) return;
  const std::uint32_t* t = &mesh.corner_tangents[3 * std::size_t(h.primitive)];
  g.uv_tangent = h.interpolate(unpack_unit_vector(t[0]), unpack_unit_vector(t[1]), unpack_unit_vector(t[2]));
  const int k = h.w >= h.u && h.w >= h.v ? 0 : h.u >= h.v ? 1 : 2;
  g.tangent_sign = (mesh.tangent_signs[h.primitive] >> k) & 1u ? -1.0f : 1.0f;
}

void add_object_info(const RenderInstance& inst, const SurfacePoint& sp, ShaderGlobals& g) {
  g.object_to_world = inst.object_to_world;
  g.world_to_object = inst.world_to_object;
  g.object_location = inst.object_to_world.translation();
  g.object_color = inst.color;
  g.object_alpha = inst.alpha;
  g.object_random = inst.random;
  g.object_index = inst.pass_index;
  g.material_index = sp.material->pass_index;
}

}  // namespace

ShaderGlobals shader_globals_at(const RenderScene& scene, const Ray& ray, const Hit& hit, const SurfacePoint& sp) {
  const RenderInstance& inst = *sp.instance;
  const RenderMesh& mesh = scene.mesh(inst.mesh);
  const HitTriangle h{inst, mesh, mesh.triangles[hit.primitive], hit.primitive, 1.0f - hit.u - hit.v, hit.u, hit.v};
  const ShaderNeeds& needs = sp.material->program->needs;
  ShaderGlobals g;
  g.P = Vec3(Vec3d(sp.p) + scene.world_offset());
  g.I = -ray.direction;
  g.Ng = sp.ng;
  g.interpolated_normal = unfaced_smooth_normal(h, sp);
  g.N = sp.front_face ? g.interpolated_normal : -g.interpolated_normal;
  g.uv = Vec3(sp.u, sp.v, 0.0f);
  g.bary_u = h.w;  // Cycles' barycentrics: the weights of vertices 0 and 1
  g.bary_v = h.u;
  g.backfacing = !sp.front_face;
  g.ray_length = hit.t;
  add_object_info(inst, sp, g);
  g.world_to_camera = scene.world_to_camera();
  g.camera_to_world = scene.camera_to_world();
  g.world_to_ndc = scene.world_to_ndc();
  g.object_position = inst.world_to_object.point(g.P);
  if (mesh.has_generated) {
    const Vec3 p = h.interpolate(mesh.positions[h.tri[0]], mesh.positions[h.tri[1]], mesh.positions[h.tri[2]]);
    g.generated = (p + mesh.generated_offset) * mesh.generated_scale + Vec3(0.5f);
  } else {
    g.generated = g.object_position;  // Cycles' fallback without the attribute
  }
  if (needs.tangent) {
    SurfacePoint unfaced = sp;
    const Vec3 n_object = interpolate_normal(h, unfaced);
    g.object_normal = mesh.corner_normals.empty()
                          ? shader::input_ops::transposed_normal(inst.object_to_world, sp.front_face ? sp.ng : -sp.ng)
                          : n_object;
    add_uv_tangent(h, g);
  }
  g.textures = &scene.textures();
  // The triangle itself only for what needs the pixel's footprint on it.
  if (needs.derivatives || needs.filtered_images) {
    SurfacePoint placed;
    const WorldTriangle t = place_hit(scene, ray, hit, h, placed);
    if (needs.derivatives) {
      add_differentials(scene, h, t, g);
      const Vec3 offset(scene.world_offset());
      g.triangle = {t.p0 + offset, t.p0 + t.e1 + offset, t.p0 + t.e2 + offset};
    }
    if (needs.filtered_images && !mesh.corner_uvs.empty() && t.n_face != Vec3(0.0f))
      g.uv_footprint = uv_footprint_at(scene, h, t, sp);
  }
  return g;
}

void apply_program_normal(const Ray& ray, const Vec3& n, SurfacePoint& sp) {
  const float len = length(n);
  if (!(len > 0) || !std::isfinite(len)) return;
  const Vec3 mapped = n / len;
  sp.n_unmapped = dot(sp.ns, sp.ng) > 0 ? sp.ns : sp.ng;
  sp.n_mapped = mapped;
  sp.ns = ensure_valid_reflection(sp.ng, -ray.direction, mapped);
  sp.n_view = sp.ns;
  sp.normal_mapped = true;
}

template SurfacePoint make_surface_point<true>(const RenderScene&, const Ray&, const Hit&);
template SurfacePoint make_surface_point<false>(const RenderScene&, const Ray&, const Hit&);

}  // namespace strata
