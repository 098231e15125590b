// Colour and converter nodes: Mix, Invert, Gamma, Bright/Contrast, Hue/Saturation, RGB to BW, Color Ramp, curves, Separate/Combine Color, Blackbody, Wavelength: their instructions, from the nodes' settings and inputs.
#include "../graph_compiler.h"

namespace strata::shader {

bool compile_color_node(NodeCompiler& c) {
  (void)c;
  return false;
}

}  // namespace strata::shader
