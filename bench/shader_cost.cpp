// What a shading program costs per shading point and per instruction: graphs built
// here as the add-on would send them, compiled by compile_material_graph and run by
// run_shader over a fixed set of varied points (positions, normals, coordinates), one
// thread. The time per point includes run_shader's copy of the register file.
//
//   strata_shader_cost [--benchmark_filter=REGEX] [--benchmark_repetitions=N] ...
//
// Counters: instructions (the compiled program's length), ns_per_point and
// ns_per_instruction (shown with an SI prefix: "12.3n" is 12.3 ns).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "strata/shader/shader_compiler.h"
#include "strata/shader/shader_vm.h"

namespace strata {
namespace {

constexpr std::size_t kPoints = 1024;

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

ShaderNodeDesc node(const std::string& type, std::vector<ShaderSocketDesc> inputs,
                    std::vector<ShaderSocketDesc> outputs) {
  ShaderNodeDesc n;
  n.type = type;
  n.name = type;
  n.inputs = std::move(inputs);
  n.outputs = std::move(outputs);
  return n;
}

/// Adds `n` to `g`; returns its index.
int add(ShaderGraphDesc& g, ShaderNodeDesc n) {
  g.nodes.push_back(std::move(n));
  return int(g.nodes.size()) - 1;
}

int tex_coord(ShaderGraphDesc& g) {
  std::vector<ShaderSocketDesc> outputs;
  for (const char* id : {"Generated", "Normal", "UV", "Object", "Camera", "Window", "Reflection"})
    outputs.push_back(value(id, SocketType::Vector));
  return add(g, node("ShaderNodeTexCoord", {}, std::move(outputs)));
}

int math(ShaderGraphDesc& g, const std::string& operation, ShaderSocketDesc a, float b) {
  ShaderNodeDesc n = node("ShaderNodeMath",
                          {std::move(a), value("Value_001", SocketType::Float, b), value("Value_002", SocketType::Float)},
                          {value("Value", SocketType::Float)});
  n.strings["operation"] = operation;
  return add(g, std::move(n));
}

/// An Emission of the colour at (`from`, `output`) into the Material Output.
void emit_into_output(ShaderGraphDesc& g, int from, const std::string& output) {
  const int emission = add(g, node("ShaderNodeEmission",
                                   {link("Color", SocketType::Color, from, output),
                                    value("Strength", SocketType::Float, 1.0f)},
                                   {value("Emission", SocketType::Shader)}));
  g.output = add(g, node("ShaderNodeOutputMaterial", {link("Surface", SocketType::Shader, emission, "Emission")}, {}));
}

/// N Math nodes in a chain from the Generated coordinate (as a float), operations
/// taking turns so that no two are equal and none folds.
ShaderGraphDesc math_chain(int n) {
  static const char* kOperations[] = {"MULTIPLY", "ADD", "SINE", "ABSOLUTE", "POWER", "FRACT", "MULTIPLY_ADD",
                                      "SQRT"};
  ShaderGraphDesc g;
  int from = tex_coord(g);
  std::string output = "Generated";
  for (int i = 0; i < n; ++i) {
    from = math(g, kOperations[i % 8], link("Value", SocketType::Float, from, output), 1.0f + 0.01f * float(i));
    output = "Value";
  }
  emit_into_output(g, from, output);
  return g;
}

/// Two colours mixed (Mix node, Color, blend Mix) by a Math of the Generated coordinate.
ShaderGraphDesc mix_colors() {
  ShaderGraphDesc g;
  const int coord = tex_coord(g);
  const int factor = math(g, "MULTIPLY", link("Value", SocketType::Float, coord, "Generated"), 1.5f);
  ShaderNodeDesc mix = node("ShaderNodeMix",
                            {link("Factor_Float", SocketType::Float, factor, "Value"),
                             value("A_Color", SocketType::Color, 0.8f, 0.2f, 0.1f),
                             value("B_Color", SocketType::Color, 0.1f, 0.3f, 0.9f)},
                            {value("Result_Color", SocketType::Color)});
  mix.strings["data_type"] = "RGBA";
  mix.strings["blend_type"] = "MIX";
  emit_into_output(g, add(g, std::move(mix)), "Result_Color");
  return g;
}

/// A Color Ramp (Linear, Blender's 256-entry table of a three-stop ramp) on the
/// Generated coordinate.
ShaderGraphDesc color_ramp() {
  ShaderGraphDesc g;
  const int coord = tex_coord(g);
  ShaderNodeDesc ramp = node("ShaderNodeValToRGB", {link("Fac", SocketType::Float, coord, "Generated")},
                             {value("Color", SocketType::Color), value("Alpha", SocketType::Float)});
  std::vector<float> table;
  for (int i = 0; i < 256; ++i) {
    const float t = float(i) / 255.0f;
    table.insert(table.end(), {t, t * t, 1.0f - t, 1.0f});
  }
  ramp.arrays["color_ramp.table"] = table;
  ramp.strings["color_ramp.interpolation"] = "LINEAR";
  emit_into_output(g, add(g, std::move(ramp)), "Color");
  return g;
}

/// A 3D Noise texture of `detail` octaves on the Generated coordinate.
ShaderGraphDesc noise(float detail) {
  ShaderGraphDesc g;
  const int coord = tex_coord(g);
  ShaderNodeDesc n = node("ShaderNodeTexNoise",
                          {link("Vector", SocketType::Vector, coord, "Generated"), value("W", SocketType::Float),
                           value("Scale", SocketType::Float, 5.0f), value("Detail", SocketType::Float, detail),
                           value("Roughness", SocketType::Float, 0.5f), value("Distortion", SocketType::Float)},
                          {value("Fac", SocketType::Float), value("Color", SocketType::Color)});
  n.strings["noise_dimensions"] = "3D";
  emit_into_output(g, add(g, std::move(n)), "Fac");
  return g;
}

/// Points spread over a unit cube, with unit normals facing the viewer.
std::vector<ShaderGlobals> varied_points() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<ShaderGlobals> points(kPoints);
  for (ShaderGlobals& g : points) {
    g.P = Vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
    g.generated = Vec3(u(rng), u(rng), u(rng));
    g.object_position = g.P;
    g.uv = Vec3(u(rng), u(rng), 0);
    const float z = 2 * u(rng) - 1, phi = 6.2831853f * u(rng), s = std::sqrt(1 - z * z);
    g.N = g.Ng = g.I = Vec3(s * std::cos(phi), s * std::sin(phi), z);
    g.dP = 1e-3f;
  }
  return points;
}

void run_program(benchmark::State& state, const ShaderGraphDesc& graph) {
  std::vector<std::string> warnings;
  const ShaderProgram program = compile_material_graph(graph, "bench", 0, warnings);
  if (!warnings.empty()) {
    state.SkipWithError(warnings.front().c_str());  // e.g. a node family not merged yet
    return;
  }
  std::vector<ShaderGlobals> points = varied_points();
  std::vector<Vec3> registers(program.registers.size());
  for (auto _ : state) {
    for (ShaderGlobals& g : points) {
      run_shader(program, g, registers.data());
      benchmark::DoNotOptimize(registers[program.emission]);
    }
  }
  const double instructions = double(program.code.size());
  using C = benchmark::Counter;
  state.counters["instructions"] = instructions;
  state.counters["ns_per_point"] = C(double(kPoints), C::kIsIterationInvariantRate | C::kInvert);
  state.counters["ns_per_instruction"] = C(double(kPoints) * instructions, C::kIsIterationInvariantRate | C::kInvert);
}

void BM_MathChain(benchmark::State& state) { run_program(state, math_chain(int(state.range(0)))); }
BENCHMARK(BM_MathChain)->Arg(1)->Arg(8)->Arg(64);

void BM_MixColors(benchmark::State& state) { run_program(state, mix_colors()); }
BENCHMARK(BM_MixColors);

void BM_ColorRamp(benchmark::State& state) { run_program(state, color_ramp()); }
BENCHMARK(BM_ColorRamp);

void BM_Noise(benchmark::State& state) { run_program(state, noise(float(state.range(0)))); }
BENCHMARK(BM_Noise)->Arg(2)->Arg(8);

}  // namespace
}  // namespace strata

BENCHMARK_MAIN();
