// Conversion of a node graph, as the add-on serialises it, into the core's
// ShaderGraphDesc (strict: wrong types raise, naming the material and node).
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "strata/scene/scene_desc.h"
#include "strata/shader/shader_graph.h"

namespace strata::bindings {

namespace py = pybind11;

/// `graph`: {"nodes": [node, ...], "output": index of the output node}; node:
/// {"type": bl_idname, "name": str, "strings": {key: str}, "numbers": {key: float},
/// "arrays": {key: [float, ...]}, "inputs": [socket, ...], "outputs": [socket, ...]};
/// socket: {"id": identifier, "type": "VALUE"|"INT"|"BOOLEAN"|"VECTOR"|"RGBA"|"SHADER",
/// "value": float or up to 4 floats, "from_node": index, "from_output": identifier}
/// (the last two only for a linked input).
ShaderGraphDesc to_shader_graph(py::handle graph, const std::string& material);

/// SceneDesc.add_material_graph: compiles the graph now (its warnings and what the
/// meshes must provide go back to the add-on), adds the material and returns
/// (index, warnings, needs {"uv", "tangents", "generated"}).
py::tuple add_material_graph(SceneDesc& scene, const std::string& name, py::handle graph, int pass_index);

}  // namespace strata::bindings
