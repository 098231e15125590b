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

/// Blender's names of the Vector Math operations, in VectorMathOperation's order.
const std::vector<std::string> kVectorMathOperations = {
    "ADD", "SUBTRACT", "MULTIPLY", "DIVIDE", "MULTIPLY_ADD", "CROSS_PRODUCT", "PROJECT", "REFLECT", "REFRACT",
    "FACEFORWARD", "DOT_PRODUCT", "DISTANCE", "LENGTH", "SCALE", "NORMALIZE", "ABSOLUTE", "MINIMUM", "MAXIMUM",
    "FLOOR", "CEIL", "FRACTION", "MODULO", "WRAP", "SNAP", "SINE", "COSINE", "TANGENT"};

void compile_vector_math(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::VectorMath;
  ins.mode = mode_of(c, "operation", kVectorMathOperations);
  ins.in[0] = c.in_vector("Vector");
  ins.in[1] = c.in_vector("Vector_001");
  ins.in[2] = c.in_vector("Vector_002");
  ins.in[3] = c.in_float("Scale", 1.0f);
  const auto out = c.emit(ins, 2);
  c.out("Value", out[0]);
  c.out("Vector", out[1]);
}

const std::vector<std::string> kMapRangeTypes = {"LINEAR", "STEPPED", "SMOOTHSTEP", "SMOOTHERSTEP"};

void compile_map_range(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::MapRange;
  ins.mode = mode_of(c, "interpolation_type", kMapRangeTypes);
  ins.mode2 = c.number("clamp") != 0 ? kMapRangeClamp : 0;
  const std::string data_type = c.setting("data_type", "FLOAT");
  if (data_type == "FLOAT_VECTOR") {
    ins.mode2 |= kMapRangeVector;
    ins.in[0] = c.in_vector("Vector");
    ins.in[1] = c.in("From_Min_FLOAT3", SocketType::Vector, Vec3(0.0f));
    ins.in[2] = c.in("From_Max_FLOAT3", SocketType::Vector, Vec3(1.0f));
    ins.in[3] = c.in("To_Min_FLOAT3", SocketType::Vector, Vec3(0.0f));
    ins.in[4] = c.in("To_Max_FLOAT3", SocketType::Vector, Vec3(1.0f));
    ins.in[5] = c.in("Steps_FLOAT3", SocketType::Vector, Vec3(4.0f));
    c.out("Vector", c.emit(ins, 1)[0]);
    return;
  }
  if (data_type != "FLOAT") c.warn("data_type '" + data_type + "' is not supported; using 'FLOAT'");
  ins.in[0] = c.in_float("Value", 1.0f);
  ins.in[1] = c.in_float("From Min", 0.0f);
  ins.in[2] = c.in_float("From Max", 1.0f);
  ins.in[3] = c.in_float("To Min", 0.0f);
  ins.in[4] = c.in_float("To Max", 1.0f);
  ins.in[5] = c.in_float("Steps", 4.0f);
  c.out("Result", c.emit(ins, 1)[0]);
}

void compile_clamp(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Clamp;
  ins.mode = mode_of(c, "clamp_type", {"MINMAX", "RANGE"});
  ins.in[0] = c.in_float("Value", 1.0f);
  ins.in[1] = c.in_float("Min", 0.0f);
  ins.in[2] = c.in_float("Max", 1.0f);
  c.out("Result", c.emit(ins, 1)[0]);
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
  if (type == "ShaderNodeVectorMath") {
    compile_vector_math(c);
    return true;
  }
  if (type == "ShaderNodeMapRange") {
    compile_map_range(c);
    return true;
  }
  if (type == "ShaderNodeClamp") {
    compile_clamp(c);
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
