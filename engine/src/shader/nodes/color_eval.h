// Colour and converter nodes: Mix, Invert, Gamma, Bright/Contrast, Hue/Saturation, RGB to BW, Color Ramp, curves, Separate/Combine Color, Blackbody, Wavelength: what their instructions compute (see shader/nodes/node_eval.h).
#pragma once

#include "node_eval.h"

namespace strata::shader {

inline void run_color_op(const ShaderInstruction& ins, const float* data, ShaderGlobals& g, Vec3* r) {
  (void)data;
  (void)g;
  (void)r;
  switch (ins.op) {
    default: break;
  }
}

}  // namespace strata::shader
