// Math, Vector Math, Map Range, Clamp, Separate/Combine XYZ: their instructions, from
// the nodes' settings and inputs.
#include "../graph_compiler.h"
#include "math_eval.h"

namespace strata::shader {

namespace {

/// Blender's names of MathOperation's values, in its order.
const std::vector<std::string> kMathOperations = {
    "ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "POWER", "LOGARITHM", "SQRT", "INVERSE_SQRT",
    "ABSOLUTE", "EXPONENT", "MINIMUM", "MAXIMUM", "LESS_THAN", "GREATER_THAN", "SIGN", "COMPARE", "SMOOTH_MIN",
    "SMOOTH_MAX", "ROUND", "FLOOR", "CEIL", "TRUNC", "FRACT", "MODULO", "WRAP", "SNAP", "PINGPONG", "SINE",
    "COSINE", "TANGENT", "ARCSINE", "ARCCOSINE", "ARCTANGENT", "ARCTAN2", "SINH", "COSH", "TANH", "RADIANS",
    "DEGREES"};

void compile_math(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Math;
  ins.mode = mode_of(c, "operation", kMathOperations);
  ins.mode2 = c.number("use_clamp") != 0 ? 1 : 0;
  ins.in[0] = c.in_float("Value");
  ins.in[1] = c.in_float("Value_001");
  ins.in[2] = c.in_float("Value_002");
  c.out("Value", c.emit(ins, 1)[0]);
}

void compile_separate_xyz(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::SeparateXyz;
  ins.in[0] = c.in_vector("Vector");
  const auto out = c.emit(ins, 3);
  c.out("X", out[0]);
  c.out("Y", out[1]);
  c.out("Z", out[2]);
}

void compile_combine_xyz(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::CombineXyz;
  ins.in[0] = c.in_float("X");
  ins.in[1] = c.in_float("Y");
  ins.in[2] = c.in_float("Z");
  c.out("Vector", c.emit(ins, 1)[0]);
}

}  // namespace

bool compile_math_node(NodeCompiler& c) {
  const std::string& type = c.node().type;
  if (type == "ShaderNodeMath") {
    compile_math(c);
    return true;
  }
  if (type == "ShaderNodeSeparateXYZ") {
    compile_separate_xyz(c);
    return true;
  }
  if (type == "ShaderNodeCombineXYZ") {
    compile_combine_xyz(c);
    return true;
  }
  return false;
}

}  // namespace strata::shader
