// A material's Displacement in Cycles 3.4's default Bump Only mode: the Displacement
// output's vector along the normal is a height, bumped as a Bump node of strength 1 and
// distance 1 would (its three taps), and the result becomes the shading normal every
// node of the surface reads (Cycles' automatic bump from displacement and SetNormal).
#pragma once

#include "../graph_compiler.h"

namespace strata::shader {

/// Compiles the bump of output node `output_node`'s Displacement before the surface;
/// returns the register the setting of the normal writes (a root for dead-code removal),
/// or kNoReg when nothing is displaced.
ShaderReg compile_displacement_bump(GraphCompiler& gc, int output_node);

}  // namespace strata::shader
