// Input nodes: Texture Coordinate, Geometry, Object Info, Layer Weight, Fresnel, Light Path, Camera Data, UV Map, Tangent, Attribute, Vertex Color, Wireframe: their instructions, from the nodes' settings and inputs.
#include <utility>
#include <vector>

#include "../graph_compiler.h"
#include "input_eval.h"
#include "strata/math/transform.h"

namespace strata::shader {

namespace {

/// Value and RGB nodes: their output's own value, a constant.
void compile_constant(NodeCompiler& c) {
  for (const ShaderSocketDesc& o : c.node().outputs)
    c.out(o.id, c.compiler().constant(Vec3(o.value[0], o.value[1], o.value[2])));
}

/// One instruction of `op` per output, its mode the output's (unread ones are removed
/// as dead code). They read the point.
template <typename Output>
void compile_outputs(NodeCompiler& c, ShaderOp op, const std::vector<std::pair<const char*, Output>>& outputs,
                     ShaderInstruction ins = ShaderInstruction()) {
  ins.op = op;
  for (const auto& [id, output] : outputs) {
    ins.mode = std::uint8_t(output);
    c.out(id, c.emit(ins, 1, true)[0]);
  }
}

/// The From object's inverse world matrix (3x4, row-major), as Cycles' texture
/// coordinate node keeps it; false without one.
bool from_object_inverse(NodeCompiler& c, std::vector<float>& out) {
  const auto it = c.node().arrays.find("object.matrix_world");
  if (it == c.node().arrays.end() || it->second.size() != 16) return false;
  Matrix4d m{};
  for (std::size_t i = 0; i < 16; ++i) m[i] = it->second[i];
  const Affined inverse = Affined::from_matrix(m).inverse();
  out.assign(inverse.m.begin(), inverse.m.end());
  return true;
}

void compile_tex_coord(NodeCompiler& c) {
  using T = TexCoordOutput;
  std::vector<std::pair<const char*, T>> outputs = {{"Generated", T::Generated}, {"Normal", T::Normal},
                                                    {"UV", T::UV},               {"Camera", T::Camera},
                                                    {"Window", T::Window},       {"Reflection", T::Reflection}};
  compile_outputs(c, ShaderOp::TexCoord, outputs);
  ShaderInstruction object;
  std::vector<float> from;
  if (from_object_inverse(c, from)) {
    object.data = c.compiler().add_data(from);
    compile_outputs<T>(c, ShaderOp::TexCoord, {{"Object", T::ObjectFrom}}, object);
  } else {
    compile_outputs<T>(c, ShaderOp::TexCoord, {{"Object", T::Object}});
  }
  if (c.number("from_instancer") != 0)
    c.warn("From Instancer is not supported yet; using the object's own coordinates");
  c.needs().uv = c.needs().generated = c.needs().camera = true;
}

/// Whether a link in the graph reads output `id` of the node compiled.
bool output_linked(NodeCompiler& c, const std::string& id) {
  const auto& nodes = c.compiler().graph().nodes;
  const auto self = &c.node() - nodes.data();
  for (const ShaderNodeDesc& n : nodes)
    for (const ShaderSocketDesc& s : n.inputs)
      if (s.linked() && s.from_node == self && s.from_output == id) return true;
  return false;
}

void compile_geometry(NodeCompiler& c) {
  using G = GeometryOutput;
  compile_outputs<G>(c, ShaderOp::Geometry,
                     {{"Position", G::Position}, {"Normal", G::Normal}, {"Tangent", G::Tangent},
                      {"True Normal", G::TrueNormal}, {"Incoming", G::Incoming}, {"Parametric", G::Parametric},
                      {"Backfacing", G::Backfacing}, {"Pointiness", G::Pointiness},
                      {"Random Per Island", G::RandomPerIsland}});
  c.needs().generated = true;
  if (output_linked(c, "Pointiness")) c.warn("Pointiness is not supported yet; using 0.5 (flat)");
}

void compile_object_info(NodeCompiler& c) {
  using O = ObjectInfoOutput;
  compile_outputs<O>(c, ShaderOp::ObjectInfo,
                     {{"Location", O::Location}, {"Color", O::Color}, {"Alpha", O::Alpha},
                      {"Object Index", O::ObjectIndex}, {"Material Index", O::MaterialIndex}, {"Random", O::Random}});
  c.needs().object_info = true;
}

/// The node's Normal input: kNoReg (the shading normal) where it is not linked, as Cycles.
ShaderReg normal_input(NodeCompiler& c) { return c.linked("Normal") ? c.in_vector("Normal") : kNoReg; }

void compile_layer_weight(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.in[0] = c.in_float("Blend", 0.5f);
  ins.in[1] = normal_input(c);
  using L = LayerWeightOutput;
  compile_outputs<L>(c, ShaderOp::LayerWeight, {{"Fresnel", L::Fresnel}, {"Facing", L::Facing}}, ins);
}

void compile_fresnel(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Fresnel;
  ins.in[0] = c.in_float("IOR", 1.45f);
  ins.in[1] = normal_input(c);
  c.out("Fac", c.emit(ins, 1, true)[0]);
}

void compile_light_path(NodeCompiler& c) {
  using L = LightPathOutput;
  compile_outputs<L>(c, ShaderOp::LightPath,
                     {{"Is Camera Ray", L::IsCamera}, {"Is Shadow Ray", L::IsShadow},
                      {"Is Diffuse Ray", L::IsDiffuse}, {"Is Glossy Ray", L::IsGlossy},
                      {"Is Singular Ray", L::IsSingular}, {"Is Reflection Ray", L::IsReflection},
                      {"Is Transmission Ray", L::IsTransmission}, {"Ray Length", L::RayLength},
                      {"Ray Depth", L::RayDepth}, {"Diffuse Depth", L::DiffuseDepth},
                      {"Glossy Depth", L::GlossyDepth}, {"Transparent Depth", L::TransparentDepth},
                      {"Transmission Depth", L::TransmissionDepth}});
  c.needs().path_state = true;
}

void compile_camera_data(NodeCompiler& c) {
  using C = CameraDataOutput;
  compile_outputs<C>(c, ShaderOp::CameraData,
                     {{"View Vector", C::ViewVector}, {"View Z Depth", C::ViewZDepth},
                      {"View Distance", C::ViewDistance}});
  c.needs().camera = true;
}

/// Until meshes export several UV maps, a named one is the active one.
void warn_named_uv_map(NodeCompiler& c, const std::string& key) {
  if (!c.setting(key).empty()) c.warn("the UV map '" + c.setting(key) + "' is read as the active UV map");
}

void compile_uv_map(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::UVMap;
  c.out("UV", c.emit(ins, 1, true)[0]);
  warn_named_uv_map(c, "uv_map");
  if (c.number("from_instancer") != 0) c.warn("From Instancer is not supported yet; using the object's own UV map");
  c.needs().uv = true;
}

void compile_tangent(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Tangent;
  ins.mode2 = mode_of(c, "direction_type", {"RADIAL", "UV_MAP"});
  ins.mode = mode_of(c, "axis", {"X", "Y", "Z"});
  if (ins.mode2 == std::uint8_t(TangentType::UvMap)) {
    warn_named_uv_map(c, "uv_map");
    c.needs().tangent = c.needs().uv = true;
  } else {
    c.needs().generated = true;
  }
  c.out("Tangent", c.emit(ins, 1, true)[0]);
}

void compile_wireframe(NodeCompiler& c) {
  ShaderInstruction ins;
  ins.op = ShaderOp::Wireframe;
  ins.mode = c.number("use_pixel_size") != 0 ? 1 : 0;
  ins.in[0] = c.in_float("Size", 0.01f);
  c.out("Fac", c.emit(ins, 1, true)[0]);
  c.needs().derivatives = true;
}

/// Nodes not supported yet: a warning and Cycles' output where the data is missing
/// (the sockets' own defaults otherwise, which are those values).
void compile_unsupported(NodeCompiler& c, const std::string& message,
                         const std::vector<std::pair<const char*, Vec3>>& outputs) {
  c.warn(message);
  for (const auto& [id, value] : outputs) c.out(id, c.compiler().constant(value));
}

}  // namespace

bool compile_input_node(NodeCompiler& c) {
  const std::string& type = c.node().type;
  if (type == "ShaderNodeValue" || type == "ShaderNodeRGB") compile_constant(c);
  else if (type == "ShaderNodeTexCoord") compile_tex_coord(c);
  else if (type == "ShaderNodeNewGeometry") compile_geometry(c);
  else if (type == "ShaderNodeObjectInfo") compile_object_info(c);
  else if (type == "ShaderNodeLayerWeight") compile_layer_weight(c);
  else if (type == "ShaderNodeFresnel") compile_fresnel(c);
  else if (type == "ShaderNodeLightPath") compile_light_path(c);
  else if (type == "ShaderNodeCameraData") compile_camera_data(c);
  else if (type == "ShaderNodeUVMap") compile_uv_map(c);
  else if (type == "ShaderNodeTangent") compile_tangent(c);
  else if (type == "ShaderNodeAttribute")
    compile_unsupported(c, "the Attribute node is not supported yet; using Cycles' output for a missing attribute",
                        {{"Color", Vec3(0.0f)}, {"Vector", Vec3(0.0f)}, {"Fac", Vec3(0.0f)}, {"Alpha", Vec3(1, 0, 0)}});
  else if (type == "ShaderNodeVertexColor")
    compile_unsupported(c, "the Color Attribute node is not supported yet; using Cycles' output for a missing attribute", {{"Color", Vec3(0.0f)}, {"Alpha", Vec3(0.0f)}});
  else if (type == "ShaderNodeWireframe") compile_wireframe(c);
  else return false;
  return true;
}

}  // namespace strata::shader
