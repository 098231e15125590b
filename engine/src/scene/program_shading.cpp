// A material's program at a hit (see scene/program_shading.h).
#include "strata/scene/program_shading.h"

#include <cstddef>

#include "strata/shader/shader_vm.h"

namespace strata {

namespace {

/// The closures' pass-through parts: Transparent and Holdout have no lobe.
SurfaceMasks masks_of(const ClosureDesc* closures, std::size_t count) {
  SurfaceMasks m;
  for (std::size_t i = 0; i < count; ++i) {
    const ClosureDesc& c = closures[i];
    if (c.type != ClosureType::Transparent && c.type != ClosureType::Holdout) continue;
    const Rgb part = max(Rgb(c.weight.r * c.color.r, c.weight.g * c.color.g, c.weight.b * c.color.b), Rgb(0.0f));
    (c.type == ClosureType::Transparent ? m.transparency : m.holdout) += part;
  }
  return m;
}

}  // namespace

void run_material_program(const ShaderProgram& program, ShaderGlobals& g, ProgramShading& out) {
  // Uninitialised on purpose: run_shader writes every register the program uses first.
  alignas(Vec3) unsigned char storage[kMaxShaderRegisters * sizeof(Vec3)];
  Vec3* r = reinterpret_cast<Vec3*>(storage);
  const Vec3 n_before = g.N;
  run_shader(program, g, r);
  out.count = closures_at(program, r, out.closures.data(), out.closures.size());
  out.emission = emission_at(program, r);
  out.masks = masks_of(out.closures.data(), out.count);
  // A material Displacement (Bump Only) moves N itself; a closure's own normal wins.
  out.has_normal = !(g.N == n_before);
  out.normal = g.N;
  for (const ProgramClosure& c : program.closures)
    if (c.normal != kNoReg) {
      out.has_normal = true;
      out.normal = r[c.normal];
      break;
    }
}

}  // namespace strata
