// The shader half of a graph compiled into the program's closures and emission
// (see closure_compiler.cpp).
#pragma once

#include <string>
#include <vector>

#include "graph_compiler.h"

namespace strata::shader {

struct CompiledSurface {
  std::vector<ProgramClosure> closures;
  ShaderReg emission = kNoReg;
};

/// The closures reached from input `input` of node `output_node` (a Material Output's
/// "Surface").
CompiledSurface compile_surface(GraphCompiler& gc, int output_node, const std::string& input);

}  // namespace strata::shader
