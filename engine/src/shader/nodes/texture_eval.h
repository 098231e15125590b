// Procedural textures: Noise, Voronoi, Musgrave, Wave, Magic, Brick, Checker, Gradient, White Noise: what their instructions compute (see shader/nodes/node_eval.h).
#pragma once

#include "node_eval.h"

namespace strata::shader {

inline void run_texture_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)data;
  (void)g;
  (void)r;
  switch (ins.op) {
    default: break;
  }
}

}  // namespace strata::shader
