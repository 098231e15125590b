// From a material description to the render-time material (see
// scene/render_material.h). Every check names the material, so a user can find it.
#include "strata/scene/render_material.h"

#include <algorithm>
#include <cmath>

#include "strata/core/error.h"
#include "strata/scene/closure_builder.h"
#include "strata/scene/shading.h"

namespace strata {

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

Rgb to_rgb(const Color3& c) { return {c.r, c.g, c.b}; }

/// A material without BSDF nodes renders as Lambert of its base colour, as Blender's.
std::vector<ClosureDesc> lambert(const Color3& c) {
  ClosureDesc d;
  d.type = ClosureType::Diffuse;
  d.roughness = 0;
  d.color = {std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f), std::clamp(c.b, 0.0f, 1.0f)};
  return {d};
}

/// The texture bindings, and the closures themselves where the BSDF is rebuilt per hit:
/// textured materials, and glossy and transmitting ones, which Filter Glossy blurs.
void keep_closures_for_rebuilds(const std::vector<ClosureDesc>& closures, RenderMaterial& m) {
  for (std::uint32_t i = 0; i < closures.size(); ++i)
    for (const TextureBinding& b : closures[i].textures) {
      m.textures.push_back({i, b});
      m.textured_weights |= b.input == ClosureInput::Weight || b.input == ClosureInput::WeightComplement;
    }
  if (m.textured() || m.bsdf.has_reflection_lobes() || m.bsdf.has_transmission_lobes()) {
    m.closures = closures;
    for (ClosureDesc& c : m.closures) c.textures.clear();
  }
}

/// Transparent and Holdout nodes have no lobe: what they let through or cut out.
void add_pass_through(const std::vector<ClosureDesc>& closures, RenderMaterial& m) {
  const SurfaceMasks masks = pass_through_of(closures.data(), closures.size());
  m.transparency += masks.transparency;
  m.holdout += masks.holdout;
}

RenderMaterial make_material(const std::vector<ClosureDesc>& closures, const Rgb& emission, float pass_index) {
  RenderMaterial m;
  m.bsdf = build_bsdf(closures);
  keep_closures_for_rebuilds(closures, m);
  add_pass_through(closures, m);
  m.emission = emission;
  m.pass_index = pass_index;
  for (int i = 0; i < m.bsdf.size(); ++i) m.has_dielectric |= m.bsdf.closure(i).dielectric;
  m.diffuse_color = m.bsdf.diffuse_color();
  m.glossy_color = m.bsdf.glossy_color();
  m.transmission_color = m.bsdf.transmission_color();
  return m;
}

void check_inputs_finite(const MaterialDesc& md, const std::string& what) {
  if (!is_finite(to_rgb(md.base_color)) || !is_finite(to_rgb(md.emission))) throw Error(what + ": a colour is not finite");
  for (const ClosureDesc& c : md.closures) {
    const float values[] = {c.weight.r, c.weight.g, c.weight.b, c.color.r, c.color.g, c.color.b, c.roughness,
                            c.ior, c.anisotropic, c.metallic, c.specular, c.specular_tint, c.sheen, c.sheen_tint,
                            c.clearcoat, c.clearcoat_roughness, c.transmission, c.transmission_roughness,
                            c.subsurface, c.subsurface_color.r, c.subsurface_color.g, c.subsurface_color.b};
    for (float v : values)
      if (!std::isfinite(v)) throw Error(what + ": a BSDF input is not finite");
  }
}

void check_textures(const MaterialDesc& md, std::size_t texture_count, const std::string& what) {
  for (const ClosureDesc& c : md.closures)
    for (const TextureBinding& b : c.textures)
      if (b.texture >= texture_count)
        throw Error(what + ": a BSDF input uses texture " + std::to_string(b.texture) + " but the scene has " +
                    std::to_string(texture_count) + " textures");
  const NormalMapDesc& nm = md.normal_map;
  if (nm.texture >= 0 && std::size_t(nm.texture) >= texture_count)
    throw Error(what + ": its normal map uses texture " + std::to_string(nm.texture) + " but the scene has " +
                std::to_string(texture_count) + " textures");
}

bool any_textured_closure(const MaterialDesc& md) {
  return std::any_of(md.closures.begin(), md.closures.end(), [](const ClosureDesc& c) { return !c.textures.empty(); });
}

/// Cycles takes an IOR below 1e-5 as 1e-5, and so does the closure builder.
bool has_tiny_ior(const MaterialDesc& md) {
  return std::any_of(md.closures.begin(), md.closures.end(), [](const ClosureDesc& c) {
    const bool refracts =
        c.type == ClosureType::Glass || c.type == ClosureType::Refraction || c.type == ClosureType::Principled;
    return refracts && c.ior < 1e-5f;
  });
}

/// A tangent only where some closure's roughness depends on direction.
bool is_anisotropic(const MaterialDesc& md) {
  return std::any_of(md.closures.begin(), md.closures.end(), [](const ClosureDesc& c) {
    return (c.type == ClosureType::Principled || c.type == ClosureType::Anisotropic) && c.anisotropic != 0;
  });
}

/// A material whose graph varies: its BSDF is built per hit from the program's
/// closures; whether it refracts is known only there, so the exiting case is prepared.
void use_program(const std::shared_ptr<const ShaderProgram>& program, RenderMaterial& m) {
  m.program = program;
  for (const ProgramClosure& c : program->closures)
    m.has_dielectric |= c.base.type == ClosureType::Glass || c.base.type == ClosureType::Refraction ||
                        c.base.type == ClosureType::Principled;
}

}  // namespace

RenderMaterial default_material() { return make_material(lambert({0.8f, 0.8f, 0.8f}), Rgb(0.0f), 0.0f); }

RenderMaterial convert_material(const MaterialDesc& md, std::size_t texture_count, std::vector<std::string>& warnings) {
  const std::string what = "material " + quoted(md.name);
  check_inputs_finite(md, what);
  if (has_tiny_ior(md)) warnings.push_back(what + ": an IOR below 0.00001 is used as 0.00001, as in Cycles");
  check_textures(md, texture_count, what);
  if (!std::isfinite(md.normal_map.strength)) throw Error(what + ": normal map strength is not finite");
  if (md.closures.size() > kMaxTexturedClosures && any_textured_closure(md))
    throw Error(what + ": a textured material may have at most " + std::to_string(kMaxTexturedClosures) +
                " BSDF nodes");
  const std::vector<ClosureDesc> closures = md.closures.empty() ? lambert(md.base_color) : md.closures;
  RenderMaterial m = make_material(closures, max(to_rgb(md.emission), Rgb(0.0f)), float(md.pass_index));
  m.normal_map = md.normal_map;
  m.normal_map.strength = std::max(md.normal_map.strength, 0.0f);
  // A program's anisotropy may vary from 0 at its base: its own tangent says it needs one.
  const bool program_tangent = md.program && md.tangent != TangentSource::None;
  if (is_anisotropic(md) || program_tangent)
    m.tangent = md.tangent == TangentSource::None ? TangentSource::RadialZ : md.tangent;
  if (md.normal_map.texture >= 0 && !m.textured()) m.closures = closures;
  if (md.program) use_program(md.program, m);
  return m;
}

}  // namespace strata
