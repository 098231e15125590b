// From a node graph (shader/shader_graph.h) to a shading program
// (shader/shader_program.h): Blender's implicit socket conversions, constant folding
// (with the instructions' own code, so folded and run values agree bit for bit),
// common sub-expressions merged and dead instructions removed. A graph that folds to
// constants gives a program without instructions: its closures are the material.
#pragma once

#include <string>
#include <vector>

#include "strata/shader/shader_graph.h"
#include "strata/shader/shader_program.h"

namespace strata {

/// Compiles a material's graph from its output node's Surface input. Problems Cycles
/// tolerates become warnings naming the material and node (the node then gives its
/// default output, as in Cycles); a graph that cannot be a program (too large, bad
/// indices) throws strata::Error naming the material.
ShaderProgram compile_material_graph(const ShaderGraphDesc& graph, const std::string& material,
                                     std::size_t texture_count, std::vector<std::string>& warnings);

}  // namespace strata
