// BSDF node dicts -> ClosureDesc (see closure_bindings.h).
#include "closure_bindings.h"

#include <limits>

#include "buffer_views.h"

namespace strata::bindings {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

namespace {

const std::initializer_list<std::pair<std::string_view, ClosureInput>> kTextureInputs = {
    {"color", ClosureInput::Color},
    {"subsurface_color", ClosureInput::SubsurfaceColor},
    {"roughness", ClosureInput::Roughness},
    {"metallic", ClosureInput::Metallic},
    {"specular", ClosureInput::Specular},
    {"specular_tint", ClosureInput::SpecularTint},
    {"sheen", ClosureInput::Sheen},
    {"clearcoat", ClosureInput::Clearcoat},
    {"clearcoat_roughness", ClosureInput::ClearcoatRoughness},
    {"transmission", ClosureInput::Transmission},
    {"transmission_roughness", ClosureInput::TransmissionRoughness},
    {"subsurface", ClosureInput::Subsurface}};

std::uint32_t texture_index(py::handle value, const std::string& what, std::size_t texture_count) {
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value))
    throw py::type_error(what + ": texture must be an int index");
  const Integer given = value.cast<Integer>();
  const std::int64_t index = given.fits ? given.value : -1;
  if (index < 0 || static_cast<std::size_t>(index) >= texture_count)
    throw py::value_error(what + ": texture index " + (given.fits ? std::to_string(index) : "beyond 64 bits") +
                          " out of range (" +
                          std::to_string(texture_count) + " textures defined)");
  return static_cast<std::uint32_t>(index);
}

/// Reads a binding's "texture" or "output" field into `b`; false for any other field.
bool read_texture_field(const std::string& field, py::handle v, TextureBinding& b, const std::string& what,
                        const std::string& material, std::size_t texture_count) {
  if (field == "texture") {
    b.texture = texture_index(v, what, texture_count);
    return true;
  }
  if (field == "output") {
    b.output = to_enum<TextureOutput>(py::str(v), {"material", material, "texture output"},
                                      {{"COLOR", TextureOutput::Color},
                                       {"ALPHA", TextureOutput::Alpha},
                                       {"COLOR_ASSOCIATED", TextureOutput::ColorAssociated}});
    return true;
  }
  return false;
}

/// "textures": {input: texture index | {"texture": index, "output": "COLOR" | "ALPHA" | "COLOR_ASSOCIATED"}}.
std::vector<TextureBinding> to_texture_bindings(py::handle value, const std::string& material,
                                                std::size_t texture_count) {
  const std::string where = "material '" + material + "': closure field 'textures'";
  if (!py::isinstance<py::dict>(value))
    throw py::type_error(where + " must be a dict {input name: texture index or {'texture', 'output'}}");
  std::vector<TextureBinding> out;
  for (auto [key_obj, spec] : py::reinterpret_borrow<py::dict>(value)) {
    const std::string input = py::str(key_obj);
    const std::string what = where + " '" + input + "'";
    TextureBinding b;
    b.input = to_enum<ClosureInput>(input, {"material", material, "textures"}, kTextureInputs);
    if (py::isinstance<py::dict>(spec)) {
      const auto d = py::reinterpret_borrow<py::dict>(spec);
      for (auto [k, v] : d) {
        const std::string field = py::str(k);
        if (!read_texture_field(field, v, b, what, material, texture_count))
          throw py::value_error(what + ": unknown field '" + field + "' (texture, output)");
      }
      if (!d.contains("texture")) throw py::value_error(what + ": needs a 'texture' index");
    } else {
      b.texture = texture_index(spec, what, texture_count);
    }
    out.push_back(b);
  }
  return out;
}

/// "weight_textures": [{"texture": index, "output": "COLOR" | "ALPHA", "invert": bool}, ...],
/// factors of the closure's weight (invert: 1 - the texture's value).
std::vector<TextureBinding> to_weight_bindings(py::handle value, const std::string& material,
                                               std::size_t texture_count) {
  const std::string where = "material '" + material + "': closure field 'weight_textures'";
  if (!py::isinstance<py::list>(value) && !py::isinstance<py::tuple>(value))
    throw py::type_error(where + " must be a list of {'texture', 'output', 'invert'}");
  std::vector<TextureBinding> out;
  for (py::handle spec : value) {
    if (!py::isinstance<py::dict>(spec)) throw py::type_error(where + ": each entry must be a dict");
    const auto d = py::reinterpret_borrow<py::dict>(spec);
    if (!d.contains("texture")) throw py::value_error(where + ": an entry needs a 'texture' index");
    TextureBinding b;
    b.input = ClosureInput::Weight;
    for (auto [k, v] : d) {
      const std::string field = py::str(k);
      if (read_texture_field(field, v, b, where, material, texture_count)) continue;
      if (field == "invert") {
        if (!py::isinstance<py::bool_>(v)) throw py::type_error(where + ": 'invert' must be a bool");
        if (v.cast<bool>()) b.input = ClosureInput::WeightComplement;
      } else {
        throw py::value_error(where + ": unknown field '" + field + "' (texture, output, invert)");
      }
    }
    out.push_back(b);
  }
  return out;
}

}  // namespace

std::vector<ClosureDesc> to_closures(py::handle closures, const std::string& material,
                                     std::size_t texture_count) {
  std::vector<ClosureDesc> out;
  if (closures.is_none()) return out;
  if (!py::isinstance<py::sequence>(closures) || py::isinstance<py::str>(closures))
    throw py::type_error("material '" + material + "': closures must be a sequence of dicts");
  for (py::handle item : closures) {
    if (!py::isinstance<py::dict>(item))
      throw py::type_error("material '" + material + "': each closure must be a dict");
    const auto dict = py::reinterpret_borrow<py::dict>(item);
    ClosureDesc c;
    for (auto [key_obj, value] : dict) {
      const std::string key = py::str(key_obj);
      const FieldName name{"material", material, key};
      auto number = [&](double lo, double hi) { return static_cast<float>(to_finite(value, name, lo, hi)); };
      if (key == "type") {
        c.type = to_enum<ClosureType>(py::str(value), name,
                                      {{"DIFFUSE", ClosureType::Diffuse},
                                       {"GLOSSY", ClosureType::Glossy},
                                       {"GLASS", ClosureType::Glass},
                                       {"REFRACTION", ClosureType::Refraction},
                                       {"TRANSLUCENT", ClosureType::Translucent},
                                       {"PRINCIPLED", ClosureType::Principled},
                                       {"ANISOTROPIC", ClosureType::Anisotropic},
                                       {"TRANSPARENT", ClosureType::Transparent},
                                       {"HOLDOUT", ClosureType::Holdout}});
      } else if (key == "distribution") {
        c.distribution = to_enum<Distribution>(py::str(value), name,
                                               {{"SHARP", Distribution::Sharp},
                                                {"BECKMANN", Distribution::Beckmann},
                                                {"GGX", Distribution::GGX},
                                                {"ASHIKHMIN_SHIRLEY", Distribution::GGX},
                                                {"MULTI_GGX", Distribution::MultiscatterGGX}});
      } else if (key == "weight") {
        c.weight = to_color(value, name, false);
      } else if (key == "color") {
        c.color = to_color(value, name, false);
      } else if (key == "subsurface_color") {
        c.subsurface_color = to_color(value, name, false);
      } else if (key == "roughness") {
        c.roughness = number(0, 1);
      } else if (key == "ior") {
        c.ior = number(0, 1000);
      } else if (key == "anisotropic") {
        c.anisotropic = number(-1, 1);
      } else if (key == "anisotropic_rotation") {
        c.anisotropic_rotation = number(-kInf, kInf);
      } else if (key == "metallic") {
        c.metallic = number(0, 1);
      } else if (key == "specular") {
        c.specular = number(0, kInf);
      } else if (key == "specular_tint") {
        c.specular_tint = number(0, 1);
      } else if (key == "sheen") {
        c.sheen = number(0, kInf);
      } else if (key == "sheen_tint") {
        c.sheen_tint = number(0, 1);
      } else if (key == "clearcoat") {
        c.clearcoat = number(0, kInf);
      } else if (key == "clearcoat_roughness") {
        c.clearcoat_roughness = number(0, 1);
      } else if (key == "transmission") {
        c.transmission = number(0, 1);
      } else if (key == "transmission_roughness") {
        c.transmission_roughness = number(0, 1);
      } else if (key == "subsurface") {
        c.subsurface = number(0, 1);
      } else if (key == "textures") {
        const std::vector<TextureBinding> inputs = to_texture_bindings(value, material, texture_count);
        c.textures.insert(c.textures.end(), inputs.begin(), inputs.end());
      } else if (key == "weight_textures") {
        const std::vector<TextureBinding> factors = to_weight_bindings(value, material, texture_count);
        c.textures.insert(c.textures.end(), factors.begin(), factors.end());
      } else {
        throw py::value_error(name.str() + ": unknown closure field");
      }
    }
    if (!dict.contains("type")) throw py::value_error("material '" + material + "': a closure needs a 'type'");
    out.push_back(c);
  }
  return out;
}

}  // namespace strata::bindings
