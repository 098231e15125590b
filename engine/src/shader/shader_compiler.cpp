// A material's node graph to its shading program (see shader/shader_compiler.h).
#include "strata/shader/shader_compiler.h"

#include <algorithm>

#include "closure_compiler.h"
#include "graph_compiler.h"
#include "nodes/displacement_bump.h"
#include "strata/core/error.h"
#include "strata/shader/shader_vm.h"

namespace strata {

namespace {

using shader::GraphCompiler;

void check_links(const ShaderGraphDesc& graph, const std::string& material) {
  const auto n = std::int32_t(graph.nodes.size());
  if (graph.output < 0 || graph.output >= n)
    throw Error("material '" + material + "': its node graph has no output node " + std::to_string(graph.output));
  for (const ShaderNodeDesc& node : graph.nodes)
    for (const ShaderSocketDesc& s : node.inputs)
      if (s.from_node >= n)
        throw Error("material '" + material + "', node '" + node.name + "': input '" + s.id +
                    "' is linked to node " + std::to_string(s.from_node) + ", which the graph does not have");
}

/// Moves what folded to constants into the closures' bases, so the kernel reads
/// registers only for what varies.
void fold_into_bases(GraphCompiler& gc, std::vector<ProgramClosure>& closures) {
  ShaderProgram& p = gc.program();
  std::vector<ClosureDesc> one(1);
  for (ProgramClosure& c : closures) {
    // The closure's constant inputs through closures_at, which clamps them as Blender's nodes do.
    ShaderProgram single;
    single.registers = p.registers;
    ProgramClosure folded = c;
    for (ShaderReg& r : folded.params)
      if (r != kNoReg && !gc.is_constant(r)) r = kNoReg;
    if (folded.weight != kNoReg && !gc.is_constant(folded.weight)) folded.weight = kNoReg;
    single.closures = {folded};
    closures_at(single, single.registers.data(), one.data(), 1);
    c.base = one[0];
    for (ShaderReg& r : c.params)
      if (r != kNoReg && gc.is_constant(r)) r = kNoReg;
    if (c.weight != kNoReg && gc.is_constant(c.weight)) c.weight = kNoReg;
  }
  // A closure of constant zero weight (a Mix factor of 0 or 1) costs time for nothing.
  closures.erase(std::remove_if(closures.begin(), closures.end(),
                                [](const ProgramClosure& c) {
                                  return c.weight == kNoReg && std::max({c.base.weight.r, c.base.weight.g,
                                                                         c.base.weight.b}) <= 0.0f;
                                }),
                 closures.end());
}

std::vector<ShaderReg> roots_of(const ShaderProgram& p) {
  std::vector<ShaderReg> roots{p.emission};
  for (const ProgramClosure& c : p.closures) {
    roots.push_back(c.weight);
    roots.push_back(c.normal);
    roots.insert(roots.end(), c.params.begin(), c.params.end());
  }
  return roots;
}

/// What the instructions that survived read: Bump's offsets and Wireframe need the
/// pixel's differentials, image lookups the textures (and, filtered, the UV footprint).
void add_needs_of_code(ShaderProgram& p) {
  for (const ShaderInstruction& ins : p.code) {
    p.needs.derivatives |= ins.op == ShaderOp::BumpEnter || ins.op == ShaderOp::Wireframe;
    if (ins.op != ShaderOp::TexImage) continue;
    p.needs.textures = true;
    p.needs.filtered_images |= p.data[ins.data + 1] != 0.0f;
  }
}

}  // namespace

ShaderProgram compile_material_graph(const ShaderGraphDesc& graph, const std::string& material,
                                     std::size_t texture_count, std::vector<std::string>& warnings) {
  check_links(graph, material);
  GraphCompiler gc(graph, material, texture_count, warnings);
  const ShaderReg displaced = shader::compile_displacement_bump(gc, graph.output);
  shader::CompiledSurface surface = shader::compile_surface(gc, graph.output, "Surface");
  fold_into_bases(gc, surface.closures);
  ShaderProgram& p = gc.program();
  p.closures = std::move(surface.closures);
  p.emission = surface.emission;
  if (p.emission != kNoReg && gc.is_constant(p.emission)) {
    p.constant_emission = gc.value_of(p.emission);
    p.emission = kNoReg;
  }
  std::vector<ShaderReg> roots = roots_of(p);
  roots.push_back(displaced);
  gc.remove_dead_code(roots);
  add_needs_of_code(p);
  return std::move(gc.program());
}

}  // namespace strata
