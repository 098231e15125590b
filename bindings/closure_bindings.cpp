// BSDF node dicts -> ClosureDesc (see closure_bindings.h).
#include "closure_bindings.h"

#include <limits>

#include "buffer_views.h"

namespace strata::bindings {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

std::vector<ClosureDesc> to_closures(py::handle closures, const std::string& material) {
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
                                       {"PRINCIPLED", ClosureType::Principled}});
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
