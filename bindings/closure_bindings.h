// Conversion of a material's BSDF nodes, given by the add-on as dicts, into the
// core's ClosureDesc records (strict: unknown keys and bad values raise).
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "strata/scene/scene_desc.h"

namespace strata::bindings {

namespace py = pybind11;

/// `closures`: a sequence of dicts {"type": "DIFFUSE"|"GLOSSY"|"GLASS"|"REFRACTION"|
/// "TRANSLUCENT"|"PRINCIPLED", "weight": (r,g,b), "color": (r,g,b), "roughness": f,
/// "distribution": "SHARP"|"BECKMANN"|"GGX"|"MULTI_GGX", "ior": f, ...}; the other keys
/// are ClosureDesc's field names (metallic, specular, specular_tint, sheen, sheen_tint,
/// clearcoat, clearcoat_roughness, transmission, transmission_roughness, subsurface,
/// subsurface_color, anisotropic, anisotropic_rotation). "textures": {input: index or
/// {"texture": index, "output": "COLOR"|"ALPHA"}} binds inputs (color, subsurface_color,
/// roughness, metallic, specular, specular_tint, sheen, clearcoat, clearcoat_roughness,
/// transmission, transmission_roughness, subsurface) to one of `texture_count` textures.
std::vector<ClosureDesc> to_closures(py::handle closures, const std::string& material,
                                     std::size_t texture_count);

}  // namespace strata::bindings
