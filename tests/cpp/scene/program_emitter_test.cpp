// Programmed emitters (scene/program_emitter.h): every triangle of a material whose
// program computes its emission is a light, chosen by an estimate that is never zero
// where the emission might not be, and its program gives the radiance at any point.
#include "strata/scene/program_emitter.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "strata/shader/shader_compiler.h"
#include "support/test_scenes.h"

namespace strata {
namespace {

constexpr float kSlope = 4.0f;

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
                    std::vector<ShaderSocketDesc> outputs = {}) {
  ShaderNodeDesc n;
  n.type = type;
  n.name = type;
  n.inputs = std::move(inputs);
  n.outputs = std::move(outputs);
  return n;
}

ShaderNodeDesc math(const std::string& op, ShaderSocketDesc a, float b) {
  ShaderNodeDesc n = node("ShaderNodeMath", {std::move(a), socket("Value_001", SocketType::Float, b),
                                             socket("Value_002", SocketType::Float)},
                          {socket("Value", SocketType::Float)});
  n.strings["operation"] = op;
  return n;
}

/// White emission of strength kSlope max(x - start, 0), x the Object coordinate.
ShaderGraphDesc ramp_emission(float start) {
  ShaderGraphDesc g;
  g.nodes.push_back(node("ShaderNodeTexCoord", {}, {socket("Object", SocketType::Vector)}));
  g.nodes.push_back(node("ShaderNodeSeparateXYZ", {link("Vector", SocketType::Vector, 0, "Object")},
                         {socket("X", SocketType::Float), socket("Y", SocketType::Float), socket("Z", SocketType::Float)}));
  g.nodes.push_back(math("SUBTRACT", link("Value", SocketType::Float, 1, "X"), start));
  g.nodes.push_back(math("MAXIMUM", link("Value", SocketType::Float, 2, "Value"), 0.0f));
  g.nodes.push_back(math("MULTIPLY", link("Value", SocketType::Float, 3, "Value"), kSlope));
  g.nodes.push_back(node("ShaderNodeEmission", {socket("Color", SocketType::Color, 1, 1, 1),
                                                link("Strength", SocketType::Float, 4, "Value")},
                         {socket("Emission", SocketType::Shader)}));
  g.nodes.push_back(node("ShaderNodeOutputMaterial", {link("Surface", SocketType::Shader, 5, "Emission")}));
  g.output = 6;
  return g;
}

/// A strip of 4 quads over x in [-1, 1] (8 triangles, quad q = triangles 2q, 2q + 1),
/// seen from above, its emission ramping up from x = `start`.
SceneDesc strip_scene(float start) {
  SceneDesc s;
  MeshDesc m;
  m.name = "Strip";
  for (int i = 0; i <= 4; ++i)
    for (float y : {-0.25f, 0.25f}) m.positions.insert(m.positions.end(), {-1.0f + 0.5f * float(i), y, 0.0f});
  for (std::uint32_t q = 0; q < 4; ++q) {
    const std::uint32_t a = 2 * q, b = a + 2, c = a + 3, d = a + 1;
    m.triangles.insert(m.triangles.end(), {a, b, c, a, c, d});
  }
  s.meshes.push_back(m);
  std::vector<std::string> warnings;
  MaterialDesc glow;
  glow.name = "Glow";
  glow.base_color = {0, 0, 0};
  glow.program = std::make_shared<ShaderProgram>(compile_material_graph(ramp_emission(start), "Glow", 0, warnings));
  EXPECT_TRUE(warnings.empty()) << (warnings.empty() ? "" : warnings[0]);
  EXPECT_NE(glow.program->emission, kNoReg);
  s.materials.push_back(glow);
  s.instances.push_back({"Strip", 0, identity_matrix(), {0}});
  s.camera = test::camera_looking_down(0, 0, 4, Projection::Perspective, 1.5);
  s.world.background = {0, 0, 0};
  return s;
}

RenderScene commit(const SceneDesc& desc) {
  std::vector<std::string> warnings;
  return RenderScene(desc, test::film(16, 16), RenderSettings{}, warnings);
}

TEST(ProgramEmitter, EveryTriangleIsAnEmitterAndNoneHasAZeroEstimate) {
  const RenderScene scene = commit(strip_scene(0.25f));
  const auto& triangles = scene.lights().triangles();
  ASSERT_EQ(triangles.size(), 8u);
  EXPECT_TRUE(scene.features().has_lights);
  double power = 0, area = 0;
  for (const EmissiveTriangle& t : triangles) {
    EXPECT_TRUE(t.programmed);
    EXPECT_GT(luminance(t.radiance), 0.0f);
    area += t.area;
  }
  // Quads over x < 0 emit nowhere: a tenth of the strip's mean estimate.
  const float dark = luminance(triangles[0].radiance);
  for (int t = 1; t < 4; ++t) EXPECT_FLOAT_EQ(luminance(triangles[t].radiance), dark);
  // The last quad's emission is kSlope (x - 0.25) for x in [0.5, 1]: between kSlope / 4
  // and 3 kSlope / 4 at every point.
  for (int t = 6; t < 8; ++t) {
    EXPECT_GT(luminance(triangles[t].radiance), 0.25f * kSlope);
    EXPECT_LT(luminance(triangles[t].radiance), 0.75f * kSlope);
  }
  for (const EmissiveTriangle& t : triangles)
    if (luminance(t.radiance) != dark) power += double(luminance(t.radiance)) * t.area;
  EXPECT_NEAR(dark, 0.1 * power / area, 1e-3 * dark);  // their own estimates were zero
  for (std::uint32_t t = 0; t < 8; ++t) EXPECT_NE(scene.emitter_of(0, t), LightTree::kNone);
}

TEST(ProgramEmitter, WhereNoEstimatePointEmitsEveryTriangleIsChosenAlike) {
  // Only x > 0.99 emits: no estimate point reaches it.
  const RenderScene scene = commit(strip_scene(0.99f));
  ASSERT_EQ(scene.lights().triangles().size(), 8u);
  for (const EmissiveTriangle& t : scene.lights().triangles()) EXPECT_EQ(t.radiance, Rgb(1.0f));
}

TEST(ProgramEmitter, TheProgramGivesTheRadianceAtAPoint) {
  const RenderScene scene = commit(strip_scene(0.25f));
  // Triangle 6 (quad 3: x from 0.5 to 1): vertices 6 (0.5, -0.25), 8 (1, -0.25), 9 (1, 0.25).
  const Hit hit{2.0f, 0.5f, 0.25f, 0, 6};  // x = 0.5 + 0.5 (0.5 + 0.25) = 0.875
  const Ray ray{Vec3(0.875f, -0.125f, -2.0f), Vec3(0, 0, -1)};  // camera-relative, from above
  const Rgb e = program_emission_at(scene, ray, hit, ShaderGlobals{});
  EXPECT_NEAR(e.x, kSlope * (0.875f - 0.25f), 1e-5f);
  EXPECT_EQ(e.x, e.y);
  EXPECT_EQ(e.x, e.z);
}

TEST(ProgramEmitter, SwitchedOffOnlyBsdfSamplingFindsThem) {
  set_program_emitters(false);
  const RenderScene scene = commit(strip_scene(0.25f));
  set_program_emitters(true);
  EXPECT_TRUE(scene.lights().triangles().empty());
  EXPECT_FALSE(scene.features().has_lights);
  EXPECT_EQ(scene.emitter_of(0, 7), LightTree::kNone);
}

}  // namespace
}  // namespace strata
