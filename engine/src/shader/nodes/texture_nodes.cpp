// Procedural textures: Noise, Voronoi, Musgrave, Wave, Magic, Brick, Checker, Gradient, White Noise: their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"

namespace strata::shader {

bool compile_texture_node(NodeCompiler& c) {
  (void)c;
  return false;
}

}  // namespace strata::shader
