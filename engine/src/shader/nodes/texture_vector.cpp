// A texture node's vector: its Vector input or the coordinate Cycles links where it is
// unlinked, through the node's own Texture Mapping (see texture_vector.h).
#include "texture_vector.h"

#include "texture_eval.h"

namespace strata::shader {

namespace {

Vec3 array_vec3(NodeCompiler& c, const std::string& key, Vec3 fallback) {
  const auto it = c.node().arrays.find(key);
  if (it == c.node().arrays.end() || it->second.size() < 3) return fallback;
  return Vec3(it->second[0], it->second[1], it->second[2]);
}

}  // namespace

/// The node's TexMapping as the add-on serialised it (texture_mapping.*).
TexMappingDesc tex_mapping_of(NodeCompiler& c) {
  TexMappingDesc m;
  m.translation = array_vec3(c, "texture_mapping.translation", Vec3(0.0f));
  m.rotation = array_vec3(c, "texture_mapping.rotation", Vec3(0.0f));
  m.scale = array_vec3(c, "texture_mapping.scale", Vec3(1.0f));
  if (!c.setting("texture_mapping.vector_type").empty())
    m.type = TexMappingType(mode_of(c, "texture_mapping.vector_type", {"POINT", "TEXTURE", "VECTOR", "NORMAL"}));
  const char* axes[] = {"texture_mapping.mapping_x", "texture_mapping.mapping_y", "texture_mapping.mapping_z"};
  for (std::size_t i = 0; i < 3; ++i)
    if (!c.setting(axes[i]).empty()) m.axes[i] = TexMappingAxis(mode_of(c, axes[i], {"NONE", "X", "Y", "Z"}));
  // Cycles reads neither the clipping (use_min, use_max) nor the projection of a
  // procedural texture's mapping, so neither is applied here.
  return m;
}

/// The texture's vector: its input, or the `unlinked` coordinate where it is unlinked
/// (Cycles links it so), through the node's own mapping unless that is the identity.
ShaderReg texture_vector(NodeCompiler& c, TexCoordOutput unlinked) {
  if (c.node().input("Vector") == nullptr) return c.compiler().constant(Vec3(0.0f));
  ShaderReg vector;
  if (c.linked("Vector")) {
    vector = c.in_vector("Vector");
  } else {
    ShaderInstruction ins;
    ins.op = ShaderOp::TexCoord;
    ins.mode = std::uint8_t(unlinked);
    vector = c.emit(ins, 1, true)[0];
    (unlinked == TexCoordOutput::UV ? c.needs().uv : c.needs().generated) = true;
  }
  const TexMappingDesc mapping = tex_mapping_of(c);
  if (mapping.is_identity()) return vector;
  const Affine34 m = texture_mapping_matrix(mapping);
  ShaderInstruction ins;
  ins.op = ShaderOp::TexMapping;
  ins.mode = mapping.type == TexMappingType::Normal ? 1 : 0;
  ins.in[0] = vector;
  ins.data = c.compiler().add_data(std::vector<float>(m.begin(), m.end()));
  return c.emit(ins, 1)[0];
}

}  // namespace strata::shader
