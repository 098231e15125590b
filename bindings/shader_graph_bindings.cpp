// Node graph dicts -> ShaderGraphDesc (see shader_graph_bindings.h), and
// evaluate_shader, which runs a material's program at given points for the per-node
// tests against Cycles.
#include "shader_graph_bindings.h"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>

#include "bindings.h"
#include "buffer_views.h"
#include "strata/bsdf/bsdf.h"
#include "strata/scene/program_emitter.h"
#include "strata/shader/shader_compiler.h"
#include "strata/shader/shader_vm.h"

namespace strata::bindings {

using namespace pybind11::literals;

namespace {

std::string where(const std::string& material, const std::string& node) {
  return "material '" + material + "'" + (node.empty() ? "" : ", node '" + node + "'");
}

py::dict as_dict(py::handle h, const std::string& what) {
  if (!py::isinstance<py::dict>(h)) throw py::type_error(what + " must be a dict");
  return py::reinterpret_borrow<py::dict>(h);
}

py::sequence as_sequence(py::handle h, const std::string& what) {
  if (!py::isinstance<py::sequence>(h) || py::isinstance<py::str>(h))
    throw py::type_error(what + " must be a sequence");
  return py::reinterpret_borrow<py::sequence>(h);
}

float as_float(py::handle h, const std::string& what) {
  if (!py::isinstance<py::float_>(h) && !py::isinstance<py::int_>(h))
    throw py::type_error(what + " must be a number");
  const double x = h.cast<double>();
  // Blender's sockets hold any float, infinities included; NaN is kept for the
  // programs' NaN handling (safe maths) to meet.
  return static_cast<float>(x);
}

SocketType socket_type(const std::string& s, const std::string& what) {
  if (s == "VALUE") return SocketType::Float;
  if (s == "INT") return SocketType::Int;
  if (s == "BOOLEAN") return SocketType::Bool;
  if (s == "VECTOR") return SocketType::Vector;
  if (s == "RGBA") return SocketType::Color;
  if (s == "SHADER") return SocketType::Shader;
  // Blender's other socket types (strings, objects, images) carry no value here.
  (void)what;
  return SocketType::Float;
}

ShaderSocketDesc to_socket(py::handle h, const std::string& what, std::size_t node_count) {
  const py::dict d = as_dict(h, what);
  ShaderSocketDesc s;
  if (!d.contains("id")) throw py::value_error(what + " needs an 'id'");
  s.id = py::str(d["id"]);
  if (d.contains("type")) s.type = socket_type(py::str(d["type"]), what);
  if (d.contains("value")) {
    py::handle v = d["value"];
    if (py::isinstance<py::sequence>(v) && !py::isinstance<py::str>(v)) {
      const py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
      if (seq.size() > 4) throw py::value_error(what + ": 'value' has more than 4 components");
      for (std::size_t i = 0; i < seq.size(); ++i) s.value[i] = as_float(seq[i], what + " value");
    } else {
      s.value[0] = as_float(v, what + " value");
    }
  }
  if (d.contains("from_node")) {
    const Integer index = d["from_node"].cast<Integer>();
    if (!index.fits || index.value < 0 || index.value >= std::int64_t(node_count))
      throw py::value_error(what + ": linked to node " + (index.fits ? std::to_string(index.value) : "beyond 64 bits") +
                            ", but the graph has " + std::to_string(node_count) + " nodes");
    s.from_node = std::int32_t(index.value);
    if (!d.contains("from_output")) throw py::value_error(what + ": a link needs 'from_output'");
    s.from_output = py::str(d["from_output"]);
  }
  return s;
}

ShaderNodeDesc to_node(py::handle h, const std::string& material, std::size_t node_count) {
  const py::dict d = as_dict(h, where(material, "") + ": a node");
  ShaderNodeDesc n;
  n.type = d.contains("type") ? std::string(py::str(d["type"])) : std::string();
  n.name = d.contains("name") ? std::string(py::str(d["name"])) : n.type;
  const std::string what = where(material, n.name);
  if (d.contains("strings"))
    for (auto [k, v] : as_dict(d["strings"], what + ": strings")) n.strings[py::str(k)] = py::str(v);
  if (d.contains("numbers"))
    for (auto [k, v] : as_dict(d["numbers"], what + ": numbers")) n.numbers[py::str(k)] = as_float(v, what);
  if (d.contains("arrays"))
    for (auto [k, v] : as_dict(d["arrays"], what + ": arrays")) {
      std::vector<float>& a = n.arrays[py::str(k)];
      for (py::handle x : as_sequence(v, what + ": an array")) a.push_back(as_float(x, what + ": an array"));
    }
  for (const char* side : {"inputs", "outputs"}) {
    if (!d.contains(side)) continue;
    auto& sockets = std::string(side) == "inputs" ? n.inputs : n.outputs;
    for (py::handle s : as_sequence(d[side], what + ": " + side)) {
      const py::dict sd = as_dict(s, what + ": a socket");
      const std::string id = sd.contains("id") ? std::string(py::str(sd["id"])) : std::string("?");
      sockets.push_back(to_socket(s, what + ": socket '" + id + "'", node_count));
    }
  }
  return n;
}

/// One point's globals from row i of the arrays given (the others keep their defaults).
struct PointArrays {
  std::vector<std::pair<Vec3*, std::vector<float>>> vectors;
  std::vector<std::pair<float*, std::vector<float>>> scalars;
};

py::array_t<float> evaluate_shader(py::handle graph, py::dict points, const std::string& material,
                                   py::handle object_matrix, py::handle camera_matrix) {
  const ShaderGraphDesc g = to_shader_graph(graph, material);
  std::vector<std::string> warnings;
  const ShaderProgram program = compile_material_graph(g, material, 0, warnings);
  ShaderGlobals base;
  if (!object_matrix.is_none()) {
    base.object_to_world = Affine::from_matrix(to_matrix(object_matrix, {"evaluate_shader", "", "object_matrix"}));
    base.world_to_object = base.object_to_world.inverse();
  }
  if (!camera_matrix.is_none()) {
    // Cycles' camera space looks along +z: Blender's camera matrix with its z axis negated.
    Matrix4d m = to_matrix(camera_matrix, {"evaluate_shader", "", "camera_matrix"});
    for (int row = 0; row < 4; ++row) m[std::size_t(4 * row + 2)] = -m[std::size_t(4 * row + 2)];
    base.camera_to_world = Affine::from_matrix(m);
    base.world_to_camera = base.camera_to_world.inverse();
  }
  struct Field {
    const char* key;
    Vec3 ShaderGlobals::*vec;
    float ShaderGlobals::*scalar;
  };
  const Field fields[] = {{"P", &ShaderGlobals::P, nullptr},
                          {"N", &ShaderGlobals::N, nullptr},
                          {"Ng", &ShaderGlobals::Ng, nullptr},
                          {"I", &ShaderGlobals::I, nullptr},
                          {"uv", &ShaderGlobals::uv, nullptr},
                          {"duv_dx", &ShaderGlobals::duv_dx, nullptr},
                          {"duv_dy", &ShaderGlobals::duv_dy, nullptr},
                          {"generated", &ShaderGlobals::generated, nullptr},
                          {"object_position", &ShaderGlobals::object_position, nullptr},
                          {"uv_tangent", &ShaderGlobals::uv_tangent, nullptr},
                          {"interpolated_normal", &ShaderGlobals::interpolated_normal, nullptr},
                          {"object_location", &ShaderGlobals::object_location, nullptr},
                          {"object_color", &ShaderGlobals::object_color, nullptr},
                          {"generated_dx", &ShaderGlobals::generated_dx, nullptr},
                          {"generated_dy", &ShaderGlobals::generated_dy, nullptr},
                          {"object_normal", &ShaderGlobals::object_normal, nullptr},
                          {"dbary_dx", &ShaderGlobals::dbary_dx, nullptr},
                          {"dbary_dy", &ShaderGlobals::dbary_dy, nullptr},
                          {"object_alpha", nullptr, &ShaderGlobals::object_alpha},
                          {"random_per_island", nullptr, &ShaderGlobals::random_per_island},
                          {"ray_depth", nullptr, &ShaderGlobals::ray_depth},
                          {"diffuse_depth", nullptr, &ShaderGlobals::diffuse_depth},
                          {"glossy_depth", nullptr, &ShaderGlobals::glossy_depth},
                          {"transparent_depth", nullptr, &ShaderGlobals::transparent_depth},
                          {"transmission_depth", nullptr, &ShaderGlobals::transmission_depth},
                          {"dP", nullptr, &ShaderGlobals::dP},
                          {"tangent_sign", nullptr, &ShaderGlobals::tangent_sign},
                          {"bary_u", nullptr, &ShaderGlobals::bary_u},
                          {"bary_v", nullptr, &ShaderGlobals::bary_v},
                          {"object_random", nullptr, &ShaderGlobals::object_random},
                          {"object_index", nullptr, &ShaderGlobals::object_index},
                          {"material_index", nullptr, &ShaderGlobals::material_index},
                          {"ray_length", nullptr, &ShaderGlobals::ray_length}};
  std::vector<std::pair<const Field*, std::vector<float>>> given;
  // Fields that are no float or 3-vector: backfacing (0 or 1), path_flags (LightPathFlag
  // bits), world_to_ndc (16), triangle (9).
  std::vector<std::pair<std::string, std::vector<float>>> special_given;
  py::ssize_t count = -1;
  for (auto [k, v] : points) {
    const std::string key = py::str(k);
    const Field* field = nullptr;
    for (const Field& f : fields)
      if (key == f.key) field = &f;
    const bool special = key == "backfacing" || key == "path_flags" || key == "world_to_ndc" || key == "triangle";
    if (field == nullptr && !special) throw py::value_error("evaluate_shader: unknown point field '" + key + "'");
    std::vector<float> values;
    const py::ssize_t width = key == "world_to_ndc" ? 16 : key == "triangle" ? 9
                              : (field != nullptr && field->vec != nullptr ? 3 : 1);
    const std::size_t n = copy_float_buffer(v, {"points", key, ""}, {width}, -1, values);
    if (special) {
      if (count >= 0 && py::ssize_t(n) != count) throw py::value_error("evaluate_shader: point arrays differ in length");
      count = py::ssize_t(n);
      special_given.emplace_back(key, std::move(values));
      continue;
    }
    if (count >= 0 && py::ssize_t(n) != count) throw py::value_error("evaluate_shader: point arrays differ in length");
    count = py::ssize_t(n);
    given.emplace_back(field, std::move(values));
  }
  if (count < 0) count = 1;
  py::array_t<float> out({count, py::ssize_t(3)});
  float* dst = out.mutable_data();
  {
    py::gil_scoped_release release;
    std::vector<Vec3> r(program.registers.size());
    for (py::ssize_t i = 0; i < count; ++i) {
      ShaderGlobals sg = base;
      for (const auto& [field, values] : given) {
        if (field->vec != nullptr)
          sg.*(field->vec) = Vec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
        else
          sg.*(field->scalar) = values[i];
      }
      for (const auto& [key, values] : special_given) {
        if (key == "backfacing") sg.backfacing = values[i] != 0.0f;
        else if (key == "path_flags") sg.path_flags = std::uint32_t(values[i]);
        else if (key == "triangle")
          for (std::size_t k = 0; k < 3; ++k)
            sg.triangle[k] = Vec3(values[9 * i + 3 * k], values[9 * i + 3 * k + 1], values[9 * i + 3 * k + 2]);
        else std::copy(values.begin() + 16 * i, values.begin() + 16 * (i + 1), sg.world_to_ndc.begin());
      }
      run_shader(program, sg, r.data());
      const Rgb e = program.raw_emission(r.data());
      dst[3 * i] = e.x;
      dst[3 * i + 1] = e.y;
      dst[3 * i + 2] = e.z;
    }
  }
  return out;
}

py::list compile_warnings(py::handle graph, const std::string& material) {
  const ShaderGraphDesc g = to_shader_graph(graph, material);
  std::vector<std::string> warnings;
  const ShaderProgram program = compile_material_graph(g, material, 0, warnings);
  py::list out;
  for (const std::string& w : warnings) out.append(w);
  return out;
}

}  // namespace

ShaderGraphDesc to_shader_graph(py::handle graph, const std::string& material) {
  const py::dict d = as_dict(graph, where(material, "") + ": its node graph");
  ShaderGraphDesc g;
  if (!d.contains("nodes") || !d.contains("output"))
    throw py::value_error(where(material, "") + ": a node graph needs 'nodes' and 'output'");
  const py::sequence nodes = as_sequence(d["nodes"], where(material, "") + ": nodes");
  if (nodes.size() == 0) throw py::value_error(where(material, "") + ": its node graph has no nodes");
  for (py::handle n : nodes) g.nodes.push_back(to_node(n, material, nodes.size()));
  g.output = std::int32_t(to_int(d["output"].cast<Integer>(), {"material", material, "output"}, 0,
                                 std::int64_t(g.nodes.size()) - 1));
  return g;
}

py::tuple add_material_graph(SceneDesc& scene, const std::string& name, py::handle graph, int pass_index) {
  if (name.empty()) throw py::value_error("a material needs a name");
  const ShaderGraphDesc g = to_shader_graph(graph, name);
  std::vector<std::string> warnings;
  auto program = std::make_shared<ShaderProgram>(compile_material_graph(g, name, scene.textures.size(), warnings));
  if (program->closures.size() > std::size_t(Bsdf::kMaxClosures))
    throw py::value_error("material '" + name + "': at most " + std::to_string(Bsdf::kMaxClosures) +
                          " BSDF nodes are supported; it has " + std::to_string(program->closures.size()));
  MaterialDesc mat;
  mat.name = name;
  mat.pass_index = pass_index;
  mat.base_color = {0, 0, 0};  // no BSDF: black, as in Cycles
  for (const ProgramClosure& c : program->closures) mat.closures.push_back(c.base);
  mat.tangent = program->tangent;
  const Rgb e = program->constant_emission;
  mat.emission = program->emission == kNoReg ? Color3{std::max(e.x, 0.0f), std::max(e.y, 0.0f), std::max(e.z, 0.0f)}
                                             : Color3{0, 0, 0};
  const ShaderNeeds needs = program->needs;
  if (program->varies()) mat.program = std::move(program);
  scene.materials.push_back(std::move(mat));
  py::list w;
  for (const std::string& x : warnings) w.append(x);
  py::dict n("uv"_a = needs.uv, "tangents"_a = needs.tangent, "generated"_a = needs.generated);
  return py::make_tuple(scene.materials.size() - 1, w, n);
}

void bind_shader(py::module_& m) {
  m.def("evaluate_shader", &evaluate_shader, py::arg("graph"), py::arg("points"), py::arg("material") = "test",
        py::arg("object_matrix") = py::none(), py::arg("camera_matrix") = py::none(),
        "Compiles a material's node graph and runs it at each point, returning the emission\n"
        "as computed, negative values kept (float32 (N, 3)). points: float32 arrays of equal length, named as ShaderGlobals'\n"
        "fields: P, N, Ng, I, uv, duv_dx, duv_dy, generated, generated_dx, generated_dy,\n"
        "object_position, uv_tangent, interpolated_normal, object_normal, dbary_dx, dbary_dy,\n"
        "object_location, object_color ((N, 3)); dP, tangent_sign, bary_u, bary_v, object_random,\n"
        "object_index, material_index, object_alpha, random_per_island, ray_length, ray_depth, diffuse_depth,\n"
        "glossy_depth, transparent_depth, transmission_depth, backfacing (0/1), path_flags ((N,));\n"
        "world_to_ndc ((N, 16), row-major); triangle ((N, 9): its 3 world-space vertices).\n"
        "object_matrix, camera_matrix: 4x4 object-to-world and camera-to-world matrices.");
  m.def("set_program_emitters", &set_program_emitters, py::arg("enabled"),
        "For tests: whether emission a shading program varies over a surface is a light\n"
        "next-event estimation samples (default True); scenes committed afterwards follow it.");
  m.def("shader_warnings", &compile_warnings, py::arg("graph"), py::arg("material") = "test",
        "The warnings compiling a material's node graph gives.");
}

}  // namespace strata::bindings
