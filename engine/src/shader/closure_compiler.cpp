// The shader half of a graph: BSDF, Emission, Holdout and Transparent nodes under Add
// and Mix Shader nodes become the program's closures, each with a weight register
// (the product of the Mix factors above it), as Cycles' SVM gives every closure its
// weight. Add and Mix are linear in the closures, so this is exact.
#include "closure_compiler.h"

#include <utility>

#include "strata/core/error.h"

namespace strata::shader {

namespace {

constexpr int kMaxShaderDepth = 64;

struct ParamInput {
  const char* id;
  ClosureParam param;
  SocketType type;
};

Distribution distribution_of(NodeCompiler& c) {
  const std::string d = c.setting("distribution", "GGX");
  if (d == "SHARP") return Distribution::Sharp;
  if (d == "BECKMANN") return Distribution::Beckmann;
  if (d == "MULTI_GGX") return Distribution::MultiscatterGGX;
  if (d == "ASHIKHMIN_SHIRLEY") c.warn("distribution Ashikhmin-Shirley is rendered as GGX");
  return Distribution::GGX;
}

/// The closure type and inputs of a BSDF node, or false for a node that is none.
bool bsdf_inputs(const std::string& type, ClosureType& kind, std::vector<ParamInput>& inputs) {
  using P = ClosureParam;
  constexpr SocketType F = SocketType::Float, C = SocketType::Color;
  if (type == "ShaderNodeBsdfDiffuse") {
    kind = ClosureType::Diffuse;
    inputs = {{"Color", P::Color, C}, {"Roughness", P::Roughness, F}};
  } else if (type == "ShaderNodeBsdfGlossy") {
    kind = ClosureType::Glossy;
    inputs = {{"Color", P::Color, C}, {"Roughness", P::Roughness, F}};
  } else if (type == "ShaderNodeBsdfAnisotropic") {
    kind = ClosureType::Anisotropic;
    inputs = {{"Color", P::Color, C}, {"Roughness", P::Roughness, F}, {"Anisotropy", P::Anisotropic, F},
              {"Rotation", P::AnisotropicRotation, F}};
  } else if (type == "ShaderNodeBsdfGlass" || type == "ShaderNodeBsdfRefraction") {
    kind = type == "ShaderNodeBsdfGlass" ? ClosureType::Glass : ClosureType::Refraction;
    inputs = {{"Color", P::Color, C}, {"Roughness", P::Roughness, F}, {"IOR", P::Ior, F}};
  } else if (type == "ShaderNodeBsdfTranslucent") {
    kind = ClosureType::Translucent;
    inputs = {{"Color", P::Color, C}};
  } else if (type == "ShaderNodeBsdfTransparent") {
    kind = ClosureType::Transparent;
    inputs = {{"Color", P::Color, C}};
  } else if (type == "ShaderNodeHoldout") {
    kind = ClosureType::Holdout;
    inputs = {};
  } else if (type == "ShaderNodeBsdfPrincipled") {
    kind = ClosureType::Principled;
    inputs = {{"Base Color", P::Color, C},
              {"Subsurface", P::Subsurface, F},
              {"Subsurface Color", P::SubsurfaceColor, C},
              {"Metallic", P::Metallic, F},
              {"Specular", P::Specular, F},
              {"Specular Tint", P::SpecularTint, F},
              {"Roughness", P::Roughness, F},
              {"Anisotropic", P::Anisotropic, F},
              {"Anisotropic Rotation", P::AnisotropicRotation, F},
              {"Sheen", P::Sheen, F},
              {"Sheen Tint", P::SheenTint, F},
              {"Clearcoat", P::Clearcoat, F},
              {"Clearcoat Roughness", P::ClearcoatRoughness, F},
              {"IOR", P::Ior, F},
              {"Transmission", P::Transmission, F},
              {"Transmission Roughness", P::TransmissionRoughness, F}};
  } else {
    return false;
  }
  return true;
}

/// The tangent an anisotropic closure follows: Cycles 3.4's radial tangent around Z for
/// an unlinked Tangent input, a Tangent node's own radial axis or UV map.
TangentSource tangent_of(NodeCompiler& c) {
  const ShaderSocketDesc* s = c.node().input("Tangent");
  if (s == nullptr || !s->linked()) return TangentSource::RadialZ;
  const ShaderNodeDesc& up = c.compiler().graph().nodes[std::size_t(s->from_node)];
  if (up.type != "ShaderNodeTangent") {
    c.warn("a Tangent input from a " + up.type + " node is not supported yet (Tangent nodes are); using the "
           "radial tangent around Z");
    return TangentSource::RadialZ;
  }
  if (up.string("direction_type") == "UV_MAP") return TangentSource::UVMap;
  const std::string axis = up.string("axis", "Z");
  return axis == "X" ? TangentSource::RadialX : axis == "Y" ? TangentSource::RadialY : TangentSource::RadialZ;
}

bool is_one(GraphCompiler& gc, ShaderReg r) { return gc.is_constant(r) && gc.value_of(r) == Vec3(1.0f, 1.0f, 1.0f); }

/// weight x factor; a factor of constant 1 (a full weight, Strength 1) costs nothing.
ShaderReg scaled(GraphCompiler& gc, ShaderReg weight, ShaderReg factor) {
  if (gc.is_constant(factor) && gc.value_of(factor).x == 1.0f) return weight;
  ShaderInstruction ins;
  ins.op = ShaderOp::ScaleColor;
  ins.in[0] = weight;
  ins.in[1] = factor;
  return gc.emit(ins, 1)[0];
}

ShaderReg unary(GraphCompiler& gc, ShaderOp op, ShaderReg x) {
  ShaderInstruction ins;
  ins.op = op;
  ins.in[0] = x;
  return gc.emit(ins, 1)[0];
}

ShaderReg product(GraphCompiler& gc, ShaderReg a, ShaderReg b) {
  if (is_one(gc, a)) return b;
  if (is_one(gc, b)) return a;
  ShaderInstruction ins;
  ins.op = ShaderOp::MultiplyColor;
  ins.in[0] = a;
  ins.in[1] = b;
  return gc.emit(ins, 1)[0];
}

class SurfaceCompiler {
 public:
  SurfaceCompiler(GraphCompiler& gc, CompiledSurface& out) : gc_(gc), out_(out) {}

  void add(int node, const std::string& input, ShaderReg weight, int depth) {
    const ShaderNodeDesc& n = gc_.graph().nodes[std::size_t(node)];
    const ShaderSocketDesc* s = n.input(input);
    if (s == nullptr || !s->linked()) return;  // nothing plugged in: black, as in Cycles
    if (depth > kMaxShaderDepth) {
      gc_.warn(node, "shader nodes nested too deep; the rest is left out");
      return;
    }
    const int from = s->from_node;
    if (from < 0 || std::size_t(from) >= gc_.graph().nodes.size())
      throw Error("material '" + gc_.material() + "': a link comes from node " + std::to_string(from) +
                  ", which the graph does not have");
    const ShaderNodeDesc& up = gc_.graph().nodes[std::size_t(from)];
    const ShaderSocketDesc* out = up.output(s->from_output);
    if (out != nullptr && out->type != SocketType::Shader) {
      // A value plugged into a shader socket: Cycles makes it an emission of that colour.
      const Value value = gc_.output(from, s->from_output);
      add_emission(product(gc_, weight, gc_.convert(value.reg, value.type, SocketType::Color)));
      return;
    }
    shader_node(from, weight, depth);
  }

 private:
  void shader_node(int node, ShaderReg weight, int depth) {
    NodeCompiler c(gc_, node);
    const std::string& type = c.node().type;
    if (type == "ShaderNodeAddShader") {
      add(node, "Shader", weight, depth + 1);
      add(node, "Shader_001", weight, depth + 1);
    } else if (type == "ShaderNodeMixShader") {
      const ShaderReg fac = c.in_float("Fac", 0.5f);
      add(node, "Shader", scaled(gc_, weight, unary(gc_, ShaderOp::OneMinusClamped, fac)), depth + 1);
      add(node, "Shader_001", scaled(gc_, weight, unary(gc_, ShaderOp::Clamp01, fac)), depth + 1);
    } else if (type == "ShaderNodeEmission") {
      add_emission(product(gc_, weight, scaled(gc_, c.in_color("Color"), c.in_float("Strength", 1.0f))));
    } else if (!bsdf(c, weight)) {
      c.warn("shader node " + type + " is not supported yet; using grey diffuse");
      ProgramClosure grey;
      grey.base.type = ClosureType::Diffuse;
      grey.base.roughness = 0;
      grey.weight = weight;
      out_.closures.push_back(grey);
    }
  }

  bool bsdf(NodeCompiler& c, ShaderReg weight) {
    ProgramClosure closure;
    std::vector<ParamInput> inputs;
    if (!bsdf_inputs(c.node().type, closure.base.type, inputs)) return false;
    if (closure.base.type == ClosureType::Holdout) closure.base.color = {1, 1, 1};
    closure.base.distribution = distribution_of(c);
    for (const ParamInput& p : inputs) closure.params[std::size_t(p.param)] = c.in(p.id, p.type);
    if (c.linked("Normal")) closure.normal = c.in_vector("Normal");
    if (c.linked("Clearcoat Normal")) c.warn("Clearcoat Normal is not supported yet; the clearcoat uses the Normal");
    if (closure.base.type == ClosureType::Anisotropic || closure.base.type == ClosureType::Principled)
      note_tangent(c, closure);
    if (closure.base.type != ClosureType::Principled) {
      closure.weight = weight;
      out_.closures.push_back(closure);
      return true;
    }
    // Principled: its emission, and Alpha as Cycles expands it, a mix with a
    // Transparent BSDF.
    const ShaderReg alpha = c.in_float("Alpha", 1.0f);
    const ShaderReg opaque = scaled(gc_, weight, unary(gc_, ShaderOp::Clamp01, alpha));
    closure.weight = opaque;
    out_.closures.push_back(closure);
    add_emission(product(gc_, opaque, scaled(gc_, c.in_color("Emission"), c.in_float("Emission Strength"))));
    ProgramClosure transparent;
    transparent.base.type = ClosureType::Transparent;
    transparent.base.color = {1, 1, 1};
    transparent.weight = scaled(gc_, weight, unary(gc_, ShaderOp::OneMinusClamped, alpha));
    out_.closures.push_back(transparent);
    return true;
  }

  /// The program's one tangent, from the first closure whose roughness may depend on
  /// direction (a constant anisotropy of 0 needs none).
  void note_tangent(NodeCompiler& c, const ProgramClosure& closure) {
    const ShaderReg a = closure.params[std::size_t(ClosureParam::Anisotropic)];
    if (gc_.is_constant(a) && gc_.value_of(a).x == 0.0f) return;
    const TangentSource t = tangent_of(c);
    if (gc_.program().tangent == TangentSource::None) {
      gc_.program().tangent = t;
      if (t == TangentSource::UVMap) gc_.program().needs.tangent = gc_.program().needs.uv = true;
      else gc_.program().needs.generated = true;
    } else if (t != gc_.program().tangent) {
      c.warn("one tangent per material is supported; using the first");
    }
  }

  void add_emission(ShaderReg e) {
    if (out_.emission == kNoReg) {
      out_.emission = e;
      return;
    }
    ShaderInstruction ins;
    ins.op = ShaderOp::AddColor;
    ins.in[0] = out_.emission;
    ins.in[1] = e;
    out_.emission = gc_.emit(ins, 1)[0];
  }

  GraphCompiler& gc_;
  CompiledSurface& out_;
};

}  // namespace

CompiledSurface compile_surface(GraphCompiler& gc, int output_node, const std::string& input) {
  CompiledSurface out;
  SurfaceCompiler(gc, out).add(output_node, input, gc.constant(Vec3(1.0f)), 0);
  return out;
}

}  // namespace strata::shader
