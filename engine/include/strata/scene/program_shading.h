// A material's shading program run at a hit: the closures it gives there (built into a
// BSDF by the integrator), its emission, what passes through and what is held out, and
// its normal. Only materials whose graph varies have a program (RenderMaterial::program).
#pragma once

#include <array>
#include <cstddef>

#include "strata/bsdf/bsdf.h"
#include "strata/scene/shading.h"
#include "strata/shader/shader_globals.h"
#include "strata/shader/shader_program.h"

namespace strata {

struct ProgramShading {
  std::array<ClosureDesc, Bsdf::kMaxClosures> closures;
  std::size_t count = 0;
  Rgb emission{0.0f};
  SurfaceMasks masks;
  /// The first closure's own normal (Bump, Normal Map), when it has one: every closure
  /// shades around it (the BSDF has one frame).
  bool has_normal = false;
  Vec3 normal{0.0f};
};

/// Runs `program` at `g` (no allocation: the registers live on the stack).
void run_material_program(const ShaderProgram& program, ShaderGlobals& g, ProgramShading& out);

}  // namespace strata
