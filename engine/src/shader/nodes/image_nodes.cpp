// The Image Texture node: its instruction, from the node's image, projection and
// coordinates, with the alpha association Cycles' ImageTextureNode decides.
#include "../graph_compiler.h"
#include "image_eval.h"
#include "input_eval.h"
#include "texture_vector.h"

namespace strata::shader {

namespace {

/// Cycles gives an image's colour premultiplied by its alpha unless the node's Alpha
/// output is read too, or the image's alpha is not associated with its colour.
bool associated_alpha(NodeCompiler& c) {
  const std::string mode = c.setting("image.alpha_mode", "STRAIGHT");
  return !c.output_read("Alpha") && mode != "CHANNEL_PACKED" && mode != "NONE" &&
         c.number("image.is_data") == 0;
}

ImageProjection projection_of(NodeCompiler& c) {
  const std::string p = c.setting("projection", "FLAT");
  if (p == "SPHERE") return ImageProjection::Sphere;
  if (p == "TUBE") return ImageProjection::Tube;
  if (p == "BOX") c.warn("Box projection is not supported yet; using Flat");
  return ImageProjection::Flat;
}

/// The texture's coordinates: the Vector input, or the UV map when it is unlinked,
/// through the node's own mapping; `at_uv`: the mesh's own UVs, unmapped.
ShaderReg coordinates(NodeCompiler& c, bool& at_uv) {
  at_uv = !c.linked("Vector") && tex_mapping_of(c).is_identity();
  return texture_vector(c, TexCoordOutput::UV);
}

void compile_image(NodeCompiler& c) {
  const double index = c.number("image", -1);
  if (!(index >= 0 && index < double(c.compiler().texture_count()))) {
    // Cycles shows an Image Texture without a usable image in pink.
    c.out("Color", c.compiler().constant(Vec3(1.0f, 0.0f, 1.0f)));
    c.out("Alpha", c.compiler().constant(1.0f));
    return;
  }
  bool at_uv = false;
  ShaderInstruction ins;
  ins.op = ShaderOp::TexImage;
  ins.in[0] = coordinates(c, at_uv);
  ins.mode = std::uint8_t(projection_of(c));
  ins.mode2 = associated_alpha(c) ? 1 : 0;
  // Filtered over the pixel's footprint only where the footprint is the lookup's own.
  const bool filtered = at_uv && ins.mode == std::uint8_t(ImageProjection::Flat);
  ins.data = c.compiler().add_data({float(index), filtered ? 1.0f : 0.0f});
  c.needs().textures = true;
  const auto out = c.emit(ins, 2, true);
  c.out("Color", out[0]);
  c.out("Alpha", out[1]);
}

}  // namespace

bool compile_image_node(NodeCompiler& c) {
  if (c.node().type != "ShaderNodeTexImage") return false;
  compile_image(c);
  return true;
}

}  // namespace strata::shader
