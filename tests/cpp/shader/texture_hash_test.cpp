// Procedural textures' hashes and noise against values Cycles' own bake gave for the
// same inputs, to the bit: White Noise (lookup3 of the floats' bits) and signed Perlin
// noise (Musgrave fBm with one octave at scale 1) in every dimension. The texture
// nodes have constant inputs, so the compiler folds them with the run code itself.
#include <gtest/gtest.h>

#include <cstring>

#include "strata/shader/shader_compiler.h"

namespace strata {
namespace {

ShaderSocketDesc value(const std::string& id, SocketType type, float x = 0, float y = 0, float z = 0) {
  ShaderSocketDesc s;
  s.id = id;
  s.type = type;
  s.value = {x, y, z, 1};
  return s;
}

ShaderSocketDesc link(const std::string& id, SocketType type, int from, const std::string& output) {
  ShaderSocketDesc s = value(id, type);
  s.from_node = from;
  s.from_output = output;
  return s;
}

/// The constant emission of the last node's output `output` through an Emission
/// shader; `nodes` feed one another by index.
Rgb emitted(std::vector<ShaderNodeDesc> nodes, const std::string& output, SocketType type) {
  ShaderGraphDesc g;
  nodes.back().outputs = {value(output, type)};
  for (ShaderNodeDesc& n : nodes) n.name = n.type;
  g.nodes = nodes;
  const int texture = int(nodes.size()) - 1;
  ShaderNodeDesc emission;
  emission.type = emission.name = "ShaderNodeEmission";
  emission.inputs = {link("Color", SocketType::Color, texture, output), value("Strength", SocketType::Float, 1)};
  emission.outputs = {value("Emission", SocketType::Shader)};
  g.nodes.push_back(emission);
  ShaderNodeDesc out;
  out.type = out.name = "ShaderNodeOutputMaterial";
  out.inputs = {link("Surface", SocketType::Shader, texture + 1, "Emission")};
  g.nodes.push_back(out);
  g.output = texture + 2;
  std::vector<std::string> warnings;
  const ShaderProgram p = compile_material_graph(g, "m", 0, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_TRUE(p.is_constant());
  return p.constant_emission;
}

std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

ShaderNodeDesc white_noise(const std::string& dimensions, Vec3 vector, float w) {
  ShaderNodeDesc n;
  n.type = "ShaderNodeTexWhiteNoise";
  n.strings["noise_dimensions"] = dimensions;
  n.inputs = {value("Vector", SocketType::Vector, vector.x, vector.y, vector.z), value("W", SocketType::Float, w)};
  return n;
}

TEST(TextureHash, WhiteNoiseValueIsCyclesToTheBit) {
  struct Case {
    const char* dimensions;
    Vec3 vector;
    float w;
    std::uint32_t cycles;
  };
  const Case cases[] = {{"1D", Vec3(0.0f), 0.0f, 0x3f1519dcu},
                        {"1D", Vec3(0.0f), 1.5f, 0x3f6a0fc2u},
                        {"2D", Vec3(0.25f, -3.0f, 0.0f), 0.0f, 0x3f668b24u},
                        {"3D", Vec3(1.0f, 2.0f, 3.0f), 0.0f, 0x3e96d591u},
                        {"4D", Vec3(1.0f, 2.0f, 3.0f), 4.0f, 0x3dad9b5bu}};
  for (const Case& c : cases) {
    const Rgb v = emitted({white_noise(c.dimensions, c.vector, c.w)}, "Value", SocketType::Float);
    EXPECT_EQ(bits(v.x), c.cycles) << c.dimensions << " " << v.x;
  }
}

TEST(TextureHash, WhiteNoiseColorIsCyclesColor) {
  const Rgb c1 = emitted({white_noise("1D", Vec3(0.0f), 1.5f)}, "Color", SocketType::Color);
  EXPECT_FLOAT_EQ(c1.y, 0.04139300808310509f);
  EXPECT_FLOAT_EQ(c1.z, 0.9159961342811584f);
  const Rgb c4 = emitted({white_noise("4D", Vec3(1.0f, 2.0f, 3.0f), 4.0f)}, "Color", SocketType::Color);
  EXPECT_FLOAT_EQ(c4.x, 0.08476897329092026f);
  EXPECT_FLOAT_EQ(c4.y, 0.47087857127189636f);
  EXPECT_FLOAT_EQ(c4.z, 0.6222835183143616f);
}

TEST(TextureHash, SignedPerlinNoiseIsCyclesToTheBit) {
  struct Case {
    const char* dimensions;
    Vec3 vector;
    float w;
    std::uint32_t cycles;
  };
  const Case cases[] = {{"1D", Vec3(0.0f), 0.37f, 0x3ebac102u},
                        {"2D", Vec3(0.3f, 1.7f, 0.0f), 0.0f, 0xbf2566cfu},
                        {"3D", Vec3(0.3f, 1.7f, -2.2f), 0.0f, 0x3e852d2eu},
                        {"4D", Vec3(0.3f, 1.7f, -2.2f), 0.9f, 0xbe99bf05u}};
  for (const Case& c : cases) {
    // A linked Vector: an unlinked one would be the point's Generated coordinate.
    ShaderNodeDesc combine;
    combine.type = "ShaderNodeCombineXYZ";
    combine.inputs = {value("X", SocketType::Float, c.vector.x), value("Y", SocketType::Float, c.vector.y),
                      value("Z", SocketType::Float, c.vector.z)};
    combine.outputs = {value("Vector", SocketType::Vector)};
    ShaderNodeDesc n;
    n.type = "ShaderNodeTexMusgrave";
    n.strings["musgrave_dimensions"] = c.dimensions;
    n.strings["musgrave_type"] = "FBM";
    n.inputs = {link("Vector", SocketType::Vector, 0, "Vector"), value("W", SocketType::Float, c.w),
                value("Scale", SocketType::Float, 1.0f),
                value("Detail", SocketType::Float, 1.0f),
                value("Dimension", SocketType::Float, 2.0f),
                value("Lacunarity", SocketType::Float, 2.0f)};
    // One octave of fBm is the signed noise itself (times 1).
    const Rgb v = emitted({combine, n}, "Fac", SocketType::Float);
    EXPECT_EQ(bits(v.x), c.cycles) << c.dimensions << " " << v.x;
  }
}

}  // namespace
}  // namespace strata
