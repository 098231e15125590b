// A material's program at a hit (see scene/program_shading.h).
#include "strata/scene/program_shading.h"

#include <cstddef>

#include "strata/shader/shader_vm.h"

namespace strata {


void run_material_program(const ShaderProgram& program, ShaderGlobals& g, ProgramShading& out) {
  // Uninitialised on purpose: run_shader writes every register the program uses first.
  alignas(Vec3) unsigned char storage[kMaxShaderRegisters * sizeof(Vec3)];
  Vec3* r = reinterpret_cast<Vec3*>(storage);
  const Vec3 n_before = g.N;
  run_shader(program, g, r);
  out.count = closures_at(program, r, out.closures.data(), out.closures.size());
  out.emission = emission_at(program, r);
  out.masks = pass_through_of(out.closures.data(), out.count);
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
