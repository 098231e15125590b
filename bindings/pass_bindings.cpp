// Passes: the default path-class passes, light path expression checking, and the
// conversion of requested passes for RenderSettings.
#include <pybind11/stl.h>

#include <new>
#include <string>

#include "bindings.h"
#include "strata/lpe/default_passes.h"
#include "strata/lpe/lpe_automaton.h"
#include "strata/settings/passes.h"

namespace strata::bindings {

using namespace pybind11::literals;

namespace {

struct ExpressionCheck {
  bool ok = true;
  std::string message;
  long position = -1;
};

/// Compiles `expression` as a render would; runs without the GIL, so it touches no
/// Python object.
ExpressionCheck check_expression(const std::string& expression) {
  try {
    LpeAutomaton a({expression});
    return {};
  } catch (const LpeError& e) {
    const long position = e.position() == LpeError::kNoPosition ? -1 : static_cast<long>(e.position());
    return {false, e.what(), position};
  } catch (const std::bad_alloc&) {
    return {false, "light path expression: not enough memory to compile it; simplify it", -1};
  }
}

}  // namespace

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
        ExpressionCheck check;
        {
          py::gil_scoped_release release;  // a large expression may take a fraction of a second
          check = check_expression(expression);
        }
        return py::make_tuple(check.ok, check.message, check.position);
      },
      "expression"_a, "Compiles a light path expression: (ok, message, character position of the error or -1).");
  m.def(
      "cycles_pass_names",
      [] {
        py::list out;
        for (int t = int(PassType::DiffuseDirect); t <= int(PassType::ShadowCatcher); ++t) {
          const auto type = PassType(t);
          out.append(py::make_tuple(std::string(blender_pass_name(type)), pass_channels(type)));
        }
        return out;
      },
      "The Cycles-compatible light and data passes Strata can write: (name, channels).");
}

}  // namespace strata::bindings
