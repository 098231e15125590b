// A texture node's vector, shared by the procedural textures (Generated where the
// Vector input is unlinked) and the Image Texture (UV).
#pragma once

#include "../graph_compiler.h"
#include "input_eval.h"
#include "texture_mapping.h"

namespace strata::shader {

/// The node's TexMapping as the add-on serialised it (texture_mapping.*).
TexMappingDesc tex_mapping_of(NodeCompiler& c);

/// The Vector input, or the `unlinked` coordinate, through the node's own mapping
/// unless that is the identity.
ShaderReg texture_vector(NodeCompiler& c, TexCoordOutput unlinked = TexCoordOutput::Generated);

}  // namespace strata::shader
