// The shader compiler: folding, merging, dead code, closures from Mix and Add Shader,
// and bad graphs that must warn or throw, never crash.
#include "strata/shader/shader_compiler.h"

#include <gtest/gtest.h>

#include "strata/core/error.h"
#include "strata/shader/shader_vm.h"

namespace strata {
namespace {

ShaderSocketDesc socket(const std::string& id, SocketType type, float x = 0, float y = 0, float z = 0) {
  ShaderSocketDesc s;
  s.id = id;
  s.type = type;
  s.value = {x, y, z, 1};
  return s;
}

ShaderSocketDesc link(const std::string& id, SocketType type, int from, const std::string& output) {
  ShaderSocketDesc s = socket(id, type);
  s.from_node = from;
  s.from_output = output;
  return s;
}

ShaderNodeDesc node(const std::string& type, std::vector<ShaderSocketDesc> inputs,
                    std::vector<ShaderSocketDesc> outputs) {
  ShaderNodeDesc n;
  n.type = type;
  n.name = type;
  n.inputs = std::move(inputs);
  n.outputs = std::move(outputs);
  return n;
}

ShaderNodeDesc math(const std::string& op, ShaderSocketDesc a, ShaderSocketDesc b) {
  ShaderNodeDesc n = node("ShaderNodeMath", {std::move(a), std::move(b), socket("Value_002", SocketType::Float)},
                          {socket("Value", SocketType::Float)});
  n.strings["operation"] = op;
  return n;
}

ShaderNodeDesc output(int from, const std::string& id) {
  return node("ShaderNodeOutputMaterial", {link("Surface", SocketType::Shader, from, id)}, {});
}

ShaderNodeDesc diffuse(ShaderSocketDesc color) {
  return node("ShaderNodeBsdfDiffuse", {std::move(color), socket("Roughness", SocketType::Float)},
              {socket("BSDF", SocketType::Shader)});
}

TEST(ShaderCompiler, FoldsConstantMathIntoTheClosure) {
  ShaderGraphDesc g;
  g.nodes.push_back(math("MULTIPLY", socket("Value", SocketType::Float, 0.25f), socket("Value_001", SocketType::Float, 2)));
  g.nodes.push_back(diffuse(link("Color", SocketType::Color, 0, "Value")));
  g.nodes.push_back(output(1, "BSDF"));
  g.output = 2;
  std::vector<std::string> warnings;
  const ShaderProgram p = compile_material_graph(g, "m", 0, warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_TRUE(p.is_constant());
  ASSERT_EQ(p.closures.size(), 1u);
  EXPECT_EQ(p.closures[0].base.type, ClosureType::Diffuse);
  EXPECT_FLOAT_EQ(p.closures[0].base.color.g, 0.5f);  // float to colour: a grey
  EXPECT_EQ(p.closures[0].params[std::size_t(ClosureParam::Color)], kNoReg);
}

TEST(ShaderCompiler, MixShaderWeightsAndZeroWeightClosuresDropped) {
  ShaderGraphDesc g;
  g.nodes.push_back(diffuse(socket("Color", SocketType::Color, 1, 0, 0)));
  g.nodes.push_back(node("ShaderNodeBsdfGlossy", {socket("Color", SocketType::Color, 1, 1, 1)},
                         {socket("BSDF", SocketType::Shader)}));
  g.nodes.push_back(node("ShaderNodeMixShader",
                         {socket("Fac", SocketType::Float, 0.25f), link("Shader", SocketType::Shader, 0, "BSDF"),
                          link("Shader_001", SocketType::Shader, 1, "BSDF")},
                         {socket("Shader", SocketType::Shader)}));
  g.nodes.push_back(output(2, "Shader"));
  g.output = 3;
  std::vector<std::string> warnings;
  ShaderProgram p = compile_material_graph(g, "m", 0, warnings);
  ASSERT_EQ(p.closures.size(), 2u);
  EXPECT_FLOAT_EQ(p.closures[0].base.weight.r, 0.75f);
  EXPECT_FLOAT_EQ(p.closures[1].base.weight.r, 0.25f);
  g.nodes[2].inputs[0].value[0] = 1.0f;
  p = compile_material_graph(g, "m", 0, warnings);
  ASSERT_EQ(p.closures.size(), 1u);
  EXPECT_EQ(p.closures[0].base.type, ClosureType::Glossy);
}

TEST(ShaderCompiler, ACycleWarnsAndUsesTheDefaultOutput) {
  ShaderGraphDesc g;
  g.nodes.push_back(math("ADD", link("Value", SocketType::Float, 1, "Value"), socket("Value_001", SocketType::Float, 1)));
  g.nodes.push_back(math("ADD", link("Value", SocketType::Float, 0, "Value"), socket("Value_001", SocketType::Float, 1)));
  g.nodes.push_back(diffuse(link("Color", SocketType::Color, 0, "Value")));
  g.nodes.push_back(output(2, "BSDF"));
  g.output = 3;
  std::vector<std::string> warnings;
  const ShaderProgram p = compile_material_graph(g, "m", 0, warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("cyclic"), std::string::npos);
  EXPECT_FLOAT_EQ(p.closures[0].base.color.r, 2.0f);  // (0 + 1) + 1: the cycle broken at its start
}

TEST(ShaderCompiler, UnknownNodesWarnOnceAndBadLinksThrow) {
  ShaderGraphDesc g;
  g.nodes.push_back(node("ShaderNodeMadeUp", {}, {socket("Color", SocketType::Color, 0.1f, 0.2f, 0.3f)}));
  g.nodes.push_back(diffuse(link("Color", SocketType::Color, 0, "Color")));
  g.nodes.push_back(output(1, "BSDF"));
  g.output = 2;
  std::vector<std::string> warnings;
  const ShaderProgram p = compile_material_graph(g, "m", 0, warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("material 'm', node 'ShaderNodeMadeUp'"), std::string::npos);
  EXPECT_FLOAT_EQ(p.closures[0].base.color.b, 0.3f);
  g.nodes[1].inputs[0].from_node = 7;
  EXPECT_THROW(compile_material_graph(g, "m", 0, warnings), Error);
  g.output = -1;
  EXPECT_THROW(compile_material_graph(g, "m", 0, warnings), Error);
}

TEST(ShaderCompiler, SafeMathMakesNoNaN) {
  // Divide by zero, sqrt and log of negatives give 0 as Cycles' safe operations do.
  for (const char* op : {"DIVIDE", "SQRT", "LOGARITHM", "POWER", "MODULO"}) {
    ShaderGraphDesc g;
    g.nodes.push_back(math(op, socket("Value", SocketType::Float, -2.0f), socket("Value_001", SocketType::Float, 0.0f)));
    g.nodes.push_back(node("ShaderNodeEmission",
                           {link("Color", SocketType::Color, 0, "Value"), socket("Strength", SocketType::Float, 1)},
                           {socket("Emission", SocketType::Shader)}));
    g.nodes.push_back(output(1, "Emission"));
    g.output = 2;
    std::vector<std::string> warnings;
    const ShaderProgram p = compile_material_graph(g, "m", 0, warnings);
    EXPECT_TRUE(p.is_constant()) << op;
    EXPECT_EQ(p.constant_emission.x, op == std::string("POWER") ? 1.0f : 0.0f) << op;
  }
}

}  // namespace
}  // namespace strata
