// Passes: the default path-class passes, light path expression checking, and the
// conversion of requested passes for RenderSettings.
#include <pybind11/stl.h>

#include "bindings.h"
#include "strata/lpe/default_passes.h"
#include "strata/lpe/lpe_automaton.h"
#include "strata/render/passes.h"

namespace strata::bindings {

using namespace pybind11::literals;

void bind_passes(py::module_& m) {
  m.def(
      "default_path_passes",
      [] {
        py::list out;
        for (const auto& p : kDefaultPathPasses)
          out.append(py::make_tuple(std::string(p.name), std::string(p.expression), std::string(p.meaning)));
        return out;
      },
      "The default path-class passes as (name, expression, meaning); they partition all "
      "paths, so they sum to Combined.");
  m.def(
      "check_light_path_expression",
      [](const std::string& expression) {
        try {
          LpeAutomaton a({expression});
          return py::make_tuple(true, "", -1);
        } catch (const LpeSyntaxError& e) {
          return py::make_tuple(false, std::string(e.what()), static_cast<long>(e.position()));
        }
      },
      "expression"_a,
      "Parses a light path expression: (ok, message, position of the error or -1).");
  m.def(
      "cycles_pass_names",
      [] {
        py::list out;
        for (int t = int(PassType::DiffuseDirect); t <= int(PassType::DenoisingNormal); ++t) {
          const auto type = PassType(t);
          out.append(py::make_tuple(std::string(blender_pass_name(type)), pass_channels(type)));
        }
        return out;
      },
      "The Cycles-compatible light and data passes Strata can write: (name, channels).");
}

}  // namespace strata::bindings
