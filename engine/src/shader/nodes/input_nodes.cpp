// Input nodes: Texture Coordinate, Geometry, Object Info, Layer Weight, Fresnel, Light Path, Camera Data, UV Map, Tangent, Attribute, Vertex Color, Wireframe: their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"

namespace strata::shader {

namespace {

/// Value and RGB nodes: their output's own value, a constant.
void compile_constant(NodeCompiler& c) {
  for (const ShaderSocketDesc& o : c.node().outputs)
    c.out(o.id, c.compiler().constant(Vec3(o.value[0], o.value[1], o.value[2])));
}

}  // namespace

bool compile_input_node(NodeCompiler& c) {
  const std::string& type = c.node().type;
  if (type == "ShaderNodeValue" || type == "ShaderNodeRGB") {
    compile_constant(c);
    return true;
  }
  return false;
}

}  // namespace strata::shader
