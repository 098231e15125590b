// Vector nodes: Mapping, Vector Rotate, Vector Transform, Normal, Normal Map, Bump (and Bump's offsets of the point): their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"
#include "vector_eval.h"

namespace strata::shader {

namespace {

void compile_mapping(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Mapping;
  ins.mode = mode_of(c, "vector_type", {"POINT", "TEXTURE", "VECTOR", "NORMAL"});
  ins.in[0] = c.in_vector("Vector");
  ins.in[1] = c.in_vector("Location");  // absent (0) for Vector and Normal
  ins.in[2] = c.in_vector("Rotation");
  ins.in[3] = c.in("Scale", SocketType::Vector, Vec3(1.0f));
  c.out("Vector", c.emit(ins, 1)[0]);
}

void compile_vector_rotate(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::VectorRotate;
  ins.mode = mode_of(c, "rotation_type", {"AXIS_ANGLE", "X_AXIS", "Y_AXIS", "Z_AXIS", "EULER_XYZ"});
  ins.mode2 = c.number("invert") != 0 ? 1 : 0;
  ins.in[0] = c.in_vector("Vector");
  ins.in[1] = c.in_vector("Center");
  ins.in[2] = c.in("Axis", SocketType::Vector, Vec3(0, 0, 1));
  ins.in[3] = c.in_float("Angle");
  ins.in[4] = c.in_vector("Rotation");
  c.out("Vector", c.emit(ins, 1)[0]);
}

void compile_vector_transform(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::VectorTransform;
  ins.mode = mode_of(c, "vector_type", {"POINT", "VECTOR", "NORMAL"});
  const std::vector<std::string> spaces{"WORLD", "OBJECT", "CAMERA"};
  ins.mode2 = std::uint8_t(mode_of(c, "convert_from", spaces) * 3 + mode_of(c, "convert_to", spaces));
  ins.in[0] = c.in_vector("Vector");
  c.out("Vector", c.emit(ins, 1, true)[0]);
  c.needs().camera = true;
}

/// The node's direction is its Normal output's value (Blender keeps it there).
void compile_normal(NodeCompiler& c) {
  const ShaderSocketDesc* o = c.node().output("Normal");
  const Vec3 direction = o != nullptr ? Vec3(o->value[0], o->value[1], o->value[2]) : Vec3(0, 0, 1);
  ShaderInstruction ins;
  ins.op = ShaderOp::Normal;
  ins.in[0] = c.in_vector("Normal");
  ins.in[1] = c.compiler().constant(direction);
  const auto out = c.emit(ins, 2);
  c.out("Normal", out[0]);
  c.out("Dot", out[1]);
}

void compile_normal_map(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::NormalMap;
  ins.mode = mode_of(c, "space", {"TANGENT", "OBJECT", "WORLD", "BLENDER_OBJECT", "BLENDER_WORLD"});
  ins.in[0] = c.in_color("Color");
  ins.in[1] = c.in_float("Strength", 1.0f);
  if (ins.mode == std::uint8_t(NormalMapSpace::Tangent)) {
    c.needs().tangent = c.needs().uv = true;
    if (!c.setting("uv_map").empty()) c.warn("the UV map '" + c.setting("uv_map") + "' is read as the active UV map");
  }
  c.out("Normal", c.emit(ins, 1, true)[0]);
}

/// Bump: the Height input compiled three times, as Cycles does: at the point and, in
/// contexts of their own, with the point moved by its dx and dy offsets (BumpEnter ..
/// BumpLeave around each). Bump reads the tokens BumpLeave writes, so dead-code
/// removal keeps the moves.
void compile_bump(NodeCompiler& c, int node) {
  GraphCompiler& gc = c.compiler();
  ShaderInstruction ins;
  ins.op = ShaderOp::Bump;
  ins.mode = c.number("invert") != 0 ? 1 : 0;
  ins.in[0] = c.in_float("Height");
  ins.in[1] = ins.in[2] = ins.in[0];
  if (c.linked("Height")) {
    const int outer = gc.bump_context();
    const int per_level = 2 * int(c.compiler().graph().nodes.size()) + 1;
    if (outer > (1 << 24) / per_level) {
      c.warn("Bump nodes nested too deep; the inner ones are flat");
    } else {
      for (int which = 0; which < 2; ++which) {
        ShaderInstruction enter;
        enter.op = ShaderOp::BumpEnter;
        enter.mode = std::uint8_t(which);
        const auto saved = c.emit(enter, 5, true);
        gc.set_bump_context(outer * per_level + 2 * node + 1 + which);
        ins.in[std::size_t(1 + which)] = c.in_float("Height");
        gc.set_bump_context(outer);
        ShaderInstruction leave;
        leave.op = ShaderOp::BumpLeave;
        for (int i = 0; i < 5; ++i) leave.in[std::size_t(i)] = saved[std::size_t(i)];
        ins.in[std::size_t(6 + which)] = c.emit(leave, 1, true)[0];
      }
      c.needs().derivatives = true;
    }
  }
  ins.in[3] = c.in_float("Strength", 1.0f);
  ins.in[4] = c.in_float("Distance", 1.0f);
  if (c.linked("Normal")) ins.in[5] = c.in_vector("Normal");
  c.out("Normal", c.emit(ins, 1, true)[0]);
}

}  // namespace

bool compile_vector_node(NodeCompiler& c) {
  const std::string& type = c.node().type;
  if (type == "ShaderNodeMapping") compile_mapping(c);
  else if (type == "ShaderNodeVectorRotate") compile_vector_rotate(c);
  else if (type == "ShaderNodeVectorTransform") compile_vector_transform(c);
  else if (type == "ShaderNodeNormal") compile_normal(c);
  else if (type == "ShaderNodeNormalMap") compile_normal_map(c);
  else if (type == "ShaderNodeBump") compile_bump(c, int(&c.node() - c.compiler().graph().nodes.data()));
  else return false;
  return true;
}

}  // namespace strata::shader
