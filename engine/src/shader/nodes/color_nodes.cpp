// Colour and converter nodes: Mix, Invert, Gamma, Bright/Contrast, Hue/Saturation, RGB to BW, Color Ramp, curves, Separate/Combine Color, Blackbody, Wavelength: their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"
#include "color_eval.h"

namespace strata::shader {

namespace {

/// Blender's names of the blend types, in MixBlend's order.
const std::vector<std::string> kBlendTypes = {
    "MIX", "DARKEN", "MULTIPLY", "BURN", "LIGHTEN", "SCREEN", "DODGE", "ADD", "OVERLAY", "SOFT_LIGHT",
    "LINEAR_LIGHT", "DIFFERENCE", "SUBTRACT", "DIVIDE", "HUE", "SATURATION", "COLOR", "VALUE"};

const std::vector<std::string> kColorModels = {"RGB", "HSV", "HSL"};

/// The Mix node of Blender 3.4: a float, a vector (by a float or a per-component
/// factor) or a colour with a blend type; only the data type's sockets are enabled.
void compile_mix(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Mix;
  const bool clamp_factor = c.number("clamp_factor", 1) != 0;
  const std::string data_type = c.setting("data_type", "FLOAT");
  MixKind kind = MixKind::Float;
  std::string suffix = "_Float";
  if (data_type == "VECTOR") {
    kind = c.setting("factor_mode", "UNIFORM") == "NON_UNIFORM" ? MixKind::VectorNonUniform : MixKind::Vector;
    suffix = "_Vector";
  } else if (data_type == "RGBA") {
    kind = MixKind::Color;
    suffix = "_Color";
    ins.mode = mode_of(c, "blend_type", kBlendTypes);
    if (c.number("clamp_result") != 0) ins.mode2 |= kMixClampResult;
  } else if (data_type != "FLOAT") {
    c.warn("data_type '" + data_type + "' is not supported; using 'FLOAT'");
  }
  ins.mode2 |= std::uint8_t(kind);
  if (clamp_factor) ins.mode2 |= kMixClampFactor;
  const SocketType type = kind == MixKind::Float ? SocketType::Float
                          : kind == MixKind::Color ? SocketType::Color
                                                   : SocketType::Vector;
  ins.in[0] = kind == MixKind::VectorNonUniform ? c.in("Factor_Vector", SocketType::Vector, Vec3(0.5f))
                                                : c.in_float("Factor_Float", 0.5f);
  ins.in[1] = c.in("A" + suffix, type);
  ins.in[2] = c.in("B" + suffix, type);
  c.out("Result" + suffix, c.emit(ins, 1)[0]);
}

/// The legacy MixRGB: always a clamped factor; use_clamp clamps the result.
void compile_mix_rgb(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Mix;
  ins.mode = mode_of(c, "blend_type", kBlendTypes);
  ins.mode2 = std::uint8_t(MixKind::Color) | kMixClampFactor;
  if (c.number("use_clamp") != 0) ins.mode2 |= kMixClampResult;
  ins.in[0] = c.in_float("Fac", 0.5f);
  ins.in[1] = c.in_color("Color1");
  ins.in[2] = c.in_color("Color2");
  c.out("Color", c.emit(ins, 1)[0]);
}

/// An instruction of `op` over the inputs `ids` (of the types given) with one output.
ShaderReg emit_simple(NodeCompiler& c, ShaderOp op, const std::vector<std::pair<std::string, SocketType>>& ids,
                      std::uint8_t mode = 0) {
  ShaderInstruction ins;
  ins.op = op;
  ins.mode = mode;
  for (std::size_t i = 0; i < ids.size(); ++i) ins.in[i] = c.in(ids[i].first, ids[i].second);
  return c.emit(ins, 1)[0];
}

void compile_hue_saturation(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::HueSaturation;
  ins.in[0] = c.in_float("Hue", 0.5f);
  ins.in[1] = c.in_float("Saturation", 1.0f);
  ins.in[2] = c.in_float("Value", 1.0f);
  ins.in[3] = c.in_float("Fac", 1.0f);
  ins.in[4] = c.in_color("Color");
  c.out("Color", c.emit(ins, 1)[0]);
}

/// Color Ramp: Cycles looks the ramp up in the table Blender's evaluation gives (the
/// serialiser exports it), linearly between entries unless the ramp is Constant.
void compile_color_ramp(NodeCompiler& c) {
  const auto it = c.node().arrays.find("color_ramp.table");
  if (it == c.node().arrays.end() || it->second.size() < 8 || it->second.size() % 4 != 0) {
    c.warn("the Color Ramp has no table; using black");
    return;
  }
  std::vector<float> data{float(it->second.size() / 4)};
  data.insert(data.end(), it->second.begin(), it->second.end());
  ShaderInstruction ins;
  ins.op = ShaderOp::ColorRamp;
  ins.mode = c.setting("color_ramp.interpolation") == "CONSTANT" ? 0 : 1;
  ins.data = c.compiler().add_data(data);
  ins.in[0] = c.in_float("Fac", 0.5f);
  const auto out = c.emit(ins, 2);
  c.out("Color", out[0]);
  c.out("Alpha", out[1]);
}

/// The curve mapping `mapping`'s table of `components` per entry as a curve
/// instruction's data (min x, max x, entry count, entries), and whether it
/// extrapolates beyond its x range (Extend: Extrapolated) or holds its ends; false
/// without a table.
bool curve_data(NodeCompiler& c, std::size_t components, ShaderInstruction& ins) {
  const auto it = c.node().arrays.find("mapping.table");
  if (it == c.node().arrays.end() || it->second.size() < 2 * components || it->second.size() % components != 0) {
    c.warn("the curve mapping has no table; the node passes its input through");
    return false;
  }
  std::vector<float> data{float(c.number("mapping.min_x", 0.0)), float(c.number("mapping.max_x", 1.0)),
                          float(it->second.size() / components)};
  data.insert(data.end(), it->second.begin(), it->second.end());
  ins.data = c.compiler().add_data(data);
  ins.mode = c.setting("mapping.extend", "EXTRAPOLATED") == "EXTRAPOLATED" ? 1 : 0;
  return true;
}

void compile_curves(NodeCompiler& c, ShaderOp op, const std::string& id, SocketType type) {
  ShaderInstruction ins;
  ins.op = op;
  ins.in[0] = c.in_float(op == ShaderOp::FloatCurve ? "Factor" : "Fac", 1.0f);
  ins.in[1] = c.in(id, type, Vec3(type == SocketType::Float ? 1.0f : 0.0f));
  if (!curve_data(c, op == ShaderOp::FloatCurve ? 1 : 3, ins)) {
    c.out(id, ins.in[1]);
    return;
  }
  c.out(id, c.emit(ins, 1)[0]);
}

void compile_separate(NodeCompiler& c, const std::string& input, const std::array<std::string, 3>& outputs,
                      std::uint8_t model) {
  ShaderInstruction ins;
  ins.op = ShaderOp::SeparateColor;
  ins.mode = model;
  ins.in[0] = c.in_color(input);
  const auto out = c.emit(ins, 3);
  for (std::size_t i = 0; i < 3; ++i) c.out(outputs[i], out[i]);
}

void compile_combine(NodeCompiler& c, const std::array<std::string, 3>& inputs, const std::string& output,
                     std::uint8_t model) {
  ShaderInstruction ins;
  ins.op = ShaderOp::CombineColor;
  ins.mode = model;
  for (std::size_t i = 0; i < 3; ++i) ins.in[i] = c.in_float(inputs[i]);
  c.out(output, c.emit(ins, 1)[0]);
}

constexpr auto kRgb = std::uint8_t(ColorModel::Rgb);
constexpr auto kHsv = std::uint8_t(ColorModel::Hsv);

}  // namespace

bool compile_color_node(NodeCompiler& c) {
  const std::string& type = c.node().type;
  const auto F = SocketType::Float;
  const auto C = SocketType::Color;
  if (type == "ShaderNodeMix") {
    compile_mix(c);
  } else if (type == "ShaderNodeMixRGB") {
    compile_mix_rgb(c);
  } else if (type == "ShaderNodeInvert") {
    c.out("Color", emit_simple(c, ShaderOp::Invert, {{"Fac", F}, {"Color", C}}));
  } else if (type == "ShaderNodeGamma") {
    c.out("Color", emit_simple(c, ShaderOp::Gamma, {{"Color", C}, {"Gamma", F}}));
  } else if (type == "ShaderNodeBrightContrast") {
    c.out("Color", emit_simple(c, ShaderOp::BrightContrast, {{"Color", C}, {"Bright", F}, {"Contrast", F}}));
  } else if (type == "ShaderNodeHueSaturation") {
    compile_hue_saturation(c);
  } else if (type == "ShaderNodeRGBToBW") {
    c.out("Val", emit_simple(c, ShaderOp::RgbToBw, {{"Color", C}}));
  } else if (type == "ShaderNodeValToRGB") {
    compile_color_ramp(c);
  } else if (type == "ShaderNodeRGBCurve") {
    compile_curves(c, ShaderOp::RgbCurves, "Color", C);
  } else if (type == "ShaderNodeVectorCurve") {
    compile_curves(c, ShaderOp::VectorCurves, "Vector", SocketType::Vector);
  } else if (type == "ShaderNodeFloatCurve") {
    compile_curves(c, ShaderOp::FloatCurve, "Value", F);
  } else if (type == "ShaderNodeSeparateColor") {
    compile_separate(c, "Color", {"Red", "Green", "Blue"}, mode_of(c, "mode", kColorModels));
  } else if (type == "ShaderNodeCombineColor") {
    compile_combine(c, {"Red", "Green", "Blue"}, "Color", mode_of(c, "mode", kColorModels));
  } else if (type == "ShaderNodeSeparateRGB") {
    compile_separate(c, "Image", {"R", "G", "B"}, kRgb);
  } else if (type == "ShaderNodeCombineRGB") {
    compile_combine(c, {"R", "G", "B"}, "Image", kRgb);
  } else if (type == "ShaderNodeSeparateHSV") {
    compile_separate(c, "Color", {"H", "S", "V"}, kHsv);
  } else if (type == "ShaderNodeCombineHSV") {
    compile_combine(c, {"H", "S", "V"}, "Color", kHsv);
  } else if (type == "ShaderNodeBlackbody") {
    c.out("Color", emit_simple(c, ShaderOp::Blackbody, {{"Temperature", F}}));
  } else if (type == "ShaderNodeWavelength") {
    c.out("Color", emit_simple(c, ShaderOp::Wavelength, {{"Wavelength", F}}));
  } else {
    return false;
  }
  return true;
}

}  // namespace strata::shader
