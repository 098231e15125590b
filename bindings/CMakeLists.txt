# The extension module strata._core, built for Blender's Python (the top level
# points pybind11 at /usr/bin/python3.11). It is written straight into the
# assembled add-on package ${CMAKE_BINARY_DIR}/addon/strata/ (see addon/).
# NO_EXTRAS: pybind11 would strip the module (perf could then name none of the
# core's functions, which are hidden); link-time optimisation is asked for below.
pybind11_add_module(_core NO_EXTRAS
  module.cpp
  errors.cpp
  buffer_views.cpp
  scene_desc_bindings.cpp
  settings_bindings.cpp
  session_bindings.cpp
  closure_bindings.cpp
  shader_graph_bindings.cpp
  pass_bindings.cpp
  render_pass_write.cpp)
target_link_libraries(_core PRIVATE strata_engine)
set_target_properties(_core PROPERTIES INTERPROCEDURAL_OPTIMIZATION ON)
target_compile_options(_core PRIVATE ${STRATA_WARNINGS})
target_compile_definitions(_core PRIVATE STRATA_VERSION="${PROJECT_VERSION}")
set(STRATA_ADDON_PACKAGE_DIR "${CMAKE_BINARY_DIR}/addon/strata")
set_target_properties(_core PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${STRATA_ADDON_PACKAGE_DIR}"
  # Blender loads the module from the add-on folder; nothing to resolve at run time
  # beyond the system libraries Blender itself links (Embree, TBB).
  BUILD_RPATH_USE_ORIGIN ON)
