// commit(): from the add-on's description to the render-time scene (see
// scene/render_scene.h), step by step: materials, meshes and textures, instances and
// their emissive triangles, lamps, the BVH, the light sampler, the feature bits.
// Every check names the object, so a user can find it.
#include "strata/scene/render_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "strata/core/error.h"
#include "strata/math/triangle.h"
#include "strata/scene/mesh_repair.h"
#include "strata/scene/program_emitter.h"
#include "strata/scene/shadow_terminator.h"
#include "shader/nodes/hash.h"

namespace strata {

namespace {

/// Cycles' worldtondc: Cycles' camera space (`world_to_camera`) to the frame's
/// normalised coordinates ((0, 0) bottom left, (1, 1) top right), projective for a
/// perspective camera (x / z at unit distance), as a row-major 4 x 4.
std::array<float, 16> frame_ndc_transform(const CameraDesc& c, const Affined& world_to_camera) {
  const double sx = 0.5 / c.half_width, sy = 0.5 / c.half_height;
  const double ox = (c.half_width - c.shift_x) * sx, oy = (c.half_height - c.shift_y) * sy;
  const bool persp = c.projection == Projection::Perspective;
  // Camera space to NDC: x' = sx x + ox w', with w' = z (perspective) or 1.
  const double proj[16] = {sx, 0, persp ? ox : 0.0, persp ? 0.0 : ox, 0, sy, persp ? oy : 0.0, persp ? 0.0 : oy,
                           0,  0, 0,              0,              0, 0,  persp ? 1.0 : 0.0, persp ? 0.0 : 1.0};
  std::array<float, 16> out{};
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) {
      double v = proj[4 * r + 3] * (k == 3 ? 1.0 : 0.0);
      for (int j = 0; j < 3; ++j) v += proj[4 * r + j] * world_to_camera.m[std::size_t(4 * j + k)];
      out[std::size_t(4 * r + k)] = float(v);
    }
  return out;
}


std::string quoted(const std::string& s) { return "'" + s + "'"; }

Rgb to_rgb(const Color3& c) { return {c.r, c.g, c.b}; }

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

/// What the scene reads of each mesh (the materials on its instances, and the UV
/// pass), and whether any material reads a texture.
struct SceneReads {
  std::vector<MeshReads> meshes;
  bool textures = false;
};

SceneReads scene_reads(const SceneDesc& desc, const std::vector<RenderMaterial>& materials,
                       const RenderSettings& settings) {
  bool uv_pass = false;
  for (const PassRequest& p : settings.passes) uv_pass |= p.type == PassType::UV;
  SceneReads reads;
  reads.meshes.assign(desc.meshes.size(), MeshReads{uv_pass, false, false});
  for (const InstanceDesc& id : desc.instances) {
    if (id.mesh >= desc.meshes.size()) continue;  // reported with the instances
    for (std::uint32_t mat : id.materials) {
      if (mat >= desc.materials.size()) continue;
      const RenderMaterial& m = materials[mat + 1];
      MeshReads& r = reads.meshes[id.mesh];
      r.uvs |= m.needs_uvs();
      r.tangents |= m.needs_tangents();
      r.generated |= m.needs_generated();
      reads.textures |= m.needs_uvs();
    }
  }
  return reads;
}

/// The scene's textures, each prepared for how the materials read it (programs: see
/// image_reads): normal maps at
/// the finest level, unfiltered (scene/surface_point.cpp), colour inputs over the
/// pixel's footprint (scene/shading.cpp); a UDIM image's tiles as the image.
TextureSet load_textures(const SceneDesc& desc, const std::vector<RenderMaterial>& materials,
                         std::vector<std::string>& warnings) {
  const std::size_t count = desc.textures.size();
  std::vector<bool> finest_level_reads(count, false), filtered_reads(count, false);
  for (const RenderMaterial& m : materials)
    if (m.normal_map.texture >= 0 && std::size_t(m.normal_map.texture) < count)
      finest_level_reads[std::size_t(m.normal_map.texture)] = true;
  for (const RenderMaterial& m : materials)
    for (const MaterialTexture& t : m.textures)
      if (t.binding.texture < count) filtered_reads[t.binding.texture] = true;
  for (const RenderMaterial& m : materials)
    if (m.program)
      for (const ShaderImageRead& read : image_reads(*m.program))
        if (read.texture < count) (read.filtered ? filtered_reads : finest_level_reads)[read.texture] = true;
  for (std::size_t t = 0; t < count; ++t)
    for (const auto& tile : desc.textures[t].udim_tiles)
      if (tile.second < count) {
        if (finest_level_reads[t]) finest_level_reads[tile.second] = true;
        if (filtered_reads[t]) filtered_reads[tile.second] = true;
      }
  return TextureSet(desc.textures, desc.color_config, warnings, finest_level_reads, filtered_reads);
}

void warn_of_empty_meshes(const SceneDesc& desc, std::vector<std::string>& warnings) {
  for (const MeshDesc& md : desc.meshes)
    if (md.triangles.empty()) warnings.push_back("mesh " + quoted(md.name) + ": has no triangles");
}

std::vector<Light> make_lamps(const SceneDesc& desc, const Vec3d& world_offset, std::vector<std::string>& warnings) {
  std::vector<Light> lamps;
  for (const LightDesc& ld : desc.lights) {
    Light l = make_light(ld, world_offset);
    if (luminance(l.emission) <= 0) {
      warnings.push_back("light " + quoted(ld.name) + ": emits no light (zero power or size); skipped");
      continue;
    }
    lamps.push_back(std::move(l));
  }
  return lamps;
}

/// The scene's radius around the camera, from a sample of every object's vertices
/// (the sun's selection weight needs one).
float scene_radius(const std::vector<RenderMesh>& meshes, const std::vector<RenderInstance>& instances) {
  float radius = 1.0f;
  for (const RenderInstance& inst : instances) {
    const RenderMesh& mesh = meshes[inst.mesh];
    for (std::size_t v = 0; v < mesh.vertex_count(); v += std::max<std::size_t>(1, mesh.vertex_count() / 64))
      radius = std::max(radius, length(inst.to_world.point(mesh.positions[v])));
  }
  return radius;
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
  // Cycles' camera space looks along +z: Blender's camera matrix with its z axis negated.
  Affined camera = Affined::from_matrix(desc.camera.camera_to_world);
  for (int row = 0; row < 3; ++row) camera.m[4 * row + 2] = -camera.m[4 * row + 2];
  camera_to_world_ = Affine::from(camera);
  world_to_camera_ = Affine::from(camera.inverse());
  world_to_ndc_ = frame_ndc_transform(desc.camera, camera.inverse());
  add_materials(desc, warnings);
  add_meshes_and_textures(desc, settings, warnings);
  std::vector<EmissiveTriangle> emitters = add_instances(desc);
  warn_of_empty_meshes(desc, warnings);
  std::vector<Light> lamps = make_lamps(desc, world_offset_, warnings);
  build_bvh(settings);
  build_light_sampler(std::move(lamps), std::move(emitters), settings);
  texture_footprint_scale_ = std::max(0.125f, 1.0f / std::sqrt(float(std::max<std::uint32_t>(1, settings.samples))));
  derive_features();
}

/// [0] is the default grey diffuse, as Blender uses for objects without a material.
void RenderScene::add_materials(const SceneDesc& desc, std::vector<std::string>& warnings) {
  materials_.push_back(default_material());
  for (const MaterialDesc& md : desc.materials)
    materials_.push_back(convert_material(md, desc.textures.size(), warnings));
}

void RenderScene::add_meshes_and_textures(const SceneDesc& desc, const RenderSettings& settings,
                                          std::vector<std::string>& warnings) {
  const SceneReads reads = scene_reads(desc, materials_, settings);
  meshes_.reserve(desc.meshes.size());
  for (std::size_t i = 0; i < desc.meshes.size(); ++i) {
    MeshDefects defects;
    defects.mesh = std::uint32_t(i);
    const std::optional<MeshDesc> repaired = repair_mesh(desc.meshes[i], defects);
    if (defects.any()) mesh_defects_.push_back(defects);
    meshes_.push_back(
        convert_mesh(repaired ? *repaired : desc.meshes[i], reads.meshes[i], settings.shading_normals, warnings));
  }
  if (reads.textures) textures_ = load_textures(desc, materials_, warnings);
}

std::vector<EmissiveTriangle> RenderScene::add_instances(const SceneDesc& desc) {
  std::vector<EmissiveTriangle> emitters;
  instances_.reserve(desc.instances.size());
  for (const InstanceDesc& id : desc.instances) {
    instances_.push_back(make_instance(id, desc.materials.size()));
    add_emissive_triangles(std::uint32_t(instances_.size() - 1), emitters);
  }
  return emitters;
}

/// Camera-relative transforms: translated in double, then rounded to float.
/// Cycles' object random number: an instance's random id, or for an object of its own
/// hash_uint2(hash_string(name), 0), over the 32-bit range.
float object_random(const InstanceDesc& id) {
  std::uint32_t h = 0;
  for (const unsigned char c : id.name) h = h * 37u + c;
  const std::uint32_t random_id = id.random_id ? *id.random_id : shader::hash_uint2(h, 0);
  return float(random_id) * (1.0f / float(0xFFFFFFFFu));
}

RenderInstance RenderScene::make_instance(const InstanceDesc& id, std::size_t scene_materials) {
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
  inst.is_shadow_catcher = id.is_shadow_catcher;
  inst.object_to_world = Affine::from(Affined::from_matrix(id.object_to_world));
  inst.world_to_object = Affine::from(Affined::from_matrix(id.object_to_world).inverse());
  inst.color = Vec3(id.color[0], id.color[1], id.color[2]);
  inst.alpha = id.color[3];
  inst.random = object_random(id);
  for (const float offset : {id.shadow_terminator_geometry_offset, id.shadow_terminator_offset})
    if (!(offset >= 0.0f && offset <= 1.0f)) throw Error(what + ": shadow terminator offsets must be in [0, 1]");
  if (!meshes_[id.mesh].corner_normals.empty()) {  // flat meshes have no terminator to hide
    inst.terminator_cutoff = id.shadow_terminator_geometry_offset;
    inst.terminator_frequency = terminator_frequency(id.shadow_terminator_offset);
  }
  inst.material_offset = std::uint32_t(material_map_.size());
  for (std::uint32_t mat : id.materials) {
    if (mat >= scene_materials)
      throw Error(what + ": uses material " + std::to_string(mat) + " but the scene has " +
                  std::to_string(scene_materials) + " materials");
    material_map_.push_back(mat + 1);
  }
  inst.material_count = std::uint32_t(id.materials.size());
  return inst;
}

/// Emissive triangles, in world space, for next-event estimation, and the way back
/// from a hit triangle to its emitter for the BSDF-hit side of MIS. A programmed
/// emission's radiance is estimated once the scene can be shaded (build_light_sampler).
void RenderScene::add_emissive_triangles(std::uint32_t instance, std::vector<EmissiveTriangle>& emitters) {
  const RenderInstance& inst = instances_[instance];
  const RenderMesh& mesh = meshes_[inst.mesh];
  emitter_offset_.push_back(LightTree::kNone);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const RenderMaterial& mat = material_of(inst, t);
    const bool programmed = has_programmed_emission(mat) && program_emitters_enabled();
    if (is_black(mat.emission) && !programmed) continue;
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
    triangle_emitter_[emitter_offset_.back() + t] = std::uint32_t(emitters.size());  // the lamps come first, later
    emitters.push_back({p0, e1, e2, mat.emission, area, inst.visibility, inst.is_shadow_catcher, programmed, instance, t});
  }
}

/// A mesh only one object uses goes into the top-level BVH in world space: rays then
/// traverse one BVH instead of two and skip the per-instance ray transform. So does
/// an object scaled to (nearly) zero along an axis: Embree could not move rays into
/// its space.
void RenderScene::build_bvh(const RenderSettings& settings) {
  for (const RenderMesh& m : meshes_)
    accel_.add_mesh({m.positions.data(), m.vertex_count(), m.triangles.data(), m.triangles.size()});
  std::vector<std::uint32_t> mesh_users(meshes_.size(), 0);
  for (const RenderInstance& inst : instances_) ++mesh_users[inst.mesh];
  accel_.set_ray_reach(ray_reach(meshes_, instances_, camera_));
  flattened_positions_.resize(instances_.size());
  for (std::uint32_t i = 0; i < instances_.size(); ++i) {
    const RenderInstance& inst = instances_[i];
    const bool alone = settings.flatten_meshes && mesh_users[inst.mesh] == 1;
    if (!alone && EmbreeScene::can_instance(inst.to_world, accel_.ray_reach()))
      accel_.add_instance(inst.mesh, inst.to_world, object_mask(inst.visibility, inst.is_shadow_catcher));
    else
      add_flattened(i);
  }
  accel_.commit();
}

/// Its vertices are transformed by the very float operations hit points are rebuilt
/// with (make_surface_point, emissive triangles: to_world.point), so the traced
/// triangle and the rebuilt one are the same bit for bit.
void RenderScene::add_flattened(std::uint32_t instance) {
  const RenderInstance& inst = instances_[instance];
  const RenderMesh& m = meshes_[inst.mesh];
  std::vector<Vec3>& world = flattened_positions_[instance];
  world.resize(m.positions.size());  // the padding element stays zero
  for (std::size_t v = 0; v < m.vertex_count(); ++v) world[v] = inst.to_world.point(m.positions[v]);
  accel_.add_world_mesh({world.data(), m.vertex_count(), m.triangles.data(), m.triangles.size()},
                        object_mask(inst.visibility, inst.is_shadow_catcher));
}

/// Emitter indices count the lamps first, then the emissive triangles.
void RenderScene::build_light_sampler(std::vector<Light> lamps, std::vector<EmissiveTriangle> emitters,
                                      const RenderSettings& settings) {
  estimate_programmed_radiance(*this, emitters);
  const float radius = scene_radius(meshes_, instances_);
  for (std::uint32_t& e : triangle_emitter_)
    if (e != LightTree::kNone) e += std::uint32_t(lamps.size());
  lights_ = LightSampler(std::move(lamps), std::move(emitters), radius, settings.light_sampling);
}

void RenderScene::derive_features() {
  features_.has_lights = !lights_.empty();
  features_.has_intersectable_lights = !lights_.intersectable().empty();
  features_.has_distant_lights = !lights_.distant().empty();
  features_.has_emissive_triangles = !lights_.triangles().empty();
  features_.has_background = !is_black(background_);
  for (const RenderInstance& inst : instances_) {
    features_.has_holdout |= inst.is_holdout;
    features_.has_shadow_catcher |= inst.is_shadow_catcher;
  }
  for (const RenderMaterial& m : materials_) {
    features_.has_transparency |= !is_black(m.transparency);
    features_.has_holdout |= !is_black(m.holdout);
    features_.has_surface_detail |=
        m.textured() || m.normal_map.texture >= 0 || m.tangent != TangentSource::None || m.program != nullptr;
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
  for (const RenderMesh& m : meshes_) bytes += m.memory_bytes();
  bytes += (emitter_offset_.capacity() + triangle_emitter_.capacity()) * sizeof(std::uint32_t);
  bytes += instances_.capacity() * sizeof(RenderInstance) + material_map_.capacity() * sizeof(std::uint32_t) +
           materials_.capacity() * sizeof(RenderMaterial);
  return bytes;
}

std::size_t RenderScene::peak_memory_bytes() const {
  return memory_bytes() - accel_.memory_bytes() + accel_.peak_memory_bytes();
}

}  // namespace strata
