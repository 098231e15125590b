# pytest suite of the extension module, run with Blender's Python (/usr/bin/python3.11)
# against the module built into the add-on package of this build tree.
add_test(NAME python_bindings
  COMMAND ${STRATA_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_bindings PROPERTIES
  ENVIRONMENT "STRATA_CORE_MODULE=$<TARGET_FILE:_core>"
  TIMEOUT 600)
