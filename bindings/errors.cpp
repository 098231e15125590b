// Error mapping at the Python boundary: the core's strata::Error (scene validation,
// commit, render-thread failures) becomes ValueError with the core's message, which
// already names the object and the problem.
#include "strata/core/error.h"

#include "bindings.h"

namespace strata::bindings {

void bind_errors(py::module_&) {
  // Registered translators take precedence over pybind11's built-in mapping
  // (which would turn this std::runtime_error subclass into RuntimeError).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const strata::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace strata::bindings
