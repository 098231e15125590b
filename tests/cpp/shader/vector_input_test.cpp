// Input and vector nodes where Cycles' bake of a plane seen by a camera cannot show
// them: Light Path on other rays than a camera ray, the radial tangent about X and Y
// (along a plane's normal), Fresnel, Layer Weight and Normal Map on a back face, Bump's
// moves of the point kept by dead-code removal and undone after the height is read, and
// a constant height.
#include <gtest/gtest.h>

#include <algorithm>

#include "strata/shader/shader_compiler.h"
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

/// `g` with an Emission of node `from`'s output `id` to the output appended, compiled.
ShaderProgram emitting(ShaderGraphDesc g, int from, const std::string& id) {
  g.nodes.push_back(node("ShaderNodeEmission", {link("Color", SocketType::Color, from, id),
                                               socket("Strength", SocketType::Float, 1)},
                         {socket("Emission", SocketType::Shader)}));
  g.nodes.push_back(node("ShaderNodeOutputMaterial",
                         {link("Surface", SocketType::Shader, int(g.nodes.size()) - 1, "Emission")}, {}));
  g.output = int(g.nodes.size()) - 1;
  std::vector<std::string> warnings;
  ShaderProgram p = compile_material_graph(g, "test", 0, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  return p;
}

Vec3 run(const ShaderProgram& p, ShaderGlobals g) {
  std::vector<Vec3> r(p.registers.size());
  run_shader(p, g, r.data());
  return p.raw_emission(r.data());
}

float light_path(const std::string& output, const ShaderGlobals& g) {
  ShaderGraphDesc graph;
  graph.nodes.push_back(node("ShaderNodeLightPath", {}, {socket(output, SocketType::Float)}));
  return run(emitting(graph, 0, output), g).x;
}

TEST(LightPathNode, ReadsTheRaysFlagsAndDepths) {
  ShaderGlobals g;
  g.path_flags = kPathShadow | kPathGlossy | kPathReflect;
  g.ray_depth = 2;
  g.diffuse_depth = 1;
  g.glossy_depth = 3;
  g.transparent_depth = 4;
  g.transmission_depth = 5;
  g.ray_length = 2.5f;
  EXPECT_EQ(light_path("Is Camera Ray", g), 0.0f);
  EXPECT_EQ(light_path("Is Shadow Ray", g), 1.0f);
  EXPECT_EQ(light_path("Is Diffuse Ray", g), 0.0f);
  EXPECT_EQ(light_path("Is Glossy Ray", g), 1.0f);
  EXPECT_EQ(light_path("Is Singular Ray", g), 0.0f);
  EXPECT_EQ(light_path("Is Reflection Ray", g), 1.0f);
  EXPECT_EQ(light_path("Is Transmission Ray", g), 0.0f);
  EXPECT_EQ(light_path("Ray Length", g), 2.5f);
  EXPECT_EQ(light_path("Ray Depth", g), 3.0f);  // a shadow ray counts one bounce more
  EXPECT_EQ(light_path("Diffuse Depth", g), 1.0f);
  EXPECT_EQ(light_path("Glossy Depth", g), 3.0f);
  EXPECT_EQ(light_path("Transparent Depth", g), 4.0f);
  EXPECT_EQ(light_path("Transmission Depth", g), 5.0f);
  g.path_flags = kPathDiffuse | kPathTransmit | kPathSingular;
  EXPECT_EQ(light_path("Ray Depth", g), 2.0f);
  EXPECT_EQ(light_path("Is Diffuse Ray", g), 1.0f);
  EXPECT_EQ(light_path("Is Transmission Ray", g), 1.0f);
  EXPECT_EQ(light_path("Is Singular Ray", g), 1.0f);
  g.path_flags = kPathEmission;
  EXPECT_EQ(light_path("Ray Depth", g), 3.0f);
}

Vec3 radial_tangent(const std::string& axis, const ShaderGlobals& g) {
  ShaderGraphDesc graph;
  graph.nodes.push_back(node("ShaderNodeTangent", {}, {socket("Tangent", SocketType::Vector)}));
  graph.nodes[0].strings["direction_type"] = "RADIAL";
  graph.nodes[0].strings["axis"] = axis;
  return run(emitting(graph, 0, "Tangent"), g);
}

TEST(TangentNode, RadialAboutXAndYIsPerpendicularToTheNormal) {
  ShaderGlobals g;
  g.N = Vec3(0, 0, 1);
  g.generated = Vec3(0.7f, 0.2f, 0.9f);
  // About X: (0, -(z - 0.5), y - 0.5) = (0, -0.4, -0.3), made perpendicular to N.
  const Vec3 x = radial_tangent("X", g);
  EXPECT_NEAR(x.x, 0, 1e-6f);
  EXPECT_NEAR(x.y, -1, 1e-6f);
  EXPECT_NEAR(x.z, 0, 1e-6f);
  // About Y: (-(z - 0.5), 0, x - 0.5) = (-0.4, 0, 0.2).
  const Vec3 y = radial_tangent("Y", g);
  EXPECT_NEAR(y.x, -1, 1e-6f);
  EXPECT_NEAR(y.y, 0, 1e-6f);
  EXPECT_NEAR(y.z, 0, 1e-6f);
}

TEST(FresnelNode, ABackFaceInvertsTheIor) {
  ShaderGraphDesc graph;
  graph.nodes.push_back(node("ShaderNodeFresnel", {socket("IOR", SocketType::Float, 1.5f)},
                             {socket("Fac", SocketType::Float)}));
  const ShaderProgram p = emitting(graph, 0, "Fac");
  ShaderGlobals front;
  front.N = Vec3(0, 0, 1);
  front.I = normalize(Vec3(0.8f, 0, 0.6f));  // cos 0.6: total internal reflection at 1 / 1.5
  ShaderGlobals back = front;
  back.backfacing = true;
  EXPECT_LT(run(p, front).x, 0.2f);
  EXPECT_EQ(run(p, back).x, 1.0f);
}

TEST(NormalMapNode, ABackFaceFlipsTheMappedNormal) {
  ShaderGraphDesc graph;
  graph.nodes.push_back(node("ShaderNodeNormalMap",
                             {socket("Strength", SocketType::Float, 1), socket("Color", SocketType::Color, 0.9f, 0.5f, 0.5f)},
                             {socket("Normal", SocketType::Vector)}));
  graph.nodes[0].strings["space"] = "WORLD";
  const ShaderProgram p = emitting(graph, 0, "Normal");
  ShaderGlobals g;
  EXPECT_EQ(run(p, g), Vec3(1, 0, 0));  // (2 colour - 1) normalized
  g.backfacing = true;
  EXPECT_EQ(run(p, g), Vec3(-1, 0, 0));
}

TEST(LayerWeightNode, ABackFaceInvertsTheFresnelIor) {
  ShaderGraphDesc graph;
  graph.nodes.push_back(node("ShaderNodeLayerWeight", {socket("Blend", SocketType::Float, 0.6f)},
                             {socket("Fresnel", SocketType::Float)}));
  const ShaderProgram p = emitting(graph, 0, "Fresnel");
  ShaderGlobals front;
  front.I = normalize(Vec3(0.8f, 0, 0.6f));
  ShaderGlobals back = front;
  back.backfacing = true;
  // Front: eta = 1 / (1 - blend) = 2.5, partial reflection; back: 0.4, total reflection.
  EXPECT_LT(run(p, front).x, 0.5f);
  EXPECT_EQ(run(p, back).x, 1.0f);
}

TEST(BumpNode, MovesThePointForEachOffsetAndRestoresIt) {
  // Height = u of the UV map: the offsets' heights differ from the centre's by duv.x.
  ShaderGraphDesc graph;
  graph.nodes.push_back(node("ShaderNodeTexCoord", {}, {socket("UV", SocketType::Vector)}));
  graph.nodes.push_back(node("ShaderNodeSeparateXYZ", {link("Vector", SocketType::Vector, 0, "UV")},
                             {socket("X", SocketType::Float)}));
  graph.nodes.push_back(node("ShaderNodeBump",
                             {socket("Strength", SocketType::Float, 1), socket("Distance", SocketType::Float, 1),
                              link("Height", SocketType::Float, 1, "X")},
                             {socket("Normal", SocketType::Vector)}));
  const ShaderProgram p = emitting(graph, 2, "Normal");
  const auto count = [&](ShaderOp op) {
    return std::count_if(p.code.begin(), p.code.end(), [&](const ShaderInstruction& i) { return i.op == op; });
  };
  EXPECT_EQ(count(ShaderOp::BumpEnter), 2);
  EXPECT_EQ(count(ShaderOp::BumpLeave), 2);
  EXPECT_EQ(count(ShaderOp::TexCoord), 3);  // the height at the point and at both offsets
  ShaderGlobals g;
  g.uv = Vec3(0.3f, 0.6f, 0);
  g.dP = 0.01f;
  g.duv_dx = Vec3(0.01f, 0, 0);  // u grows along dx only: the normal tilts against dx
  g.duv_dy = Vec3(0, 0.01f, 0);
  std::vector<Vec3> r(p.registers.size());
  ShaderGlobals after = g;
  run_shader(p, after, r.data());
  EXPECT_EQ(after.uv, g.uv);
  EXPECT_EQ(after.P, g.P);
  const Vec3 n = p.raw_emission(r.data());
  EXPECT_NEAR(length(n), 1.0f, 1e-5f);
  EXPECT_LT(n.z, 0.99f);
  // A constant height leaves the normal as it is and moves nothing.
  ShaderGraphDesc flat = graph;
  flat.nodes[2].inputs[2] = socket("Height", SocketType::Float, 0.5f);
  const ShaderProgram q = emitting(flat, 2, "Normal");
  EXPECT_EQ(std::count_if(q.code.begin(), q.code.end(),
                          [](const ShaderInstruction& i) { return i.op == ShaderOp::BumpEnter; }),
            0);
  // Cycles' folding: the shading normal itself, not bent by ensure_valid_reflection.
  ShaderGlobals grazing = g;
  grazing.N = normalize(Vec3(0.9f, 0, 0.1f));
  grazing.I = normalize(Vec3(-1, 0, 0.05f));
  const Vec3 m = run(q, grazing);
  EXPECT_EQ(m, grazing.N);
}

}  // namespace
}  // namespace strata
