// Running a shading program at a point (shader/shader_program.h): no allocation, one
// switch per instruction. The register file lives on the caller's stack.
#pragma once

#include <cstddef>

#include "strata/shader/shader_globals.h"
#include "strata/shader/shader_program.h"

namespace strata {

/// Registers a program may use (the compiler refuses larger graphs).
inline constexpr std::size_t kMaxShaderRegisters = 1024;

/// Runs one instruction on `r`. `g` is not const: Bump's offsets move the point.
void run_instruction(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r);

/// Runs the program: `r` (program.registers.size() values) starts as its constants.
void run_shader(const ShaderProgram& program, ShaderGlobals& g, Vec3* r);

/// The program's closures at the point `r` was run for: their bases with the
/// registers' values, clamped to the ranges Blender's nodes give them. Returns how
/// many were written (at most `capacity`).
std::size_t closures_at(const ShaderProgram& program, const Vec3* r, ClosureDesc* out, std::size_t capacity);

/// The emission at the point `r` was run for (black where negative).
Rgb emission_at(const ShaderProgram& program, const Vec3* r);

}  // namespace strata
