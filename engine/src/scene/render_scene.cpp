// commit(): from the add-on's description to the render-time scene (see
// scene/render_scene.h). Every check here names the object, so a user can find it.
#include "strata/scene/render_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "strata/core/error.h"
#include "strata/math/packed_normal.h"
#include "strata/math/triangle.h"
#include "strata/scene/closure_builder.h"
#include "strata/scene/mesh_repair.h"
#include "strata/scene/shadow_terminator.h"

namespace strata {

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

Rgb to_rgb(const Color3& c) { return {c.r, c.g, c.b}; }

Rgb rgb_product(const Color3& a, const Color3& b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }

bool is_finite_matrix(const Matrix4d& m) {
  for (double v : m)
    if (!std::isfinite(v)) return false;
  return true;
}

/// The matrix that maps an object's normals to world space, up to a positive factor:
/// the inverse transposed, scaled into float's range for a nearly singular object,
/// and the cofactor matrix for a singular one (scaled to zero along an axis), whose
/// normals it turns as its flattened triangles' own normals turn.
Affined shading_normal_matrix(const Affined& m) {
  const double det = m.determinant3();
  Affined n = det != 0 ? m.normal_matrix() : m.cofactor_matrix();
  double largest = 0;
  for (double v : n.m) largest = std::max(largest, std::abs(v));
  if (det == 0 || largest > 1e10 || largest < 1e-10)
    if (largest > 0 && std::isfinite(largest))
      for (double& v : n.m) v /= largest;
  return n;
}

/// Largest |coordinate| of a mesh's (centred) vertices.
double mesh_reach(const RenderMesh& mesh) {
  double reach = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    reach = std::max(reach, double(max_component(abs(mesh.positions[v]))));
  return reach;
}

/// A bound on the |coordinates| of every ray origin: every point of every object, and
/// the camera's (the world origin, camera-relative) with its lens and orthographic frame.
float ray_reach(const std::vector<RenderMesh>& meshes, const std::vector<RenderInstance>& instances,
                const Camera& camera) {
  std::vector<double> reach_of_mesh(meshes.size(), -1);
  double reach = camera.ray_origin_reach();
  for (const RenderInstance& inst : instances) {
    double& r = reach_of_mesh[inst.mesh];
    if (r < 0) r = mesh_reach(meshes[inst.mesh]);
    const Affined m = Affined::from(inst.to_world);
    for (int row = 0; row < 3; ++row) {
      const double scale = std::abs(m.m[4 * row]) + std::abs(m.m[4 * row + 1]) + std::abs(m.m[4 * row + 2]);
      reach = std::max(reach, std::abs(m.m[4 * row + 3]) + scale * r);
    }
  }
  // Twice as far: a ray's origin is offset from its surface and rounded.
  return float(std::min(2.0 * reach + 1.0, double(std::numeric_limits<float>::max())));
}


RenderMesh convert_mesh(const MeshDesc& d, bool keep_uvs, bool keep_tangents, bool keep_generated,
                        ShadingNormals shading_normals, std::vector<std::string>& warnings) {
  const std::string what = "mesh " + quoted(d.name);
  if (d.positions.size() % 3 != 0)
    throw Error(what + ": positions hold " + std::to_string(d.positions.size()) + " floats, not a multiple of 3");
  if (d.triangles.size() % 3 != 0)
    throw Error(what + ": triangles hold " + std::to_string(d.triangles.size()) + " indices, not a multiple of 3");
  const std::size_t nv = d.positions.size() / 3, nt = d.triangles.size() / 3;
  if (nv >= std::size_t(UINT32_MAX)) throw Error(what + ": too many vertices");
  if (!d.corner_normals.empty() && d.corner_normals.size() != 9 * nt)
    throw Error(what + ": corner normals hold " + std::to_string(d.corner_normals.size()) + " floats, expected " +
                std::to_string(9 * nt) + " (9 per triangle)");
  if (!d.corner_uvs.empty() && d.corner_uvs.size() != 6 * nt)
    throw Error(what + ": corner UVs hold " + std::to_string(d.corner_uvs.size()) + " floats, expected " +
                std::to_string(6 * nt) + " (6 per triangle)");
  if (!d.corner_tangents.empty() && d.corner_tangents.size() != 12 * nt)
    throw Error(what + ": corner tangents hold " + std::to_string(d.corner_tangents.size()) + " floats, expected " +
                std::to_string(12 * nt) + " (12 per triangle: 3 corners x tangent and sign)");
  if (!d.material_slots.empty() && d.material_slots.size() != nt)
    throw Error(what + ": material slots hold " + std::to_string(d.material_slots.size()) + " entries, expected " +
                std::to_string(nt) + " (1 per triangle)");

  RenderMesh m;
  m.name = d.name;
  m.positions.resize(nv + 1);
  Vec3d lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3 p{d.positions[3 * i], d.positions[3 * i + 1], d.positions[3 * i + 2]};
    if (!is_finite(p)) throw Error(what + ": vertex " + std::to_string(i) + " has a non-finite position");
    lo = min(lo, Vec3d(p));
    hi = max(hi, Vec3d(p));
  }
  // Store the mesh around its own centre (in double, then float): small coordinates
  // make Embree's robust test watertight at vertices too, far from the origin.
  m.centre = nv ? (lo + hi) * 0.5 : Vec3d(0.0);
  for (std::size_t i = 0; i < nv; ++i)
    m.positions[i] = Vec3(Vec3d(d.positions[3 * i], d.positions[3 * i + 1], d.positions[3 * i + 2]) - m.centre);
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
  if (keep_generated) {
    // Blender's texture space, or its automatic one (the bounding box) when not given;
    // Cycles' generated coordinates are (co - location) / (2 size) + 0.5, 0 on an axis of size 0.
    Vec3d location = m.centre, size = (hi - lo) * 0.5;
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
  if (keep_uvs && !d.corner_uvs.empty()) {
    m.corner_uvs = d.corner_uvs;
    for (float& v : m.corner_uvs)
      if (!std::isfinite(v)) v = 0;
  }
  if (keep_tangents) {
    if (d.corner_tangents.empty() || d.corner_uvs.empty()) {
      warnings.push_back(what + ": a tangent-space normal map or UV-map tangent needs UVs and tangents; it has " +
                         std::string(d.corner_uvs.empty() ? "no UV map" : "no tangents") +
                         ", so the map (or the anisotropy's direction) is ignored there");
    } else {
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
  }
  if (!d.material_slots.empty()) {
    bool any_nonzero = false;
    for (std::uint32_t s : d.material_slots) any_nonzero |= s != 0;
    if (any_nonzero) m.material_slots = d.material_slots;
  }

  // Keep corner normals only where they differ from the face normal: a flat-shaded
  // mesh needs none (model only what the scene needs). repair_mesh() has already
  // dropped zero-area triangles and replaced every unusable corner normal.
  if (!d.corner_normals.empty()) {
    bool smooth = false;
    for (std::size_t t = 0; t < nt && !smooth; ++t) {
      const auto& tri = m.triangles[t];
      const Vec3 c = triangle_normal(m.positions[tri[1]] - m.positions[tri[0]], m.positions[tri[2]] - m.positions[tri[0]]);
      for (int k = 0; k < 3; ++k) {
        const float* n = &d.corner_normals[9 * t + 3 * k];
        const Vec3 cn{n[0], n[1], n[2]};
        if (dot(cn, c) < 0.99999f * length(cn)) smooth = true;
      }
    }
    if (smooth) {
      m.corner_normals.resize(3 * nt);
      for (std::size_t i = 0; i < 3 * nt; ++i)
        m.corner_normals[i] =
            pack_unit_vector({d.corner_normals[3 * i], d.corner_normals[3 * i + 1], d.corner_normals[3 * i + 2]});
      m.valid_reflection = shading_normals == ShadingNormals::ValidReflection;
      if (shading_normals == ShadingNormals::Consistent)
        m.normal_alphas = compute_consistent_normal_alphas(m.positions, nv, m.triangles, m.corner_normals);
    }
  }
  return m;
}

}  // namespace

RenderScene::RenderScene(const SceneDesc& desc, const FilmDesc& film, const RenderSettings& settings,
                         std::vector<std::string>& warnings)
    : world_offset_(Camera::position(desc.camera)),
      camera_(desc.camera, film, world_offset_),
      background_(to_rgb(desc.world.background)),
      accel_(settings.threads,
             settings.watertight_intersection ? TriangleTest::Watertight : TriangleTest::Embree) {
  if (!is_finite(background_) || background_.x < 0 || background_.y < 0 || background_.z < 0)
    throw Error("world: the background colour must be finite and not negative");

  // Materials: [0] is the default grey diffuse, as Blender uses for objects without one.
  const auto make_material = [](const std::vector<ClosureDesc>& closures, const Rgb& emission, float pass_index) {
    RenderMaterial m;
    for (std::uint32_t i = 0; i < closures.size(); ++i)
      for (const TextureBinding& b : closures[i].textures) {
        m.textures.push_back({i, b});
        m.textured_weights |= b.input == ClosureInput::Weight || b.input == ClosureInput::WeightComplement;
      }
    m.bsdf = build_bsdf(closures);
    // Glossy and transmitting materials are rebuilt blurred by Filter Glossy.
    if (m.textured() || m.bsdf.has_reflection_lobes() || m.bsdf.has_transmission_lobes()) {
      m.closures = closures;
      for (ClosureDesc& c : m.closures) c.textures.clear();
    }
    for (const ClosureDesc& c : closures)
      if (c.type == ClosureType::Transparent)
        m.transparency += max(rgb_product(c.weight, c.color), Rgb(0.0f));
      else if (c.type == ClosureType::Holdout)
        m.holdout += max(rgb_product(c.weight, c.color), Rgb(0.0f));
    m.emission = emission;
    m.pass_index = pass_index;
    for (int i = 0; i < m.bsdf.size(); ++i) m.has_dielectric |= m.bsdf.closure(i).dielectric;
    m.diffuse_color = m.bsdf.diffuse_color();
    m.glossy_color = m.bsdf.glossy_color();
    m.transmission_color = m.bsdf.transmission_color();
    return m;
  };
  const auto lambert = [](const Color3& c) {
    ClosureDesc d;
    d.type = ClosureType::Diffuse;
    d.roughness = 0;
    d.color = {std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f), std::clamp(c.b, 0.0f, 1.0f)};
    return std::vector<ClosureDesc>{d};
  };
  materials_.push_back(make_material(lambert({0.8f, 0.8f, 0.8f}), Rgb(0.0f), 0.0f));
  for (const MaterialDesc& md : desc.materials) {
    const Rgb albedo = to_rgb(md.base_color), emission = to_rgb(md.emission);
    if (!is_finite(albedo) || !is_finite(emission))
      throw Error("material " + quoted(md.name) + ": a colour is not finite");
    for (const ClosureDesc& c : md.closures) {
      const float values[] = {c.weight.r, c.weight.g, c.weight.b, c.color.r, c.color.g, c.color.b, c.roughness,
                              c.ior, c.anisotropic, c.metallic, c.specular, c.specular_tint, c.sheen, c.sheen_tint,
                              c.clearcoat, c.clearcoat_roughness, c.transmission, c.transmission_roughness,
                              c.subsurface, c.subsurface_color.r, c.subsurface_color.g, c.subsurface_color.b};
      for (float v : values)
        if (!std::isfinite(v)) throw Error("material " + quoted(md.name) + ": a BSDF input is not finite");
    }
    // Cycles takes an IOR below 1e-5 as 1e-5, and so do the BSDFs (bsdf/bsdf.cpp).
    if (std::any_of(md.closures.begin(), md.closures.end(), [](const ClosureDesc& c) {
          const bool refracts = c.type == ClosureType::Glass || c.type == ClosureType::Refraction ||
                                c.type == ClosureType::Principled;
          return refracts && c.ior < 1e-5f;
        }))
      warnings.push_back("material " + quoted(md.name) + ": an IOR below 0.00001 is used as 0.00001, as in Cycles");
    for (const ClosureDesc& c : md.closures)
      for (const TextureBinding& b : c.textures)
        if (b.texture >= desc.textures.size())
          throw Error("material " + quoted(md.name) + ": a BSDF input uses texture " + std::to_string(b.texture) +
                      " but the scene has " + std::to_string(desc.textures.size()) + " textures");
    const NormalMapDesc& nm = md.normal_map;
    if (nm.texture >= 0 && std::size_t(nm.texture) >= desc.textures.size())
      throw Error("material " + quoted(md.name) + ": its normal map uses texture " + std::to_string(nm.texture) +
                  " but the scene has " + std::to_string(desc.textures.size()) + " textures");
    if (!std::isfinite(nm.strength)) throw Error("material " + quoted(md.name) + ": normal map strength is not finite");
    if (md.closures.size() > kMaxTexturedClosures && !md.closures.empty() &&
        std::any_of(md.closures.begin(), md.closures.end(), [](const ClosureDesc& c) { return !c.textures.empty(); }))
      throw Error("material " + quoted(md.name) + ": a textured material may have at most " +
                  std::to_string(kMaxTexturedClosures) + " BSDF nodes");
    RenderMaterial m = make_material(md.closures.empty() ? lambert(md.base_color) : md.closures,
                                     max(emission, Rgb(0.0f)), float(md.pass_index));
    m.normal_map = nm;
    m.normal_map.strength = std::max(nm.strength, 0.0f);
    // A tangent only where some closure's roughness depends on direction.
    if (std::any_of(md.closures.begin(), md.closures.end(), [](const ClosureDesc& c) {
          return (c.type == ClosureType::Principled || c.type == ClosureType::Anisotropic) && c.anisotropic != 0;
        }))
      m.tangent = md.tangent == TangentSource::None ? TangentSource::RadialZ : md.tangent;
    if (nm.texture >= 0 && !m.textured()) m.closures = md.closures.empty() ? lambert(md.base_color) : md.closures;
    materials_.push_back(std::move(m));
  }

  // Per-mesh data only where a material on one of its instances reads it.
  bool uv_pass = false;
  for (const PassRequest& p : settings.passes) uv_pass |= p.type == PassType::UV;
  std::vector<char> mesh_uvs(desc.meshes.size(), uv_pass), mesh_tangents(desc.meshes.size(), 0),
      mesh_generated(desc.meshes.size(), 0);
  bool any_texture_use = false;
  for (const InstanceDesc& id : desc.instances) {
    if (id.mesh >= desc.meshes.size()) continue;  // reported below
    for (std::uint32_t mat : id.materials) {
      if (mat >= desc.materials.size()) continue;
      const RenderMaterial& m = materials_[mat + 1];
      mesh_uvs[id.mesh] |= m.needs_uvs();
      mesh_tangents[id.mesh] |= m.needs_tangents();
      mesh_generated[id.mesh] |= m.needs_generated();
      any_texture_use |= m.needs_uvs();
    }
  }
  meshes_.reserve(desc.meshes.size());
  for (std::size_t i = 0; i < desc.meshes.size(); ++i) {
    MeshDefects defects;
    defects.mesh = std::uint32_t(i);
    const std::optional<MeshDesc> repaired = repair_mesh(desc.meshes[i], defects);
    if (defects.any()) mesh_defects_.push_back(defects);
    meshes_.push_back(convert_mesh(repaired ? *repaired : desc.meshes[i], mesh_uvs[i], mesh_tangents[i],
                                   mesh_generated[i], settings.shading_normals, warnings));
  }
  if (any_texture_use) {
    // Normal maps are read at the finest level (scene/surface_point.cpp), unfiltered.
    std::vector<bool> finest_level_reads(desc.textures.size(), false);
    for (const RenderMaterial& m : materials_)
      if (m.normal_map.texture >= 0 && std::size_t(m.normal_map.texture) < desc.textures.size())
        finest_level_reads[std::size_t(m.normal_map.texture)] = true;
    // Colour inputs are read over the pixel's footprint (scene/shading.cpp).
    std::vector<bool> filtered_reads(desc.textures.size(), false);
    for (const RenderMaterial& m : materials_)
      for (const MaterialTexture& t : m.textures)
        if (t.binding.texture < desc.textures.size()) filtered_reads[t.binding.texture] = true;
    for (std::size_t t = 0; t < desc.textures.size(); ++t)  // a UDIM image reads its tiles
      for (const auto& tile : desc.textures[t].udim_tiles)
        if (tile.second < desc.textures.size()) {
          if (finest_level_reads[t]) finest_level_reads[tile.second] = true;
          if (filtered_reads[t]) filtered_reads[tile.second] = true;
        }
    textures_ = TextureSet(desc.textures, desc.color_config, warnings, finest_level_reads, filtered_reads);
  }

  // Instances: camera-relative transforms (translate in double, then round to float).
  std::vector<EmissiveTriangle> emitters;
  instances_.reserve(desc.instances.size());
  for (std::size_t i = 0; i < desc.instances.size(); ++i) {
    const InstanceDesc& id = desc.instances[i];
    const std::string what = "object " + quoted(id.name);
    if (id.mesh >= meshes_.size())
      throw Error(what + ": uses mesh " + std::to_string(id.mesh) + " but the scene has " +
                  std::to_string(meshes_.size()) + " meshes");
    if (!is_finite_matrix(id.object_to_world)) throw Error(what + ": its matrix has a non-finite entry");
    if (!is_affine_matrix(id.object_to_world)) throw Error(what + ": its matrix is not affine (last row not 0 0 0 1)");
    RenderInstance inst;
    inst.name = id.name;
    inst.mesh = id.mesh;
    Affined m = Affined::from_matrix(id.object_to_world);
    m.translate(m.vector(meshes_[id.mesh].centre));  // the mesh is stored around its centre
    m.translate(-world_offset_);
    inst.to_world = Affine::from(m);
    inst.normal_to_world = Affine::from(shading_normal_matrix(m));
    inst.negative_scale = m.determinant3() < 0;
    inst.pass_index = float(id.pass_index);
    inst.visibility = id.visibility;
    inst.is_holdout = id.is_holdout;
    features_.has_holdout |= id.is_holdout;
    inst.is_shadow_catcher = id.is_shadow_catcher;
    features_.has_shadow_catcher |= id.is_shadow_catcher;
    for (const float offset : {id.shadow_terminator_geometry_offset, id.shadow_terminator_offset})
      if (!(offset >= 0.0f && offset <= 1.0f))
        throw Error(what + ": shadow terminator offsets must be in [0, 1]");
    if (!meshes_[id.mesh].corner_normals.empty()) {  // flat meshes have no terminator to hide
      inst.terminator_cutoff = id.shadow_terminator_geometry_offset;
      inst.terminator_frequency = terminator_frequency(id.shadow_terminator_offset);
    }
    inst.material_offset = std::uint32_t(material_map_.size());
    for (std::uint32_t mat : id.materials) {
      if (mat >= desc.materials.size())
        throw Error(what + ": uses material " + std::to_string(mat) + " but the scene has " +
                    std::to_string(desc.materials.size()) + " materials");
      material_map_.push_back(mat + 1);
    }
    inst.material_count = std::uint32_t(id.materials.size());
    instances_.push_back(inst);

    // Emissive triangles, in world space, for next-event estimation, and the way back
    // from a hit triangle to its emitter for the BSDF-hit side of MIS.
    const RenderMesh& mesh = meshes_[inst.mesh];
    emitter_offset_.push_back(LightTree::kNone);
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      const RenderMaterial& mat = material_of(inst, t);
      if (is_black(mat.emission)) continue;
      if (emitter_offset_.back() == LightTree::kNone) {
        emitter_offset_.back() = std::uint32_t(triangle_emitter_.size());
        triangle_emitter_.resize(triangle_emitter_.size() + mesh.triangles.size(), LightTree::kNone);
      }
      const auto& tri = mesh.triangles[t];
      const Vec3 p0 = inst.to_world.point(mesh.positions[tri[0]]);
      const Vec3 e1 = inst.to_world.point(mesh.positions[tri[1]]) - p0;
      const Vec3 e2 = inst.to_world.point(mesh.positions[tri[2]]) - p0;
      const float area = float(triangle_area(e1, e2));  // +inf past float's range: not sampled
      if (!(area > 0) || !std::isfinite(area)) continue;
      triangle_emitter_[emitter_offset_.back() + t] = std::uint32_t(emitters.size());  // lamps are added below
      emitters.push_back({p0, e1, e2, mat.emission, area, inst.visibility, inst.is_shadow_catcher});
    }
  }

  for (const MeshDesc& md : desc.meshes)
    if (md.triangles.empty()) warnings.push_back("mesh " + quoted(md.name) + ": has no triangles");

  // Lamps, then the light sampler over lamps and emissive triangles.
  std::vector<Light> lights;
  for (const LightDesc& ld : desc.lights) {
    Light l = make_light(ld, world_offset_);
    if (luminance(l.emission) <= 0) {
      warnings.push_back("light " + quoted(ld.name) + ": emits no light (zero power or size); skipped");
      continue;
    }
    lights.push_back(std::move(l));
  }

  // BVH.
  for (const RenderMesh& m : meshes_)
    accel_.add_mesh({m.positions.data(), m.vertex_count(), m.triangles.data(), m.triangles.size()});
  // A mesh only one object uses goes into the top-level BVH in world space: rays then
  // traverse one BVH instead of two and skip the per-instance ray transform. Its
  // vertices are transformed by the very float operations hit points are rebuilt with
  // (make_surface_point, emissive triangles: to_world.point), so the traced triangle
  // and the rebuilt one are the same bit for bit.
  // An object scaled to (nearly) zero along an axis goes there too: Embree could not
  // move rays into its space.
  std::vector<std::uint32_t> mesh_users(meshes_.size(), 0);
  for (const RenderInstance& inst : instances_) ++mesh_users[inst.mesh];
  accel_.set_ray_reach(ray_reach(meshes_, instances_, camera_));
  flattened_positions_.resize(instances_.size());
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    const RenderInstance& inst = instances_[i];
    const RenderMesh& m = meshes_[inst.mesh];
    const bool alone = settings.flatten_meshes && mesh_users[inst.mesh] == 1;
    if (!alone && EmbreeScene::can_instance(inst.to_world, accel_.ray_reach())) {
      accel_.add_instance(inst.mesh, inst.to_world, object_mask(inst.visibility, inst.is_shadow_catcher));
      continue;
    }
    std::vector<Vec3>& world = flattened_positions_[i];
    world.resize(m.positions.size());  // the padding element stays zero
    for (std::size_t v = 0; v < m.vertex_count(); ++v) world[v] = inst.to_world.point(m.positions[v]);
    accel_.add_world_mesh({world.data(), m.vertex_count(), m.triangles.data(), m.triangles.size()},
                          object_mask(inst.visibility, inst.is_shadow_catcher));
  }
  accel_.commit();

  // Scene radius around the camera (the sun's selection weight needs one).
  float radius = 1.0f;
  for (const RenderInstance& inst : instances_) {
    const RenderMesh& mesh = meshes_[inst.mesh];
    for (std::size_t v = 0; v < mesh.vertex_count(); v += std::max<std::size_t>(1, mesh.vertex_count() / 64))
      radius = std::max(radius, length(inst.to_world.point(mesh.positions[v])));
  }

  // Emitter indices count the lamps first.
  for (std::uint32_t& e : triangle_emitter_)
    if (e != LightTree::kNone) e += std::uint32_t(lights.size());
  lights_ = LightSampler(std::move(lights), std::move(emitters), radius, settings.light_sampling);
  texture_footprint_scale_ = std::max(0.125f, 1.0f / std::sqrt(float(std::max<std::uint32_t>(1, settings.samples))));
  features_.has_lights = !lights_.empty();
  features_.has_intersectable_lights = !lights_.intersectable().empty();
  features_.has_distant_lights = !lights_.distant().empty();
  features_.has_emissive_triangles = !lights_.triangles().empty();
  features_.has_background = !is_black(background_);
  for (const RenderMaterial& m : materials_) {
    features_.has_transparency |= !is_black(m.transparency);
    features_.has_holdout |= !is_black(m.holdout);
  }
  for (const RenderMaterial& m : materials_) {
    features_.has_surface_detail |= m.textured() || m.normal_map.texture >= 0 || m.tangent != TangentSource::None;
    features_.has_dielectrics |= m.has_dielectric;
  }
}

const RenderMaterial& RenderScene::material_of(const RenderInstance& inst, std::uint32_t primitive) const {
  if (inst.material_count == 0) return materials_[0];
  const RenderMesh& mesh = meshes_[inst.mesh];
  std::uint32_t slot = mesh.material_slots.empty() ? 0 : mesh.material_slots[primitive];
  slot = std::min(slot, inst.material_count - 1);  // as Blender: past the last slot, the last one
  return materials_[material_map_[inst.material_offset + slot]];
}

std::size_t RenderScene::bvh_memory_bytes() const {
  std::size_t bytes = accel_.memory_bytes();
  for (const std::vector<Vec3>& w : flattened_positions_) bytes += w.capacity() * sizeof(Vec3);
  return bytes;
}

std::size_t RenderScene::memory_bytes() const {
  std::size_t bytes = bvh_memory_bytes() + lights_.memory_bytes() + textures_.memory_bytes();
  for (const RenderMesh& m : meshes_)
    bytes += m.positions.capacity() * sizeof(Vec3) + m.triangles.capacity() * sizeof(m.triangles[0]) +
             m.corner_normals.capacity() * sizeof(std::uint32_t) + m.material_slots.capacity() * sizeof(std::uint32_t) +
             m.corner_uvs.capacity() * sizeof(float) + m.corner_tangents.capacity() * sizeof(std::uint32_t) +
             m.tangent_signs.capacity() + m.normal_alphas.alphas.capacity() * sizeof(std::uint16_t);
  bytes += (emitter_offset_.capacity() + triangle_emitter_.capacity()) * sizeof(std::uint32_t);
  bytes += instances_.capacity() * sizeof(RenderInstance) + material_map_.capacity() * sizeof(std::uint32_t) +
           materials_.capacity() * sizeof(RenderMaterial);
  return bytes;
}

std::size_t RenderScene::peak_memory_bytes() const {
  return memory_bytes() - accel_.memory_bytes() + accel_.peak_memory_bytes();
}

}  // namespace strata
