// Python view of strata::RenderSettings and strata::FilmDesc: keyword constructors
// that validate every field (unknown filter names, non-positive sizes, a region
// outside the frame are errors, never silently clamped) and read-only attributes.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>

#include "bindings.h"
#include "buffer_views.h"
#include "strata/settings/render_settings.h"

namespace strata::bindings {

namespace {

using namespace pybind11::literals;

std::string filter_name(FilterType f) {
  switch (f) {
    case FilterType::Box: return "BOX";
    case FilterType::Gaussian: return "GAUSSIAN";
    case FilterType::BlackmanHarris: return "BLACKMAN_HARRIS";
  }
  return "?";
}

FieldName setting(const char* field) { return {"render settings", "", field}; }

int bounces(const Integer& v, const char* field) { return int(to_int(v, setting(field), 0, 1024)); }

RenderSettings make_settings(const Integer& samples, const Integer& seed, const Integer& max_bounces,
                             const Integer& diffuse_bounces, const Integer& glossy_bounces,
                             const Integer& transmission_bounces, const Integer& transparent_max_bounces,
                             const std::string& filter, double filter_width,
                             const Integer& threads,
                             double time_limit, bool film_transparent, bool film_transparent_glass,
                             double film_transparent_roughness, py::handle passes,
                             const std::string& sampler, bool use_adaptive_sampling,
                             double adaptive_threshold, const Integer& adaptive_min_samples,
                             const std::string& shading_normals, const std::string& light_sampling,
                             const std::string& normal_map_mode, bool general_kernel,
                             bool watertight_intersection, bool flatten_meshes, double blur_glossy) {
  RenderSettings s;
  if (!std::isfinite(blur_glossy) || blur_glossy < 0 || blur_glossy > 10) {
    throw py::value_error("render settings: blur_glossy must be in [0, 10] (0: off), got " +
                          std::to_string(blur_glossy));
  }
  s.blur_glossy = static_cast<float>(blur_glossy);
  s.general_kernel = general_kernel;
  s.flatten_meshes = flatten_meshes;
  s.watertight_intersection = watertight_intersection;
  s.normal_map_mode = to_enum<NormalMapMode>(normal_map_mode, {"render settings", "", "normal_map_mode"},
                                             {{"CYCLES", NormalMapMode::Cycles},
                                              {"MICROFACET", NormalMapMode::Microfacet}});
  s.light_sampling = to_enum<LightSampling>(light_sampling, {"render settings", "", "light_sampling"},
                                            {{"TREE", LightSampling::Tree}, {"POWER", LightSampling::Power}});
  s.shading_normals = to_enum<ShadingNormals>(shading_normals, {"render settings", "", "shading_normals"},
                                              {{"INTERPOLATED", ShadingNormals::Interpolated},
                                               {"VALID_REFLECTION", ShadingNormals::ValidReflection},
                                               {"CONSISTENT", ShadingNormals::Consistent}});
  s.use_adaptive_sampling = use_adaptive_sampling;
  if (!std::isfinite(adaptive_threshold) || adaptive_threshold < 0 || adaptive_threshold > 1) {
    throw py::value_error("render settings: adaptive_threshold must be in [0, 1] (0: automatic), got " +
                          std::to_string(adaptive_threshold));
  }
  s.adaptive_threshold = static_cast<float>(adaptive_threshold);
  s.adaptive_min_samples =
      static_cast<std::uint32_t>(to_int(adaptive_min_samples, setting("adaptive_min_samples (0: automatic)"), 0,
                                        0xffffffffll));
  s.sampler = to_enum<SamplerType>(sampler, {"render settings", "", "sampler"},
                                   {{"SOBOL", SamplerType::Sobol}, {"INDEPENDENT", SamplerType::Independent}});
  // passes: (name, kind, expression) with kind 'PATH' (a light path expression) or the
  // Blender name of a Cycles-compatible light or data pass ('DiffDir', 'Depth', ...).
  if (!passes.is_none()) {
    for (py::handle item : passes) {
      if (!py::isinstance<py::sequence>(item) || py::isinstance<py::str>(item) || py::len(item) != 3)
        throw py::value_error("render settings: each pass must be a (name, kind, expression) tuple, got " +
                              std::string(py::repr(item)));
      const auto t = py::reinterpret_borrow<py::sequence>(item);
      PassRequest p;
      p.name = py::str(t[0]);
      const std::string kind = py::str(t[1]);
      p.expression = py::str(t[2]);
      if (kind == "PATH") {
        p.type = PassType::PathClass;
      } else if (const auto type = pass_type_from_blender_name(kind)) {
        p.type = *type;
      } else {
        throw py::value_error("render settings: pass '" + p.name + "' has unknown kind '" + kind +
                              "' (expected 'PATH' or a Cycles pass name such as 'DiffDir')");
      }
      s.passes.push_back(std::move(p));
    }
  }
  s.samples = static_cast<std::uint32_t>(to_int(samples, setting("samples"), 1, 0xffffffffll));
  // Seeds follow Blender's integer property (may be negative): keep the low 32 bits.
  s.seed = static_cast<std::uint32_t>(to_int(seed, setting("seed"), INT64_MIN, INT64_MAX));
  s.max_bounces = bounces(max_bounces, "max_bounces");
  s.diffuse_bounces = bounces(diffuse_bounces, "diffuse_bounces");
  s.glossy_bounces = bounces(glossy_bounces, "glossy_bounces");
  s.transmission_bounces = bounces(transmission_bounces, "transmission_bounces");
  s.transparent_max_bounces = bounces(transparent_max_bounces, "transparent_max_bounces");
  s.filter = to_enum<FilterType>(filter, {"render settings", "", "filter"},
                                 {{"BLACKMAN_HARRIS", FilterType::BlackmanHarris},
                                  {"GAUSSIAN", FilterType::Gaussian},
                                  {"BOX", FilterType::Box}});
  if (!std::isfinite(filter_width) || filter_width <= 0 || filter_width > 1000) {
    throw py::value_error("render settings: filter_width must be in (0, 1000] pixels, got " +
                          std::to_string(filter_width));
  }
  s.filter_width = static_cast<float>(filter_width);
  // Blender's own limit on render threads; far more would exhaust TBB's arena.
  s.threads = int(to_int(threads, setting("threads (0: all cores)"), 0, kMaxThreads));
  if (!std::isfinite(time_limit) || time_limit < 0) {
    throw py::value_error("render settings: time_limit must be a finite number of seconds >= 0 (0: none), got " +
                          std::to_string(time_limit));
  }
  s.time_limit = time_limit;
  s.film_transparent = film_transparent;
  s.film_transparent_glass = film_transparent_glass;
  if (!(film_transparent_roughness >= 0 && film_transparent_roughness <= 1))
    throw py::value_error("render settings: film_transparent_roughness must be in [0, 1], got " +
                          std::to_string(film_transparent_roughness));
  s.film_transparent_roughness = float(film_transparent_roughness);
  return s;
}

FilmDesc make_film(const Integer& full_width_arg, const Integer& full_height_arg, const Integer& x0_arg,
                   const Integer& y0_arg, std::optional<Integer> width_arg, std::optional<Integer> height_arg) {
  constexpr int kMaxSide = 65536;  // Blender's resolution limit
  auto field = [](const char* n) { return FieldName{"film", "", n}; };
  const int full_width = int(to_int(full_width_arg, field("full_width"), 1, kMaxSide));
  const int full_height = int(to_int(full_height_arg, field("full_height"), 1, kMaxSide));
  const int x0 = int(to_int(x0_arg, field("x0"), 0, full_width - 1));
  const int y0 = int(to_int(y0_arg, field("y0"), 0, full_height - 1));
  const int width = width_arg ? int(to_int(*width_arg, field("width"), 1, full_width - x0)) : full_width - x0;
  const int height = height_arg ? int(to_int(*height_arg, field("height"), 1, full_height - y0)) : full_height - y0;
  FilmDesc f;
  f.full_width = full_width;
  f.full_height = full_height;
  f.x0 = x0;
  f.y0 = y0;
  f.width = width;
  f.height = height;
  return f;
}

}  // namespace

void bind_settings(py::module_& m) {
  const RenderSettings d;
  py::class_<RenderSettings>(m, "RenderSettings",
                             "Samples, seed, light-path limits, pixel filter, threads and time "
                             "limit (named and defaulted as Cycles).")
      .def(py::init(&make_settings), py::kw_only(), "samples"_a = d.samples, "seed"_a = d.seed,
           "max_bounces"_a = d.max_bounces, "diffuse_bounces"_a = d.diffuse_bounces,
           "glossy_bounces"_a = d.glossy_bounces,
           "transmission_bounces"_a = d.transmission_bounces,
           "transparent_max_bounces"_a = d.transparent_max_bounces, "filter"_a = "BLACKMAN_HARRIS",
           "filter_width"_a = static_cast<double>(d.filter_width), "threads"_a = d.threads,
           "time_limit"_a = d.time_limit, "film_transparent"_a = d.film_transparent,
           "film_transparent_glass"_a = d.film_transparent_glass,
           "film_transparent_roughness"_a = double(d.film_transparent_roughness),
           "passes"_a = py::none(), "sampler"_a = "SOBOL",
           "use_adaptive_sampling"_a = d.use_adaptive_sampling,
           "adaptive_threshold"_a = static_cast<double>(d.adaptive_threshold),
           "adaptive_min_samples"_a = d.adaptive_min_samples, "shading_normals"_a = "VALID_REFLECTION",
           "light_sampling"_a = "TREE", "normal_map_mode"_a = "CYCLES",
           "general_kernel"_a = d.general_kernel, "watertight_intersection"_a = d.watertight_intersection,
           "flatten_meshes"_a = d.flatten_meshes, "blur_glossy"_a = static_cast<double>(d.blur_glossy))
      .def_readonly("samples", &RenderSettings::samples)
      .def_readonly("seed", &RenderSettings::seed)
      .def_readonly("max_bounces", &RenderSettings::max_bounces)
      .def_readonly("diffuse_bounces", &RenderSettings::diffuse_bounces)
      .def_readonly("glossy_bounces", &RenderSettings::glossy_bounces)
      .def_readonly("transmission_bounces", &RenderSettings::transmission_bounces)
      .def_readonly("transparent_max_bounces", &RenderSettings::transparent_max_bounces)
      .def_property_readonly("filter", [](const RenderSettings& s) { return filter_name(s.filter); })
      .def_readonly("filter_width", &RenderSettings::filter_width)
      .def_readonly("threads", &RenderSettings::threads)
      .def_readonly("time_limit", &RenderSettings::time_limit)
      .def_readonly("film_transparent", &RenderSettings::film_transparent)
      .def_readonly("film_transparent_glass", &RenderSettings::film_transparent_glass)
      .def_readonly("film_transparent_roughness", &RenderSettings::film_transparent_roughness)
      .def_readonly("use_adaptive_sampling", &RenderSettings::use_adaptive_sampling)
      .def_readonly("adaptive_threshold", &RenderSettings::adaptive_threshold)
      .def_readonly("adaptive_min_samples", &RenderSettings::adaptive_min_samples)
      .def_property_readonly("shading_normals",
                             [](const RenderSettings& s) {
                               return s.shading_normals == ShadingNormals::Interpolated      ? "INTERPOLATED"
                                      : s.shading_normals == ShadingNormals::ValidReflection ? "VALID_REFLECTION"
                                                                                             : "CONSISTENT";
                             })
      .def_readonly("general_kernel", &RenderSettings::general_kernel)
      .def_readonly("watertight_intersection", &RenderSettings::watertight_intersection)
      .def_readonly("flatten_meshes", &RenderSettings::flatten_meshes)
      .def_readonly("blur_glossy", &RenderSettings::blur_glossy)
      .def_property_readonly("light_sampling",
                             [](const RenderSettings& s) {
                               return s.light_sampling == LightSampling::Tree ? "TREE" : "POWER";
                             })
      .def_property_readonly("normal_map_mode",
                             [](const RenderSettings& s) {
                               return s.normal_map_mode == NormalMapMode::Cycles ? "CYCLES" : "MICROFACET";
                             })
      .def_property_readonly("sampler",
                             [](const RenderSettings& s) {
                               return s.sampler == SamplerType::Sobol ? "SOBOL" : "INDEPENDENT";
                             })
      .def_property_readonly("passes",
                             [](const RenderSettings& s) {
                               py::list out;
                               for (const PassRequest& p : s.passes)
                                 out.append(py::make_tuple(p.name, p.type == PassType::PathClass
                                                                       ? std::string("PATH")
                                                                       : std::string(blender_pass_name(p.type)),
                                                           p.expression));
                               return out;
                             })
      .def("__repr__", [](const RenderSettings& s) {
        return "<strata.RenderSettings samples=" + std::to_string(s.samples) +
               " seed=" + std::to_string(s.seed) + " max_bounces=" + std::to_string(s.max_bounces) +
               " filter=" + filter_name(s.filter) + " threads=" + std::to_string(s.threads) + ">";
      });

  py::class_<FilmDesc>(m, "FilmDesc",
                       "The full frame (after resolution percentage) and the rendered region "
                       "inside it, in pixels from the lower-left corner.")
      .def(py::init(&make_film), "full_width"_a, "full_height"_a, "x0"_a = 0, "y0"_a = 0,
           "width"_a = py::none(), "height"_a = py::none())
      .def_readonly("full_width", &FilmDesc::full_width)
      .def_readonly("full_height", &FilmDesc::full_height)
      .def_readonly("x0", &FilmDesc::x0)
      .def_readonly("y0", &FilmDesc::y0)
      .def_readonly("width", &FilmDesc::width)
      .def_readonly("height", &FilmDesc::height)
      .def("__repr__", [](const FilmDesc& f) {
        return "<strata.FilmDesc " + std::to_string(f.full_width) + "x" +
               std::to_string(f.full_height) + " region (" + std::to_string(f.x0) + ", " +
               std::to_string(f.y0) + ") " + std::to_string(f.width) + "x" +
               std::to_string(f.height) + ">";
      });
}

}  // namespace strata::bindings
