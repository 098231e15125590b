// The Image Texture node: what their instructions compute (see shader/nodes/node_eval.h).
#pragma once

#include "node_eval.h"

namespace strata::shader {

inline void run_image_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)data;
  (void)g;
  (void)r;
  switch (ins.op) {
    default: break;
  }
}

}  // namespace strata::shader
