// Vector nodes: Mapping, Vector Rotate, Vector Transform, Normal, Normal Map, Bump (and Bump's offsets of the point): what their instructions compute (see shader/nodes/node_eval.h).
#pragma once

#include "node_eval.h"

namespace strata::shader {

inline void run_vector_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)data;
  (void)g;
  (void)r;
  switch (ins.op) {
    default: break;
  }
}

}  // namespace strata::shader
