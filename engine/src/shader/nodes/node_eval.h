// The run functions of the node families, one per family (shader/nodes/*_eval.h), that
// the virtual machine (shader/shader_vm.cpp) dispatches to; each switches on the
// instruction's op. Inline, in headers: the machine is one translation unit.
#pragma once

#include "strata/shader/shader_globals.h"
#include "strata/shader/shader_program.h"

namespace strata::shader {

/// Register access: a float lives in x.
inline float f(const Vec3* r, ShaderReg i) { return r[i].x; }
inline const Vec3& v(const Vec3* r, ShaderReg i) { return r[i]; }
inline void set(Vec3* r, ShaderReg i, float x) {
  if (i != kNoReg) r[i] = Vec3(x, 0, 0);
}
inline void set(Vec3* r, ShaderReg i, const Vec3& x) {
  if (i != kNoReg) r[i] = x;
}

}  // namespace strata::shader
