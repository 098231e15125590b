// The extension module strata._core: the core's scene description, settings and
// render session for the Blender add-on. Bindings convert and validate; they hold
// no rendering logic.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "render_pass_write.h"

#ifndef STRATA_VERSION
#error "STRATA_VERSION must be defined by the build"
#endif

PYBIND11_MODULE(_core, m) {
  namespace sb = strata::bindings;
  m.doc() = "Strata path tracer core: SceneDesc, RenderSettings, FilmDesc, Session";
  m.attr("__version__") = STRATA_VERSION;
  // Exposed so tests and the add-on can check their view of Blender's struct.
  m.attr("RENDER_PASS_STRUCT_SIZE") = sizeof(sb::BlenderRenderPass);
  m.attr("RENDER_PASS_RECT_OFFSET") = offsetof(sb::BlenderRenderPass, rect);
  sb::bind_errors(m);
  sb::bind_scene_desc(m);
  sb::bind_settings(m);
  sb::bind_session(m);
  sb::bind_passes(m);
  sb::bind_shader(m);
}
