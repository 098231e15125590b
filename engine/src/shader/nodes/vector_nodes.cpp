// Vector nodes: Mapping, Vector Rotate, Vector Transform, Normal, Normal Map, Bump (and Bump's offsets of the point): their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"

namespace strata::shader {

bool compile_vector_node(NodeCompiler& c) {
  (void)c;
  return false;
}

}  // namespace strata::shader
