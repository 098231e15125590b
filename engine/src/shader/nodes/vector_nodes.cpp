// Vector nodes: Mapping, Vector Rotate, Vector Transform, Normal, Normal Map, Bump (and Bump's offsets of the point), Displacement, Vector Displacement: their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"
#include <limits>
#include <tuple>

#include "displacement_bump.h"
#include "input_eval.h"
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

void compile_displacement(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Displacement;
  ins.mode = mode_of(c, "space", {"OBJECT", "WORLD"});
  ins.in[0] = c.in_float("Height");
  ins.in[1] = c.in_float("Midlevel", 0.5f);
  ins.in[2] = c.in_float("Scale", 1.0f);
  if (c.linked("Normal")) ins.in[3] = c.in_vector("Normal");
  c.out("Displacement", c.emit(ins, 1, true)[0]);
}

void compile_vector_displacement(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::VectorDisplacement;
  ins.mode = mode_of(c, "space", {"TANGENT", "OBJECT", "WORLD"});
  ins.in[0] = c.in_color("Vector");
  ins.in[1] = c.in_float("Midlevel");
  ins.in[2] = c.in_float("Scale", 1.0f);
  if (ins.mode == std::uint8_t(VectorDisplacementSpace::Tangent)) {
    c.needs().tangent = c.needs().uv = true;
    if (!c.setting("uv_map").empty()) c.warn("the UV map '" + c.setting("uv_map") + "' is read as the active UV map");
  }
  c.out("Displacement", c.emit(ins, 1, true)[0]);
}

/// The contexts of one Bump (or Displacement) at node `node`: its dx and dy offsets and
/// (for Displacement) its own centre; unique per node and per enclosing context.
class BumpContexts {
 public:
  BumpContexts(GraphCompiler& gc, int node)
      : gc_(gc), outer_(gc.bump_context()), per_level_(3 * int(gc.graph().nodes.size()) + 1), node_(node) {}
  /// Whether the contexts' numbers would overflow (Bumps nested several deep).
  bool too_deep() const { return outer_ >= (std::numeric_limits<int>::max() - per_level_) / per_level_; }
  /// 0: dx, 1: dy, 2: the displacement's centre.
  int context(int which) const { return outer_ * per_level_ + 3 * node_ + 1 + which; }
  /// Where the centre of the offset `context` is evaluated: the enclosing context of a
  /// Bump, the displacement's own centre; -1 when `context` is no offset.
  static int centre_of(const GraphCompiler& gc, int context) {
    if (context <= 0) return -1;
    const int per_level = 3 * int(gc.graph().nodes.size()) + 1;
    const int outer = context / per_level, rest = context % per_level - 1;
    const int owner = rest / 3, which = rest % 3;
    if (which == 2) return -1;
    return owner == gc.graph().output ? outer * per_level + 3 * owner + 3 : outer;
  }

  /// `input` of the node (id) compiled at the point moved by offset `which`, between a
  /// BumpEnter and a BumpLeave; returns the height and BumpLeave's token.
  std::pair<ShaderReg, ShaderReg> at_offset(int which, const std::string& id, SocketType type) {
    ShaderInstruction enter;
    enter.op = ShaderOp::BumpEnter;
    enter.mode = std::uint8_t(which);
    const auto saved = gc_.emit(enter, 5, true);
    gc_.set_bump_context(context(which));
    const ShaderReg height = gc_.input(node_, id, type);
    gc_.set_bump_context(outer_);
    ShaderInstruction leave;
    leave.op = ShaderOp::BumpLeave;
    for (int i = 0; i < 5; ++i) leave.in[std::size_t(i)] = saved[std::size_t(i)];
    return {height, gc_.emit(leave, 1, true)[0]};
  }

 private:
  GraphCompiler& gc_;
  int outer_, per_level_, node_;
};

/// The Normal input, or the shading normal where it is not linked.
ShaderReg normal_or_shading_normal(NodeCompiler& c) {
  if (c.linked("Normal")) return c.in_vector("Normal");
  ShaderInstruction normal;
  normal.op = ShaderOp::Geometry;
  normal.mode = std::uint8_t(GeometryOutput::Normal);
  return c.emit(normal, 1, true)[0];
}

/// Bump: the Height input compiled three times, as Cycles does: at the point and, in
/// contexts of their own, with the point moved by its dx and dy offsets (BumpEnter ..
/// BumpLeave around each). Bump reads the tokens BumpLeave writes, so dead-code
/// removal keeps the moves.
void compile_bump(NodeCompiler& c, int node) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Bump;
  ins.mode = c.number("invert") != 0 ? 1 : 0;
  GraphCompiler& gc = c.compiler();
  if (const int centre = BumpContexts::centre_of(gc, gc.bump_context()); centre >= 0) {
    // A Bump inside another's offset: Cycles gives it the value it has at the centre.
    const int offset = gc.bump_context();
    gc.set_bump_context(centre);
    const Value at_centre = gc.output(node, "Normal");
    gc.set_bump_context(offset);
    c.out("Normal", at_centre.reg);
    return;
  }
  ins.in[0] = c.in_float("Height");
  if (gc.is_constant(ins.in[0])) {
    // A constant height: Cycles' constant folding makes the output the Normal input.
    c.out("Normal", normal_or_shading_normal(c));
    return;
  }
  ins.in[1] = ins.in[2] = ins.in[0];
  BumpContexts contexts(gc, node);
  if (contexts.too_deep()) {
    c.warn("Bump nodes nested too deep; the inner ones are flat");
  } else {
    for (int which = 0; which < 2; ++which)
      std::tie(ins.in[std::size_t(1 + which)], ins.in[std::size_t(6 + which)]) =
          contexts.at_offset(which, "Height", SocketType::Float);
    c.needs().derivatives = true;
  }
  ins.in[3] = c.in_float("Strength", 1.0f);
  ins.in[4] = c.in_float("Distance", 1.0f);
  if (c.linked("Normal")) ins.in[5] = c.in_vector("Normal");
  c.out("Normal", c.emit(ins, 1, true)[0]);
}

}  // namespace

ShaderReg compile_displacement_bump(GraphCompiler& gc, int output_node) {
  const ShaderSocketDesc* d = gc.graph().nodes[std::size_t(output_node)].input("Displacement");
  if (d == nullptr || !d->linked()) return kNoReg;
  BumpContexts contexts(gc, output_node);
  ShaderInstruction ins;
  ins.op = ShaderOp::Bump;
  ins.mode2 = 1;  // heights along the normal
  // The centre in a context of its own too: the surface's nodes run after the normal is
  // set and must not share the displacement's values of it.
  gc.set_bump_context(contexts.context(2));
  ins.in[0] = gc.input(output_node, "Displacement", SocketType::Vector);
  gc.set_bump_context(0);
  if (gc.is_constant(ins.in[0])) return kNoReg;  // folded away, as Cycles folds it before bumping
  for (int which = 0; which < 2; ++which)
    std::tie(ins.in[std::size_t(1 + which)], ins.in[std::size_t(6 + which)]) =
        contexts.at_offset(which, "Displacement", SocketType::Vector);
  ins.in[3] = gc.constant(1.0f);  // Cycles' automatic Bump: strength 1, distance 1
  ins.in[4] = gc.constant(1.0f);
  gc.program().needs.derivatives = true;
  ShaderInstruction set_normal;
  set_normal.op = ShaderOp::SetNormal;
  set_normal.in[0] = gc.emit(ins, 1, true)[0];
  return gc.emit(set_normal, 1, true)[0];
}

bool compile_vector_node(NodeCompiler& c) {
  const std::string& type = c.node().type;
  if (type == "ShaderNodeMapping") compile_mapping(c);
  else if (type == "ShaderNodeVectorRotate") compile_vector_rotate(c);
  else if (type == "ShaderNodeVectorTransform") compile_vector_transform(c);
  else if (type == "ShaderNodeNormal") compile_normal(c);
  else if (type == "ShaderNodeNormalMap") compile_normal_map(c);
  else if (type == "ShaderNodeDisplacement") compile_displacement(c);
  else if (type == "ShaderNodeVectorDisplacement") compile_vector_displacement(c);
  else if (type == "ShaderNodeBump") compile_bump(c, int(&c.node() - c.compiler().graph().nodes.data()));
  else return false;
  return true;
}

}  // namespace strata::shader
