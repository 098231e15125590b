// Procedural textures: Noise, Voronoi, Musgrave, Wave, Magic, Brick, Checker, Gradient, White Noise: their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"
#include "input_eval.h"
#include "texture_eval.h"
#include "texture_vector.h"

namespace strata::shader {

namespace {

const std::vector<std::string> kDimensions = {"1D", "2D", "3D", "4D"};

/// A "1D".."4D" setting as the dimension count 1..4.
std::uint8_t dimensions_of(NodeCompiler& c, const std::string& key) {
  if (c.setting(key).empty()) return 3;
  return std::uint8_t(mode_of(c, key, kDimensions) + 1);
}


void compile_noise(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexNoise;
  ins.mode = dimensions_of(c, "noise_dimensions");
  ins.mode2 = c.output_read("Color") ? 1 : 0;
  ins.in[0] = texture_vector(c);
  ins.in[1] = c.in_float("W");
  ins.in[2] = c.in_float("Scale", 5.0f);
  ins.in[3] = c.in_float("Detail", 2.0f);
  ins.in[4] = c.in_float("Roughness", 0.5f);
  ins.in[5] = c.in_float("Distortion");
  const auto out = c.emit(ins, 2);
  c.out("Fac", out[0]);
  c.out("Color", out[1]);
}

void compile_voronoi(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexVoronoi;
  ins.mode = dimensions_of(c, "voronoi_dimensions");
  const std::uint8_t feature =
      mode_of(c, "feature", {"F1", "F2", "SMOOTH_F1", "DISTANCE_TO_EDGE", "N_SPHERE_RADIUS"});
  const std::uint8_t metric = mode_of(c, "distance", {"EUCLIDEAN", "MANHATTAN", "CHEBYCHEV", "MINKOWSKI"});
  ins.mode2 = std::uint8_t(feature | (metric << 4));
  ins.in[0] = texture_vector(c);
  ins.in[1] = c.in_float("W");
  ins.in[2] = c.in_float("Scale", 5.0f);
  ins.in[3] = c.in_float("Smoothness", 1.0f);
  ins.in[4] = c.in_float("Exponent", 0.5f);
  ins.in[5] = c.in_float("Randomness", 1.0f);
  const auto out = c.emit(ins, 5);
  c.out("Distance", out[0]);
  c.out("Color", out[1]);
  c.out("Position", out[2]);
  c.out("W", out[3]);
  c.out("Radius", out[4]);
}

void compile_musgrave(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexMusgrave;
  ins.mode = dimensions_of(c, "musgrave_dimensions");
  ins.mode2 = mode_of(c, "musgrave_type",
                      {"MULTIFRACTAL", "RIDGED_MULTIFRACTAL", "HYBRID_MULTIFRACTAL", "FBM", "HETERO_TERRAIN"});
  ins.in[0] = texture_vector(c);
  ins.in[1] = c.in_float("W");
  ins.in[2] = c.in_float("Scale", 5.0f);
  ins.in[3] = c.in_float("Detail", 2.0f);
  ins.in[4] = c.in_float("Dimension", 2.0f);
  ins.in[5] = c.in_float("Lacunarity", 2.0f);
  ins.in[6] = c.in_float("Offset");
  ins.in[7] = c.in_float("Gain", 1.0f);
  c.out("Fac", c.emit(ins, 1)[0]);
}

void compile_wave(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexWave;
  ins.mode = mode_of(c, "wave_type", {"BANDS", "RINGS"});
  const std::uint8_t direction = ins.mode == std::uint8_t(WaveType::Bands)
                                     ? mode_of(c, "bands_direction", {"X", "Y", "Z", "DIAGONAL"})
                                     : mode_of(c, "rings_direction", {"X", "Y", "Z", "SPHERICAL"});
  const std::uint8_t profile = mode_of(c, "wave_profile", {"SIN", "SAW", "TRI"});
  ins.mode2 = std::uint8_t(direction | (profile << 4));
  ins.in[0] = texture_vector(c);
  ins.in[1] = c.in_float("Scale", 5.0f);
  ins.in[2] = c.in_float("Distortion");
  ins.in[3] = c.in_float("Detail", 2.0f);
  ins.in[4] = c.in_float("Detail Scale", 1.0f);
  ins.in[5] = c.in_float("Detail Roughness", 0.5f);
  ins.in[6] = c.in_float("Phase Offset");
  const auto out = c.emit(ins, 2);
  c.out("Fac", out[0]);
  c.out("Color", out[1]);
}

void compile_magic(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexMagic;
  ins.mode = std::uint8_t(std::clamp(c.number("turbulence_depth", 2), 0.0, 10.0));
  ins.in[0] = texture_vector(c);
  ins.in[1] = c.in_float("Scale", 5.0f);
  ins.in[2] = c.in_float("Distortion", 1.0f);
  const auto out = c.emit(ins, 2);
  c.out("Color", out[0]);
  c.out("Fac", out[1]);
}

void compile_brick(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexBrick;
  ins.data = c.compiler().add_data({float(c.number("offset", 0.5)), float(c.number("squash", 1.0)),
                                    float(c.number("offset_frequency", 2)), float(c.number("squash_frequency", 2))});
  ins.in[0] = texture_vector(c);
  ins.in[1] = c.in_color("Color1");
  ins.in[2] = c.in_color("Color2");
  ins.in[3] = c.in_color("Mortar");
  ins.in[4] = c.in_float("Scale", 5.0f);
  ins.in[5] = c.in_float("Mortar Size", 0.02f);
  ins.in[6] = c.in_float("Mortar Smooth", 0.1f);
  ins.in[7] = c.in_float("Bias");
  ins.in[8] = c.in_float("Brick Width", 0.5f);
  ins.in[9] = c.in_float("Row Height", 0.25f);
  const auto out = c.emit(ins, 2);
  c.out("Color", out[0]);
  c.out("Fac", out[1]);
}

void compile_checker(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexChecker;
  ins.in[0] = texture_vector(c);
  ins.in[1] = c.in_color("Color1");
  ins.in[2] = c.in_color("Color2");
  ins.in[3] = c.in_float("Scale", 5.0f);
  const auto out = c.emit(ins, 2);
  c.out("Color", out[0]);
  c.out("Fac", out[1]);
}

void compile_gradient(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexGradient;
  ins.mode = mode_of(c, "gradient_type",
                     {"LINEAR", "QUADRATIC", "EASING", "DIAGONAL", "SPHERICAL", "QUADRATIC_SPHERE", "RADIAL"});
  ins.in[0] = texture_vector(c);
  const auto out = c.emit(ins, 2);
  c.out("Fac", out[0]);
  c.out("Color", out[1]);
}

/// White Noise has no mapping, and Cycles gives its unlinked Vector no coordinate: it
/// hashes the socket's own value.
void compile_white_noise(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::TexWhiteNoise;
  ins.mode = dimensions_of(c, "noise_dimensions");
  ins.in[0] = c.in_vector("Vector");
  ins.in[1] = c.in_float("W");
  const auto out = c.emit(ins, 2);
  c.out("Value", out[0]);
  c.out("Color", out[1]);
}

}  // namespace

bool compile_texture_node(NodeCompiler& c) {
  using Compile = void (*)(NodeCompiler&);
  static const std::pair<const char*, Compile> kNodes[] = {
      {"ShaderNodeTexNoise", compile_noise},     {"ShaderNodeTexVoronoi", compile_voronoi},
      {"ShaderNodeTexMusgrave", compile_musgrave}, {"ShaderNodeTexWave", compile_wave},
      {"ShaderNodeTexMagic", compile_magic},     {"ShaderNodeTexBrick", compile_brick},
      {"ShaderNodeTexChecker", compile_checker}, {"ShaderNodeTexGradient", compile_gradient},
      {"ShaderNodeTexWhiteNoise", compile_white_noise}};
  for (const auto& [type, compile] : kNodes) {
    if (c.node().type == type) {
      compile(c);
      return true;
    }
  }
  return false;
}

}  // namespace strata::shader
