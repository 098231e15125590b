// Entry points of the binding subsystems, one per file, called from module.cpp.
#pragma once

#include <pybind11/pybind11.h>

namespace strata::bindings {

namespace py = pybind11;

void bind_errors(py::module_& m);      ///< errors.cpp: strata::Error -> ValueError
void bind_scene_desc(py::module_& m);  ///< scene_desc_bindings.cpp: SceneDesc
void bind_settings(py::module_& m);    ///< settings_bindings.cpp: RenderSettings, FilmDesc
void bind_session(py::module_& m);     ///< session_bindings.cpp: Session, Progress
void bind_passes(py::module_& m);      ///< pass_bindings.cpp: default passes, LPE checks
void bind_shader(py::module_& m);      ///< shader_graph_bindings.cpp: evaluate_shader

}  // namespace strata::bindings
