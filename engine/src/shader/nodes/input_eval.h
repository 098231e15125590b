// Input nodes: Texture Coordinate, Geometry, Object Info, Layer Weight, Fresnel, Light Path, Camera Data, UV Map, Tangent, Attribute, Vertex Color, Wireframe: what their instructions compute (see shader/nodes/node_eval.h).
#pragma once

#include "node_eval.h"

namespace strata::shader {

inline void run_input_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)data;
  (void)g;
  (void)r;
  switch (ins.op) {
    default: break;
  }
}

}  // namespace strata::shader
