// Python view of strata::SceneDesc: the add-on fills it mesh by mesh, instance by
// instance. Buffers go through buffer_views.h (one copy into the core's vectors);
// every argument is validated here, so a malformed export raises TypeError or
// ValueError naming the mesh, object, material or light instead of reaching the core.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "bindings.h"
#include "buffer_views.h"
#include "closure_bindings.h"
#include "shader_graph_bindings.h"
#include "strata/scene/scene_desc.h"
#include "strata/shader/shader_program.h"
#include "strata/scene/vertex_normals.h"

namespace strata::bindings {

namespace {

using namespace pybind11::literals;

constexpr double kInf = INFINITY;

std::string light_type_name(LightType t) {
  switch (t) {
    case LightType::Point: return "POINT";
    case LightType::Spot: return "SPOT";
    case LightType::Sun: return "SUN";
    case LightType::Area: return "AREA";
  }
  return "?";
}

std::string area_shape_name(AreaShape s) {
  switch (s) {
    case AreaShape::Square: return "SQUARE";
    case AreaShape::Rectangle: return "RECTANGLE";
    case AreaShape::Disk: return "DISK";
    case AreaShape::Ellipse: return "ELLIPSE";
  }
  return "?";
}

py::tuple matrix_tuple(const Matrix4d& m) {
  py::tuple rows(4);
  for (int r = 0; r < 4; ++r) {
    rows[r] = py::make_tuple(m[4 * r], m[4 * r + 1], m[4 * r + 2], m[4 * r + 3]);
  }
  return rows;
}

py::tuple color_tuple(const Color3& c) { return py::make_tuple(c.r, c.g, c.b); }

template <typename T>
py::array_t<T> array_copy(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(T));
  return a;
}

void check_name(const std::string& name, const char* kind) {
  if (name.empty()) throw py::value_error(std::string(kind) + ": name must not be empty");
}

std::size_t checked_index(std::size_t index, std::size_t size, const char* what) {
  if (index >= size) {
    throw py::index_error(std::string(what) + " index " + std::to_string(index) +
                          " out of range (" + std::to_string(size) + " defined)");
  }
  return index;
}

/// The bytes of a packed file from any buffer (bytes, bytearray, memoryview, numpy),
/// in logical order: a strided or reversed view is gathered through its strides.
std::vector<std::uint8_t> packed_bytes(py::handle data, const std::string& image) {
  if (!PyObject_CheckBuffer(data.ptr()) || py::isinstance<py::str>(data))
    throw py::type_error("image '" + image + "': data must be bytes-like (the packed file)");
  Py_buffer view;
  if (PyObject_GetBuffer(data.ptr(), &view, PyBUF_FULL_RO) != 0) {
    PyErr_Clear();
    throw py::type_error("image '" + image + "': data cannot be read as a buffer");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(view.len));
  const int copied = bytes.empty() ? 0 : PyBuffer_ToContiguous(bytes.data(), &view, view.len, 'C');
  PyBuffer_Release(&view);
  if (copied != 0) {
    PyErr_Clear();
    throw py::type_error("image '" + image + "': data cannot be copied from its buffer");
  }
  if (bytes.empty()) throw py::value_error("image '" + image + "': data (packed file) is empty");
  return bytes;
}

/// Blender's Object > Visibility > Ray Visibility flags as a RayVisibility.
struct RayVisibilityArgs {
  bool camera = true, diffuse = true, glossy = true, transmission = true, volume_scatter = true, shadow = true;

  RayVisibility bits() const {
    return RayVisibility((camera ? kRayCamera : 0) | (diffuse ? kRayDiffuse : 0) | (glossy ? kRayGlossy : 0) |
                         (transmission ? kRayTransmission : 0) | (volume_scatter ? kRayVolumeScatter : 0) |
                         (shadow ? kRayShadow : 0));
  }
};

py::dict visibility_dict(RayVisibility v) {
  return py::dict("visible_camera"_a = bool(v & kRayCamera), "visible_diffuse"_a = bool(v & kRayDiffuse),
                  "visible_glossy"_a = bool(v & kRayGlossy), "visible_transmission"_a = bool(v & kRayTransmission),
                  "visible_volume_scatter"_a = bool(v & kRayVolumeScatter), "visible_shadow"_a = bool(v & kRayShadow));
}

// ---- add_* methods ------------------------------------------------------------

std::size_t add_mesh(SceneDesc& scene, const std::string& name, py::handle positions,
                     py::handle triangles, py::handle corner_normals, py::handle corner_uvs,
                     py::handle material_slots, py::handle corner_tangents, py::handle texture_space,
                     py::handle polygon_corners, py::handle polygon_starts, py::handle smooth_triangles) {
  check_name(name, "mesh");
  MeshDesc mesh;
  mesh.name = name;
  const std::size_t vertices =
      copy_float_buffer(positions, {"mesh", name, "positions"}, {3}, -1, mesh.positions,
                        NonFinite::Keep);  // the core drops their triangles (Session.mesh_defects)
  if (vertices == 0) throw py::value_error("mesh '" + name + "': positions is empty");
  if (vertices > 0xffffffffull) {
    throw py::value_error("mesh '" + name + "': more than 2^32 - 1 vertices");
  }
  const std::size_t tris = copy_index_buffer(triangles, {"mesh", name, "triangles"}, {3}, -1,
                                             vertices, mesh.triangles);
  if (tris == 0) throw py::value_error("mesh '" + name + "': triangles is empty");
  const auto count = static_cast<py::ssize_t>(tris);
  if (!corner_normals.is_none()) {
    copy_float_buffer(corner_normals, {"mesh", name, "corner_normals"}, {3, 3}, count,
                      mesh.corner_normals, NonFinite::Keep);  // the core uses the face normal there
  }
  if (!polygon_corners.is_none() || !polygon_starts.is_none()) {
    if (!corner_normals.is_none() || polygon_corners.is_none() || polygon_starts.is_none())
      throw py::value_error("mesh '" + name + "': polygon_corners and polygon_starts come together, "
                            "instead of corner_normals");
    std::vector<std::uint32_t> corners, starts, smooth;
    copy_index_buffer(polygon_corners, {"mesh", name, "polygon_corners"}, {}, -1, vertices, corners);
    copy_index_buffer(polygon_starts, {"mesh", name, "polygon_starts"}, {}, -1, corners.size() + 1, starts);
    if (!smooth_triangles.is_none())
      copy_index_buffer(smooth_triangles, {"mesh", name, "smooth_triangles"}, {}, count, 2, smooth);
    mesh.corner_normals = smooth_corner_normals(
        mesh.positions, mesh.triangles, vertex_normals(name, mesh.positions, corners, starts), smooth);
  } else if (!smooth_triangles.is_none()) {
    throw py::value_error("mesh '" + name + "': smooth_triangles needs polygon_corners and polygon_starts");
  }
  if (!corner_uvs.is_none()) {
    copy_float_buffer(corner_uvs, {"mesh", name, "corner_uvs"}, {3, 2}, count, mesh.corner_uvs);
  }
  if (!corner_tangents.is_none()) {
    copy_float_buffer(corner_tangents, {"mesh", name, "corner_tangents"}, {3, 4}, count,
                      mesh.corner_tangents);
  }
  if (!material_slots.is_none()) {
    copy_index_buffer(material_slots, {"mesh", name, "material_slots"}, {}, count, 0,
                      mesh.material_slots);
  }
  if (!texture_space.is_none()) {
    std::vector<float> ts;
    copy_float_buffer(texture_space, {"mesh", name, "texture_space"}, {3}, 2, ts);
    for (int k = 0; k < 3; ++k) {
      mesh.texture_space_location[k] = ts[k];
      mesh.texture_space_size[k] = ts[3 + k];
    }
    mesh.has_texture_space = true;
  }
  scene.meshes.push_back(std::move(mesh));
  return scene.meshes.size() - 1;
}

std::size_t add_instance(SceneDesc& scene, const std::string& name, const Integer& mesh_arg,
                         py::handle matrix, py::handle materials, const Integer& pass_index,
                         double shadow_terminator_geometry_offset, double shadow_terminator_offset,
                         bool visible_camera, bool visible_diffuse, bool visible_glossy, bool visible_transmission,
                         bool visible_volume_scatter, bool visible_shadow, bool is_holdout,
                         bool is_shadow_catcher, py::handle color, double alpha, py::handle random_id) {
  check_name(name, "object");
  const std::int64_t mesh = mesh_arg.fits ? mesh_arg.value : -1;
  if (mesh < 0 || static_cast<std::size_t>(mesh) >= scene.meshes.size()) {
    throw py::value_error("object '" + name + "': mesh index " + (mesh_arg.fits ? std::to_string(mesh) : "beyond 64 bits") +
                          " out of range (" + std::to_string(scene.meshes.size()) +
                          " meshes defined)");
  }
  InstanceDesc inst;
  inst.name = name;
  inst.mesh = static_cast<std::uint32_t>(mesh);
  inst.object_to_world = to_matrix(matrix, {"object", name, "matrix"});
  if (!materials.is_none()) {
    inst.materials = to_index_list(materials, {"object", name, "materials"},
                                   scene.materials.size());
  }
  inst.pass_index = int(to_int(pass_index, {"object", name, "pass_index"}, 0, INT32_MAX));
  for (const auto& [value, label] : {std::pair{shadow_terminator_geometry_offset, "shadow_terminator_geometry_offset"},
                                     std::pair{shadow_terminator_offset, "shadow_terminator_offset"}}) {
    if (!(value >= 0.0 && value <= 1.0))
      throw py::value_error("object '" + name + "': " + label + " must be in [0, 1], got " + std::to_string(value));
  }
  inst.shadow_terminator_geometry_offset = static_cast<float>(shadow_terminator_geometry_offset);
  inst.shadow_terminator_offset = static_cast<float>(shadow_terminator_offset);
  inst.visibility = RayVisibilityArgs{visible_camera, visible_diffuse,        visible_glossy,
                                      visible_transmission, visible_volume_scatter, visible_shadow}
                        .bits();
  inst.is_holdout = is_holdout;
  inst.is_shadow_catcher = is_shadow_catcher;
  const Color3 rgb = to_color(color, {"object", name, "color"}, true);
  inst.color = {rgb.r, rgb.g, rgb.b, float(to_finite(py::float_(alpha), {"object", name, "alpha"}, -1e15, 1e15))};
  if (!random_id.is_none()) {
    if (!py::isinstance<py::int_>(random_id)) throw py::type_error("object '" + name + "': random_id must be an int");
    inst.random_id = std::uint32_t(to_int(random_id.cast<Integer>(), {"object", name, "random_id"}, 0, 0xFFFFFFFFll));
  }
  scene.instances.push_back(std::move(inst));
  return scene.instances.size() - 1;
}

std::size_t add_material(SceneDesc& scene, const std::string& name, py::handle base_color,
                         py::handle emission, py::handle closures, const Integer& pass_index,
                         py::handle normal_map, py::handle tangent) {
  check_name(name, "material");
  MaterialDesc mat;
  mat.name = name;
  mat.base_color = to_color(base_color, {"material", name, "base_color"}, false);
  mat.emission = to_color(emission, {"material", name, "emission"}, false);
  mat.closures = to_closures(closures, name, scene.textures.size());
  mat.pass_index = int(to_int(pass_index, {"material", name, "pass_index"}, 0, INT32_MAX));
  if (!normal_map.is_none()) {
    if (!py::isinstance<py::dict>(normal_map))
      throw py::type_error("material '" + name + "': normal_map must be a dict {texture, space, strength}");
    const auto d = py::reinterpret_borrow<py::dict>(normal_map);
    if (!d.contains("texture")) throw py::value_error("material '" + name + "': normal_map needs a 'texture'");
    for (auto [k, v] : d) {
      const std::string key = py::str(k);
      const std::string field_name = "normal_map " + key;
      const FieldName field{"material", name, field_name};
      if (key == "texture") {
        if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v))
          throw py::type_error(field.str() + ": must be an int index");
        const Integer given = v.cast<Integer>();
        const std::int64_t index = given.fits ? given.value : -1;
        if (index < 0 || static_cast<std::size_t>(index) >= scene.textures.size())
          throw py::value_error(field.str() + ": texture index " + (given.fits ? std::to_string(index) : "beyond 64 bits") +
                                " out of range (" +
                                std::to_string(scene.textures.size()) + " textures defined)");
        mat.normal_map.texture = static_cast<std::int32_t>(index);
      } else if (key == "space") {
        mat.normal_map.space = to_enum<NormalMapSpace>(py::str(v), field,
                                                       {{"TANGENT", NormalMapSpace::Tangent},
                                                        {"OBJECT", NormalMapSpace::Object},
                                                        {"WORLD", NormalMapSpace::World}});
      } else if (key == "strength") {
        mat.normal_map.strength = static_cast<float>(to_finite(v, field, 0, kInf));
      } else {
        throw py::value_error(field.str() + ": unknown field (texture, space, strength)");
      }
    }
  }
  if (!tangent.is_none()) {
    mat.tangent = to_enum<TangentSource>(py::str(tangent), {"material", name, "tangent"},
                                         {{"RADIAL_X", TangentSource::RadialX},
                                          {"RADIAL_Y", TangentSource::RadialY},
                                          {"RADIAL_Z", TangentSource::RadialZ},
                                          {"UV_MAP", TangentSource::UVMap}});
  }
  scene.materials.push_back(std::move(mat));
  return scene.materials.size() - 1;
}

std::size_t add_texture(SceneDesc& scene, const std::string& name, const std::string& path,
                        py::handle data, const std::string& colorspace, const std::string& extension,
                        const std::string& interpolation, py::handle udim_tiles) {
  check_name(name, "image");
  TextureDesc t;
  t.name = name;
  t.path = path;
  if (!udim_tiles.is_none()) {
    std::vector<std::pair<Integer, Integer>> tiles;
    try {
      tiles = py::cast<std::vector<std::pair<Integer, Integer>>>(udim_tiles);
    } catch (const py::cast_error&) {
      throw py::type_error("image '" + name + "': udim_tiles must be a list of (tile number, texture index) pairs");
    }
    for (const auto& [number_arg, texture_arg] : tiles) {
      const std::int64_t number = number_arg.fits ? number_arg.value : -1;
      const std::int64_t texture = texture_arg.fits ? texture_arg.value : -1;
      if (number < 1001 || number > 1000000)
        throw py::value_error("image '" + name + "': UDIM tile " + std::to_string(number) + " is not a tile number");
      const bool plain = texture >= 0 && std::size_t(texture) < scene.textures.size() &&
                         scene.textures[std::size_t(texture)].udim_tiles.empty();
      if (!plain)
        throw py::value_error("image '" + name + "': UDIM tile " + std::to_string(number) +
                              " must name an image texture added before it");
      t.udim_tiles.push_back({std::uint32_t(number), std::uint32_t(texture)});
    }
    if (t.udim_tiles.empty()) throw py::value_error("image '" + name + "': udim_tiles is empty");
  } else if (!data.is_none()) {
    t.data = packed_bytes(data, name);
  } else if (path.empty()) {
    throw py::value_error("image '" + name + "': needs a path or packed data");
  }
  if (colorspace.empty()) throw py::value_error("image '" + name + "': colorspace must not be empty");
  t.colorspace = colorspace;
  t.extension = to_enum<TextureExtension>(extension, {"image", name, "extension"},
                                          {{"REPEAT", TextureExtension::Repeat},
                                           {"EXTEND", TextureExtension::Extend},
                                           {"CLIP", TextureExtension::Clip}});
  t.interpolation = to_enum<TextureInterpolation>(interpolation, {"image", name, "interpolation"},
                                                  {{"Linear", TextureInterpolation::Linear},
                                                   {"Closest", TextureInterpolation::Closest},
                                                   {"Cubic", TextureInterpolation::Cubic},
                                                   {"Smart", TextureInterpolation::Cubic}});
  scene.textures.push_back(std::move(t));
  return scene.textures.size() - 1;
}

std::string extension_name(TextureExtension e) {
  switch (e) {
    case TextureExtension::Repeat: return "REPEAT";
    case TextureExtension::Extend: return "EXTEND";
    case TextureExtension::Clip: return "CLIP";
  }
  return "?";
}

std::string interpolation_name(TextureInterpolation i) {
  switch (i) {
    case TextureInterpolation::Linear: return "Linear";
    case TextureInterpolation::Closest: return "Closest";
    case TextureInterpolation::Cubic: return "Cubic";
  }
  return "?";
}

py::dict texture_info(const SceneDesc& s, std::size_t i) {
  const TextureDesc& t = s.textures[checked_index(i, s.textures.size(), "texture")];
  return py::dict("name"_a = t.name, "path"_a = t.path, "packed_bytes"_a = t.data.size(),
                  "colorspace"_a = t.colorspace, "extension"_a = extension_name(t.extension),
                  "interpolation"_a = interpolation_name(t.interpolation));
}

std::size_t add_light(SceneDesc& scene, const std::string& name, const std::string& type,
                      py::handle matrix, py::handle power, py::handle radius,
                      py::handle spot_size, py::handle spot_blend, py::handle angle,
                      const std::string& shape, py::handle size_x, py::handle size_y, bool visible_camera,
                      bool visible_diffuse, bool visible_glossy, bool visible_transmission,
                      bool visible_volume_scatter, bool cast_shadow, bool use_multiple_importance_sampling,
                      const Integer& max_bounces, bool is_shadow_catcher) {
  check_name(name, "light");
  LightDesc light;
  light.name = name;
  light.type = to_enum<LightType>(type, {"light", name, "type"},
                                  {{"POINT", LightType::Point},
                                   {"SPOT", LightType::Spot},
                                   {"SUN", LightType::Sun},
                                   {"AREA", LightType::Area}});
  light.shape = to_enum<AreaShape>(shape, {"light", name, "shape"},
                                   {{"SQUARE", AreaShape::Square},
                                    {"RECTANGLE", AreaShape::Rectangle},
                                    {"DISK", AreaShape::Disk},
                                    {"ELLIPSE", AreaShape::Ellipse}});
  light.light_to_world = to_matrix(matrix, {"light", name, "matrix"});
  light.power = to_color(power, {"light", name, "power"}, false);
  const double pi = std::numbers::pi;
  light.radius = static_cast<float>(to_finite(radius, {"light", name, "radius"}, 0, kInf));
  // Blender's spot_size is 1..180 degrees; 0 would be a cone that emits nothing.
  light.spot_size = static_cast<float>(to_finite(spot_size, {"light", name, "spot_size"}, 0, pi));
  if (light.spot_size <= 0) throw py::value_error("light '" + name + "': spot_size must be > 0");
  light.spot_blend =
      static_cast<float>(to_finite(spot_blend, {"light", name, "spot_blend"}, 0, 1));
  light.angle = static_cast<float>(to_finite(angle, {"light", name, "angle"}, 0, pi));
  light.size_x = static_cast<float>(to_finite(size_x, {"light", name, "size_x"}, 0, kInf));
  light.size_y = static_cast<float>(to_finite(size_y, {"light", name, "size_y"}, 0, kInf));
  light.visibility = RayVisibilityArgs{visible_camera, visible_diffuse,        visible_glossy,
                                       visible_transmission, visible_volume_scatter, true}
                         .bits();
  light.cast_shadow = cast_shadow;
  light.use_mis = use_multiple_importance_sampling;
  light.max_bounces = int(to_int(max_bounces, {"light", name, "max_bounces"}, 0, 1 << 20));
  light.is_shadow_catcher = is_shadow_catcher;
  scene.lights.push_back(std::move(light));
  return scene.lights.size() - 1;
}

void set_camera(SceneDesc& scene, const std::string& projection, py::handle matrix,
                py::handle half_width, py::handle half_height, py::handle shift_x,
                py::handle shift_y, py::handle clip_start, py::handle clip_end,
                py::handle aperture_radius, py::handle focus_distance, const Integer& aperture_blades,
                py::handle aperture_rotation, py::handle aperture_ratio) {
  auto field = [](const char* n) { return FieldName{"camera", "", n}; };
  CameraDesc cam;
  cam.projection = to_enum<Projection>(projection, field("projection"),
                                       {{"PERSP", Projection::Perspective},
                                        {"ORTHO", Projection::Orthographic}});
  cam.camera_to_world = to_matrix(matrix, field("matrix"));
  const double extent = kMaxCameraExtent;
  cam.half_width = to_finite(half_width, field("half_width"), 0, extent);
  cam.half_height = to_finite(half_height, field("half_height"), 0, extent);
  if (cam.half_width <= 0 || cam.half_height <= 0) {
    throw py::value_error("camera: half_width and half_height must be > 0");
  }
  cam.shift_x = to_finite(shift_x, field("shift_x"), -extent, extent);
  cam.shift_y = to_finite(shift_y, field("shift_y"), -extent, extent);
  cam.clip_start = to_finite(clip_start, field("clip_start"), 0, kInf);
  cam.clip_end = to_finite(clip_end, field("clip_end"), 0, kInf);
  if (!(cam.clip_end > cam.clip_start)) {
    throw py::value_error("camera: clip_end (" + std::to_string(cam.clip_end) +
                          ") must be greater than clip_start (" +
                          std::to_string(cam.clip_start) + ")");
  }
  cam.aperture_radius = to_finite(aperture_radius, field("aperture_radius"), 0, extent);
  cam.focus_distance = to_finite(focus_distance, field("focus_distance"), 0, extent);
  if (cam.aperture_radius > 0 && cam.focus_distance <= 0) {
    throw py::value_error("camera: focus_distance must be > 0 when aperture_radius > 0");
  }
  cam.aperture_blades = int(to_int(aperture_blades, field("aperture_blades"), 0, 1024));
  cam.aperture_rotation =
      to_finite(aperture_rotation, field("aperture_rotation"), -kInf, kInf);
  cam.aperture_ratio = to_finite(aperture_ratio, field("aperture_ratio"), kMinApertureRatio, kMaxApertureRatio);
  scene.camera = cam;
}

// ---- read-back (tests and diagnostics) -----------------------------------------

py::dict mesh_info(const SceneDesc& s, std::size_t i) {
  const MeshDesc& m = s.meshes[checked_index(i, s.meshes.size(), "mesh")];
  const auto nv = static_cast<py::ssize_t>(m.positions.size() / 3);
  const auto nt = static_cast<py::ssize_t>(m.triangles.size() / 3);
  py::dict d("name"_a = m.name, "vertex_count"_a = nv, "triangle_count"_a = nt,
             "positions"_a = array_copy(m.positions, {nv, 3}),
             "triangles"_a = array_copy(m.triangles, {nt, 3}));
  d["corner_normals"] = m.corner_normals.empty() ? py::object(py::none())
                                                 : py::object(array_copy(m.corner_normals, {nt, 3, 3}));
  d["corner_uvs"] = m.corner_uvs.empty() ? py::object(py::none())
                                         : py::object(array_copy(m.corner_uvs, {nt, 3, 2}));
  d["corner_tangents"] = m.corner_tangents.empty()
                             ? py::object(py::none())
                             : py::object(array_copy(m.corner_tangents, {nt, 3, 4}));
  d["texture_space"] = m.has_texture_space
                           ? py::object(py::make_tuple(color_tuple({m.texture_space_location[0], m.texture_space_location[1],
                                                                    m.texture_space_location[2]}),
                                                       color_tuple({m.texture_space_size[0], m.texture_space_size[1],
                                                                    m.texture_space_size[2]})))
                           : py::object(py::none());
  d["material_slots"] = m.material_slots.empty()
                            ? py::object(py::none())
                            : py::object(array_copy(m.material_slots, {nt}));
  return d;
}

py::dict instance_info(const SceneDesc& s, std::size_t i) {
  const InstanceDesc& inst = s.instances[checked_index(i, s.instances.size(), "instance")];
  return py::dict("name"_a = inst.name, "mesh"_a = inst.mesh,
                  "matrix"_a = matrix_tuple(inst.object_to_world),
                  "materials"_a = inst.materials, "pass_index"_a = inst.pass_index,
                  "shadow_terminator_geometry_offset"_a = inst.shadow_terminator_geometry_offset,
                  "shadow_terminator_offset"_a = inst.shadow_terminator_offset,
                  "visibility"_a = visibility_dict(inst.visibility), "is_holdout"_a = inst.is_holdout,
                  "is_shadow_catcher"_a = inst.is_shadow_catcher);
}

std::string closure_type_name(ClosureType t) {
  switch (t) {
    case ClosureType::Diffuse: return "DIFFUSE";
    case ClosureType::Glossy: return "GLOSSY";
    case ClosureType::Glass: return "GLASS";
    case ClosureType::Refraction: return "REFRACTION";
    case ClosureType::Translucent: return "TRANSLUCENT";
    case ClosureType::Principled: return "PRINCIPLED";
    case ClosureType::Anisotropic: return "ANISOTROPIC";
    case ClosureType::Transparent: return "TRANSPARENT";
    case ClosureType::Holdout: return "HOLDOUT";
  }
  return "?";
}

std::string distribution_name(Distribution d) {
  switch (d) {
    case Distribution::Sharp: return "SHARP";
    case Distribution::Beckmann: return "BECKMANN";
    case Distribution::GGX: return "GGX";
    case Distribution::MultiscatterGGX: return "MULTI_GGX";
  }
  return "?";
}

const char* closure_input_name(ClosureInput i) {
  switch (i) {
    case ClosureInput::Color: return "color";
    case ClosureInput::SubsurfaceColor: return "subsurface_color";
    case ClosureInput::Roughness: return "roughness";
    case ClosureInput::Metallic: return "metallic";
    case ClosureInput::Specular: return "specular";
    case ClosureInput::SpecularTint: return "specular_tint";
    case ClosureInput::Sheen: return "sheen";
    case ClosureInput::Clearcoat: return "clearcoat";
    case ClosureInput::ClearcoatRoughness: return "clearcoat_roughness";
    case ClosureInput::Transmission: return "transmission";
    case ClosureInput::TransmissionRoughness: return "transmission_roughness";
    case ClosureInput::Subsurface: return "subsurface";
    case ClosureInput::Weight: case ClosureInput::WeightComplement: return "weight";
  }
  return "?";
}

py::dict closure_info(const ClosureDesc& c) {
  py::dict textures;
  py::list weight_textures;
  for (const TextureBinding& b : c.textures) {
    const char* output = b.output == TextureOutput::Alpha             ? "ALPHA"
                         : b.output == TextureOutput::ColorAssociated ? "COLOR_ASSOCIATED"
                                                                      : "COLOR";
    if (b.input == ClosureInput::Weight || b.input == ClosureInput::WeightComplement)
      weight_textures.append(py::dict("texture"_a = b.texture, "output"_a = output,
                                      "invert"_a = b.input == ClosureInput::WeightComplement));
    else
      textures[closure_input_name(b.input)] = py::dict("texture"_a = b.texture, "output"_a = output);
  }
  return py::dict("textures"_a = textures, "weight_textures"_a = weight_textures, "type"_a = closure_type_name(c.type), "weight"_a = color_tuple(c.weight),
                  "color"_a = color_tuple(c.color), "roughness"_a = c.roughness,
                  "distribution"_a = distribution_name(c.distribution), "ior"_a = c.ior,
                  "anisotropic"_a = c.anisotropic, "anisotropic_rotation"_a = c.anisotropic_rotation,
                  "metallic"_a = c.metallic, "specular"_a = c.specular,
                  "specular_tint"_a = c.specular_tint, "sheen"_a = c.sheen,
                  "sheen_tint"_a = c.sheen_tint, "clearcoat"_a = c.clearcoat,
                  "clearcoat_roughness"_a = c.clearcoat_roughness,
                  "transmission"_a = c.transmission,
                  "transmission_roughness"_a = c.transmission_roughness,
                  "subsurface"_a = c.subsurface,
                  "subsurface_color"_a = color_tuple(c.subsurface_color));
}

py::dict material_info(const SceneDesc& s, std::size_t i) {
  const MaterialDesc& m = s.materials[checked_index(i, s.materials.size(), "material")];
  py::list closures;
  for (const ClosureDesc& c : m.closures) closures.append(closure_info(c));
  return py::dict("name"_a = m.name, "base_color"_a = color_tuple(m.base_color),
                  "emission"_a = color_tuple(m.emission), "closures"_a = closures,
                  "pass_index"_a = m.pass_index,
                  "program_instructions"_a = m.program ? m.program->code.size() : std::size_t(0),
                  "tangent"_a = m.tangent == TangentSource::None      ? py::object(py::none())
                                : m.tangent == TangentSource::RadialX ? py::object(py::str("RADIAL_X"))
                                : m.tangent == TangentSource::RadialY ? py::object(py::str("RADIAL_Y"))
                                : m.tangent == TangentSource::RadialZ ? py::object(py::str("RADIAL_Z"))
                                                                      : py::object(py::str("UV_MAP")),
                  "normal_map"_a = m.normal_map.texture < 0
                                       ? py::object(py::none())
                                       : py::object(py::dict(
                                             "texture"_a = m.normal_map.texture,
                                             "space"_a = m.normal_map.space == NormalMapSpace::Tangent  ? "TANGENT"
                                                         : m.normal_map.space == NormalMapSpace::Object ? "OBJECT"
                                                                                                        : "WORLD",
                                             "strength"_a = m.normal_map.strength)));
}

py::dict light_info(const SceneDesc& s, std::size_t i) {
  const LightDesc& l = s.lights[checked_index(i, s.lights.size(), "light")];
  return py::dict("name"_a = l.name, "type"_a = light_type_name(l.type),
                  "matrix"_a = matrix_tuple(l.light_to_world), "power"_a = color_tuple(l.power),
                  "radius"_a = l.radius, "spot_size"_a = l.spot_size,
                  "spot_blend"_a = l.spot_blend, "angle"_a = l.angle,
                  "shape"_a = area_shape_name(l.shape), "size_x"_a = l.size_x,
                  "size_y"_a = l.size_y, "visibility"_a = visibility_dict(l.visibility),
                  "cast_shadow"_a = l.cast_shadow, "use_multiple_importance_sampling"_a = l.use_mis,
                  "max_bounces"_a = l.max_bounces, "is_shadow_catcher"_a = l.is_shadow_catcher);
}

py::dict camera_info(const SceneDesc& s) {
  const CameraDesc& c = s.camera;
  return py::dict(
      "projection"_a = c.projection == Projection::Perspective ? "PERSP" : "ORTHO",
      "matrix"_a = matrix_tuple(c.camera_to_world), "half_width"_a = c.half_width,
      "half_height"_a = c.half_height, "shift_x"_a = c.shift_x, "shift_y"_a = c.shift_y,
      "clip_start"_a = c.clip_start, "clip_end"_a = c.clip_end,
      "aperture_radius"_a = c.aperture_radius, "focus_distance"_a = c.focus_distance,
      "aperture_blades"_a = c.aperture_blades, "aperture_rotation"_a = c.aperture_rotation,
      "aperture_ratio"_a = c.aperture_ratio);
}

std::size_t total_triangles(const SceneDesc& s) {
  std::size_t n = 0;
  for (const MeshDesc& m : s.meshes) n += m.triangles.size() / 3;
  return n;
}

std::size_t total_vertices(const SceneDesc& s) {
  std::size_t n = 0;
  for (const MeshDesc& m : s.meshes) n += m.positions.size() / 3;
  return n;
}

}  // namespace

void bind_scene_desc(py::module_& m) {
  const CameraDesc cam_default;
  const LightDesc light_default;
  py::class_<SceneDesc>(m, "SceneDesc",
                        "Edit-time scene description: meshes, instances, materials, lights, "
                        "camera and world, filled by the add-on's export.")
      .def(py::init<>())
      .def("add_mesh", &add_mesh, "name"_a, "positions"_a, "triangles"_a,
           "corner_normals"_a = py::none(), "corner_uvs"_a = py::none(),
           "material_slots"_a = py::none(), "corner_tangents"_a = py::none(), "texture_space"_a = py::none(),
           "polygon_corners"_a = py::none(), "polygon_starts"_a = py::none(), "smooth_triangles"_a = py::none(),
           "Adds a mesh in object space and returns its index.\n"
           "positions: float32 (N, 3) or (3N,); triangles: int32/uint32 (T, 3) or (3T,);\n"
           "corner_normals: float32 (T, 3, 3), (3T, 3) or (9T,); corner_uvs: float32\n"
           "(T, 3, 2), (3T, 2) or (6T,); material_slots: int32/uint32 (T,);\n"
           "corner_tangents: float32 (T, 3, 4), (3T, 4) or (12T,): MikkTSpace tangent xyz and\n"
           "bitangent sign per corner (tangent-space normal maps, UV-map tangents);\n"
           "texture_space: ((location xyz), (size xyz)), Blender's texture space, for radial\n"
           "tangents (none: the bounding box, Blender's automatic one);\n"
           "polygon_corners: int32/uint32 (C,), each polygon's vertex indices, and polygon_starts:\n"
           "int32/uint32 (P,), each polygon's first corner: instead of corner_normals, smooth\n"
           "vertex normals made from the polygons as Blender makes them, in a fixed order;\n"
           "smooth_triangles: int32/uint32 (T,) 0 or 1 with them (0: the face normal).")
      .def("add_instance", &add_instance, "name"_a, "mesh"_a, "matrix"_a,
           "materials"_a = py::tuple(), "pass_index"_a = 0,
           "shadow_terminator_geometry_offset"_a = static_cast<double>(InstanceDesc{}.shadow_terminator_geometry_offset),
           "shadow_terminator_offset"_a = static_cast<double>(InstanceDesc{}.shadow_terminator_offset),
           "visible_camera"_a = true, "visible_diffuse"_a = true, "visible_glossy"_a = true,
           "visible_transmission"_a = true, "visible_volume_scatter"_a = true, "visible_shadow"_a = true,
           "is_holdout"_a = false, "is_shadow_catcher"_a = false,
           "color"_a = py::make_tuple(1.0, 1.0, 1.0), "alpha"_a = 1.0, "random_id"_a = py::none(),
           "Places mesh `mesh` with the row-major 4x4 object-to-world `matrix`;\n"
           "materials[slot] are material indices (empty: the default material);\n"
           "shadow_terminator_*: Cycles' per-object Shadow Terminator Geometry and Shading\n"
           "Offset, in [0, 1]; visible_*: Blender's Object > Visibility > Ray Visibility (an\n"
           "emissive object lights only the kinds of rays and lobes it is visible to); is_holdout:\n"
           "a cut-out of the camera's view (Object > Visibility > Mask > Holdout);\n"
           "is_shadow_catcher: Object > Visibility > Mask > Shadow Catcher (Cycles' compositing);\n"
           "color (RGB), alpha and random_id (uint32, an instance's; none: from the name, as\n"
           "Cycles): Object Info's Color, Alpha and Random.")
      .def("add_material", &add_material, "name"_a,
           "base_color"_a = py::make_tuple(0.8, 0.8, 0.8),
           "emission"_a = py::make_tuple(0.0, 0.0, 0.0), "closures"_a = py::none(), "pass_index"_a = 0,
           "normal_map"_a = py::none(), "tangent"_a = py::none(),
           "Adds a material: its BSDF nodes as closure dicts (see closure_bindings.h; none: a\n"
           "Lambertian surface of base_color), its emitted radiance and an optional normal map\n"
           "{'texture': index, 'space': 'TANGENT'|'OBJECT'|'WORLD', 'strength': f}, and the tangent its\n"
           "anisotropic closures follow: 'RADIAL_X'|'RADIAL_Y'|'RADIAL_Z'|'UV_MAP' (none: RADIAL_Z,\n"
           "Cycles' default); returns its index.")
      .def("add_material_graph", &add_material_graph, "name"_a, "graph"_a, "pass_index"_a = 0,
           "Adds a material from its node graph (see shader_graph_bindings.h), compiled now;\n"
           "returns (index, warnings, needs): the warnings name material and node, needs says\n"
           "what its meshes must provide {'uv', 'tangents', 'generated'}.")
      .def("add_texture", &add_texture, "name"_a, "path"_a = "", "data"_a = py::none(),
           "colorspace"_a = "sRGB", "extension"_a = "REPEAT", "interpolation"_a = "Linear",
           "udim_tiles"_a = py::none(),
           "Adds an image texture: read from `path`, or from `data` (the bytes of a packed\n"
           "file, decoded in memory); colorspace: an OCIO colour space of color_config;\n"
           "extension: 'REPEAT', 'EXTEND', 'CLIP'; interpolation: 'Linear', 'Closest',\n"
           "'Cubic', 'Smart' (as Cubic). udim_tiles: a UDIM image instead, [(tile number,\n"
           "index of the image texture holding that tile), ...]. Returns its index for\n"
           "closure and normal-map bindings.")
      .def("texture_info", &texture_info, "index"_a)
      .def_property_readonly("texture_count", [](const SceneDesc& s) { return s.textures.size(); })
      .def_property(
          "color_config", [](const SceneDesc& s) { return s.color_config; },
          [](SceneDesc& s, const std::string& path) { s.color_config = path; },
          "Path of the OCIO config naming the textures' colour spaces (Blender's own).")
      .def("add_light", &add_light, "name"_a, "type"_a, "matrix"_a, "power"_a,
           "radius"_a = 0.0, "spot_size"_a = static_cast<double>(light_default.spot_size),
           "spot_blend"_a = static_cast<double>(light_default.spot_blend), "angle"_a = 0.0,
           "shape"_a = "SQUARE", "size_x"_a = 1.0, "size_y"_a = 1.0,
           "visible_camera"_a = false, "visible_diffuse"_a = true, "visible_glossy"_a = true,
           "visible_transmission"_a = true, "visible_volume_scatter"_a = true, "cast_shadow"_a = true,
           "use_multiple_importance_sampling"_a = true, "max_bounces"_a = Integer(light_default.max_bounces),
           "is_shadow_catcher"_a = false,
           "Adds a lamp. type: 'POINT', 'SPOT', 'SUN', 'AREA'; shape: 'SQUARE',\n"
           "'RECTANGLE', 'DISK', 'ELLIPSE'; power: colour x energy (r, g, b).\n"
           "visible_*: its Object > Visibility > Ray Visibility (Blender makes lamps invisible\n"
           "to the camera); cast_shadow, use_multiple_importance_sampling, max_bounces: Cycles'\n"
           "per-light Cast Shadow, Multiple Importance and Max Bounces; is_shadow_catcher: the\n"
           "lamp object's Shadow Catcher flag (only such lamps light a shadow catcher's divisor).")
      .def("set_camera", &set_camera, "projection"_a = "PERSP",
           "matrix"_a = matrix_tuple(cam_default.camera_to_world),
           "half_width"_a = cam_default.half_width, "half_height"_a = cam_default.half_height,
           "shift_x"_a = 0.0, "shift_y"_a = 0.0, "clip_start"_a = cam_default.clip_start,
           "clip_end"_a = cam_default.clip_end, "aperture_radius"_a = 0.0,
           "focus_distance"_a = cam_default.focus_distance, "aperture_blades"_a = 0,
           "aperture_rotation"_a = 0.0, "aperture_ratio"_a = 1.0,
           "Sets the camera. projection: 'PERSP' or 'ORTHO'; half extents of the full\n"
           "frame (at unit distance for perspective, metres for orthographic).")
      .def(
          "set_world",
          [](SceneDesc& s, py::handle background) {
            s.world.background = to_color(background, {"world", "", "background"}, false);
          },
          "background"_a, "Sets the world's background radiance (r, g, b).")
      .def_property_readonly("mesh_count", [](const SceneDesc& s) { return s.meshes.size(); })
      .def_property_readonly("instance_count",
                             [](const SceneDesc& s) { return s.instances.size(); })
      .def_property_readonly("material_count",
                             [](const SceneDesc& s) { return s.materials.size(); })
      .def_property_readonly("light_count", [](const SceneDesc& s) { return s.lights.size(); })
      .def_property_readonly("triangle_count", &total_triangles)
      .def_property_readonly("vertex_count", &total_vertices)
      .def("mesh_info", &mesh_info, "index"_a, "The stored mesh (copies of its arrays).")
      .def("instance_info", &instance_info, "index"_a)
      .def("material_info", &material_info, "index"_a)
      .def("light_info", &light_info, "index"_a)
      .def("camera_info", &camera_info)
      .def("world_info",
           [](const SceneDesc& s) { return py::dict("background"_a = color_tuple(s.world.background)); })
      .def("__repr__", [](const SceneDesc& s) {
        return "<strata.SceneDesc meshes=" + std::to_string(s.meshes.size()) +
               " instances=" + std::to_string(s.instances.size()) +
               " materials=" + std::to_string(s.materials.size()) +
               " lights=" + std::to_string(s.lights.size()) +
               " triangles=" + std::to_string(total_triangles(s)) + ">";
      });
}

}  // namespace strata::bindings
