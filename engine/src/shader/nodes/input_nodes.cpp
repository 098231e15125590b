// Input nodes: Texture Coordinate, Geometry, Object Info, Layer Weight, Fresnel, Light Path, Camera Data, UV Map, Tangent, Attribute, Vertex Color, Wireframe: their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"
#include "input_eval.h"

namespace strata::shader {

namespace {

/// Value and RGB nodes: their output's own value, a constant.
void compile_constant(NodeCompiler& c) {
  for (const ShaderSocketDesc& o : c.node().outputs)
    c.out(o.id, c.compiler().constant(Vec3(o.value[0], o.value[1], o.value[2])));
}

/// One instruction per output read (the others are removed as dead code).
void compile_tex_coord(NodeCompiler& c) {
  const std::pair<const char*, TexCoordOutput> outputs[] = {
      {"Generated", TexCoordOutput::Generated}, {"Normal", TexCoordOutput::Normal},
      {"UV", TexCoordOutput::UV},               {"Object", TexCoordOutput::Object},
      {"Camera", TexCoordOutput::Camera},       {"Window", TexCoordOutput::Window},
      {"Reflection", TexCoordOutput::Reflection}};
  for (const auto& [id, output] : outputs) {
    ShaderInstruction ins;
    ins.op = ShaderOp::TexCoord;
    ins.mode = std::uint8_t(output);
    c.out(id, c.emit(ins, 1, true)[0]);
  }
  if (c.node().arrays.count("object.matrix_world") != 0)
    c.warn("the From object of the Object output is not supported yet; using this object");
  c.needs().uv = c.needs().generated = true;
}

}  // namespace

bool compile_input_node(NodeCompiler& c) {
  const std::string& type = c.node().type;
  if (type == "ShaderNodeValue" || type == "ShaderNodeRGB") {
    compile_constant(c);
    return true;
  }
  if (type == "ShaderNodeTexCoord") {
    compile_tex_coord(c);
    return true;
  }
  return false;
}

}  // namespace strata::shader
