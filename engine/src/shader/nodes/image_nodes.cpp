// The Image Texture node: their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"

namespace strata::shader {

bool compile_image_node(NodeCompiler& c) {
  (void)c;
  return false;
}

}  // namespace strata::shader
